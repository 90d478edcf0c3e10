"""Figures in the style of Artoni et al. 2009: wall stress against height.

Stress [kPa] on the horizontal axis, height z [m] on the vertical one.
Figures are made with matplotlib's object API (no pyplot, no display needed)
and written as PNG when a path is given.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from .fits import SiloFit
from .results import WallProfile


def _finish(fig: Figure, path: str | Path | None) -> Figure:
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=150)
    return fig


def _transition(ax, fit: SiloFit) -> None:
    ax.axhline(fit.janssen.geometry.hopper_height, color="0.6", lw=0.8, ls=":")


def plot_wall_normal_stress(fit: SiloFit, profile: WallProfile | None = None,
                            path: str | Path | None = None,
                            title: str | None = None) -> Figure:
    """Fig. 5: computed sigma_n [kPa] (markers) vs z [m], Janssen and Walker fits (lines).

    profile: all computed wall points (default: the points the fits used).
    The fitted phi, phi_w (bin, hopper) and K are written in a text box.
    """
    j, w = fit.janssen, fit.walker
    geo = j.geometry
    fig = Figure(figsize=(4.8, 6.0), layout="constrained")
    ax = fig.add_subplot()
    if profile is not None:
        ax.plot(profile.sigma_n / 1e3, profile.z, "o", ms=3.5, mfc="none", color="k",
                label="computed")
    else:
        ax.plot(np.concatenate([j.sigma_w, w.sigma_w]) / 1e3,
                np.concatenate([j.z, w.z]), "o", ms=3.5, mfc="none", color="k",
                label="computed")
    zb = np.linspace(geo.hopper_height, geo.free_surface_height, 200)
    zh = np.linspace(0.0, geo.hopper_height, 200)
    ax.plot(j.wall_stress(zb) / 1e3, zb, "-", color="tab:blue", label="Janssen (bin)")
    ax.plot(w.wall_stress(zh) / 1e3, zh, "-", color="tab:red", label="Walker (hopper)")
    _transition(ax, fit)
    k_text = f"K = {j.K:.3g}" + (" (fixed)" if j.K_fixed else f" ± {j.K_err:.2g}")
    text = "\n".join([
        rf"$\phi$ = {w.phi:.1f} ± {w.phi_err:.1f}°",
        rf"$\phi_w$ bin = {j.phi_w:.1f} ± {j.phi_w_err:.1f}°",
        rf"$\phi_w$ hopper = {w.phi_w:.1f} ± {w.phi_w_err:.1f}°",
        k_text,
    ])
    ax.text(0.97, 0.97, text, transform=ax.transAxes, ha="right", va="top", fontsize=9,
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
    ax.set_xlabel(r"wall normal stress $\sigma_n$ [kPa]")
    ax.set_ylabel("height z [m]")
    ax.set_xlim(left=0)
    ax.set_ylim(0, geo.free_surface_height)
    ax.legend(loc="lower right", fontsize=8, frameon=False)
    if title:
        ax.set_title(title, fontsize=10)
    return _finish(fig, path)


def plot_wall_friction(profile: WallProfile, fit: SiloFit | None = None,
                       path: str | Path | None = None,
                       title: str | None = None) -> Figure:
    """Effective wall friction mu_w = tau_w/sigma_n [-] vs z [m], with tan(phi_w) of the fits."""
    fig = Figure(figsize=(4.8, 6.0), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(profile.mu_w, profile.z, "o", ms=3.5, mfc="none", color="k", label=r"$\mu_w$")
    if fit is not None:
        geo = fit.janssen.geometry
        ax.plot([fit.janssen.mu_w] * 2, [geo.hopper_height, geo.free_surface_height],
                "-", color="tab:blue",
                label=rf"tan $\phi_w$ bin = {fit.janssen.mu_w:.3f}")
        mu_h = float(np.tan(np.radians(fit.walker.phi_w)))
        ax.plot([mu_h] * 2, [0, geo.hopper_height], "-", color="tab:red",
                label=rf"tan $\phi_w$ hopper = {mu_h:.3f}")
        _transition(ax, fit)
        ax.set_ylim(0, geo.free_surface_height)
    ax.set_xlabel(r"wall friction $\mu_w = \tau_w/\sigma_n$ [-]")
    ax.set_ylabel("height z [m]")
    ax.set_xlim(left=0)
    ax.legend(loc="best", fontsize=8, frameon=False)
    if title:
        ax.set_title(title, fontsize=10)
    return _finish(fig, path)


def plot_profiles(profiles: Mapping[str, WallProfile] | Sequence[tuple[str, np.ndarray, np.ndarray]],
                  path: str | Path | None = None, parameter: str | None = None,
                  hopper_height: float | None = None,
                  title: str | None = None) -> Figure:
    """sigma_n [kPa] vs z [m] for several runs (a parameter sweep, or a transient).

    profiles: {label: WallProfile} or [(label, z [m], sigma_n [Pa]), ...];
    parameter: legend title (e.g. 'mu', 'lambda/dp').
    """
    items = ([(k, p.z, p.sigma_n) for k, p in profiles.items()]
             if isinstance(profiles, Mapping) else list(profiles))
    fig = Figure(figsize=(4.8, 6.0), layout="constrained")
    ax = fig.add_subplot()
    markers = "os^vDx+*<>"
    for i, (label, z, s) in enumerate(items):
        ax.plot(np.asarray(s) / 1e3, z, "-", marker=markers[i % len(markers)], ms=3,
                mfc="none", lw=0.8, markevery=max(1, len(z) // 25), label=str(label))
    if hopper_height is not None:
        ax.axhline(hopper_height, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel(r"wall normal stress $\sigma_n$ [kPa]")
    ax.set_ylabel("height z [m]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(title=parameter, fontsize=8, frameon=False, loc="best")
    if title:
        ax.set_title(title, fontsize=10)
    return _finish(fig, path)
