# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Two (or more) silo cases side by side: the theta model against mu(I).

One figure in the style of Artoni et al. (2009), from the case folders:

- (a) the wall normal stress along the wall, sigma_n/(rho g D) against the
  height z (markers), with each case's Janssen (bin) and Walker (hopper)
  fits (lines); scaled by rho g D, so that materials of different bulk
  density compare;
- (b) the downward velocity across the bin at mid-bin height, w/w_c
  against r/R (w_c the velocity nearest the axis), with the wall's slip
  velocity at r/R = 1;
- (c) the fitted angles phi, phi_w (bin, Janssen) and phi_w (hopper,
  Walker) of each case [deg], and the measured mean wall friction.

``python -m granularfoam.compare CASE... --labels A B --output fig.png``
writes the figure and prints the numbers (also written as JSON with
``--json``).  :func:`compare_cases` is the same from Python.

:func:`granularfoam.checks.mu_i_caps` reports where the caps of the mu(I)
law (nuMax, pMin; muI.H) are active in a case: the cells of bin and
hopper, and the wall faces, whose nu is the adjacent cell's (the wall
stresses are read there); ``--caps`` prints it for each case.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from matplotlib.figure import Figure

from foamlib import FoamCase, FoamFile

from .analysis import VelocityProfile, fit_profile, measured_wall_friction, mid_bin_velocity
from .case import case_density, case_geometry, case_gravity
from .checks import mu_i_caps
from .flowfield import read_flow_field
from .fits import SiloFit
from .geometry import SiloGeometry
from .results import TOP_CORNER, WallProfile, read_wall_profile

#: Colours of the cases, in order
COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple")


@dataclass
class CaseResult:
    """What the comparison reads from one finished case (its latest time)."""

    label: str
    case: Path
    geometry: SiloGeometry
    rho: float
    g: float
    profile: WallProfile
    fit: SiloFit
    velocity: VelocityProfile
    measured: dict[str, Any]

    @property
    def stress_scale(self) -> float:
        """rho g D [Pa]."""
        return self.rho * self.g * self.geometry.bin_diameter

    def summary(self) -> dict[str, Any]:
        """The numbers of the comparison: fitted angles [deg], stresses [Pa] and
        their scaled values, velocities [m/s]."""
        s = self.fit.summary()
        v = self.velocity
        w_c = float(v.w[0])
        binw = self.profile.select("binWall")
        hop = self.profile.select("hopperWall")
        return {
            "label": self.label, "case": str(self.case), "time": self.profile.time,
            "rho": self.rho, "rho_g_D": self.stress_scale,
            "phi": s["phi"], "phi_w_bin": s["phi_w_bin"], "phi_w_hopper": s["phi_w_hopper"],
            "rms_bin": s["rms_bin"], "rms_hopper": s["rms_hopper"],
            "measured_wall_friction": self.measured,
            "sigma_n_max": float(self.profile.sigma_n.max()),
            "sigma_n_max_scaled": float(self.profile.sigma_n.max() / self.stress_scale),
            "sigma_n_bin_bottom_scaled": float(binw.sigma_n[np.argmin(binw.z)]
                                               / self.stress_scale),
            "sigma_n_hopper_peak_scaled": float(hop.sigma_n.max() / self.stress_scale),
            "mid_bin": {"z": v.z, "w_axis": w_c, "w_wall": v.w_wall,
                        "slip_fraction": v.w_wall / w_c if w_c else float("nan")},
        }


def read_case(case: str | Path, label: str | None = None, time: str | None = None
              ) -> CaseResult:
    """Wall stresses, their fits and the mid-bin velocity of a case (default:
    the latest time of its wall-stress tables)."""
    case = Path(case)
    geometry = case_geometry(case)
    rho = case_density(case) or 1000.0
    g = case_gravity(case) or 9.81
    profile = read_wall_profile(case, time)
    fit = fit_profile(profile, geometry, rho, g)
    velocity = mid_bin_velocity(case, str(profile.time))
    return CaseResult(label=label or case.name, case=case, geometry=geometry, rho=rho, g=g,
                      profile=profile, fit=fit, velocity=velocity,
                      measured=measured_wall_friction(profile, fit, geometry))


def plot_comparison(results: Sequence[CaseResult], path: str | Path | None = None,
                    title: str | None = None) -> Figure:
    """The three-panel figure (module docstring) of cases read by :func:`read_case`."""
    fig = Figure(figsize=(11.0, 5.6), layout="constrained")
    ax_s, ax_v, ax_t = fig.subplots(1, 3, width_ratios=[1.0, 1.0, 0.9])
    x_max = 0.0
    for res, colour in zip(results, COLOURS):
        geo, scale = res.geometry, res.stress_scale
        prof, j, w = res.profile, res.fit.janssen, res.fit.walker
        corner = prof.z >= geo.free_surface_height - TOP_CORNER
        ax_s.plot(prof.sigma_n[~corner] / scale, prof.z[~corner], "o", ms=2.5, mfc="none",
                  color=colour, label=f"{res.label}: computed")
        x_max = max(x_max, float(np.max(prof.sigma_n[~corner] / scale)))
        zb = np.linspace(geo.hopper_height, geo.free_surface_height, 200)
        zh = np.linspace(0.0, geo.hopper_height, 200)
        ax_s.plot(j.wall_stress(zb) / scale, zb, "-", color=colour, lw=1.0,
                  label=f"{res.label}: fits")
        ax_s.plot(w.wall_stress(zh) / scale, zh, "-", color=colour, lw=1.0)
        v = res.velocity
        w_c = v.w[0]
        ax_v.plot(np.append(v.r, v.R) / v.R, np.append(v.w, v.w_wall) / w_c, "-o", ms=2.5,
                  color=colour, label=f"{res.label}: $w_c$ = {w_c * 1e3:.2f} mm/s")
    geo0 = results[0].geometry
    ax_s.axhline(geo0.hopper_height, color="0.6", lw=0.8, ls=":")
    ax_s.set_xlabel(r"wall normal stress $\sigma_n/(\rho g D)$")
    ax_s.set_ylabel("height z [m]")
    ax_s.set_xlim(0, 2.0 * x_max)
    ax_s.set_ylim(0, geo0.free_surface_height)
    ax_s.legend(loc="lower right", fontsize=7, frameon=False)
    ax_s.set_title(f"(a) wall normal stress (the top corner, {TOP_CORNER:g} m, "
                   "left out)", fontsize=9)
    ax_v.set_xlabel("r/R")
    ax_v.set_ylabel(r"downward velocity $w/w_c$")
    ax_v.set_xlim(0, 1.02)
    ax_v.set_ylim(bottom=0)
    ax_v.legend(loc="center left", fontsize=7, frameon=False)
    ax_v.set_title(f"(b) velocity across the bin at z = {results[0].velocity.z:.2f} m "
                   "(mid-bin)", fontsize=9)

    names = [(r"$\phi$", "phi"), (r"$\phi_w$ bin", "phi_w_bin"),
             (r"$\phi_w$ hopper", "phi_w_hopper")]
    x = np.arange(len(names))
    width = 0.8 / max(len(results), 1)
    for k, (res, colour) in enumerate(zip(results, COLOURS)):
        s = res.fit.summary()
        values = [s[key] for _, key in names]
        bars = ax_t.bar(x + (k - (len(results) - 1) / 2) * width, values, width, color=colour,
                        alpha=0.8, label=res.label)
        for b, val in zip(bars, values):
            ax_t.text(b.get_x() + b.get_width() / 2, val, f"{val:.1f}", ha="center",
                      va="bottom", fontsize=7)
    ax_t.set_xticks(x, [n for n, _ in names])
    ax_t.set_ylabel("fitted angle [deg]")
    ax_t.legend(loc="upper left", fontsize=7, frameon=False)
    ax_t.set_title("(c) fitted angles (Janssen K = 1, Walker)", fontsize=9)
    ax_t.set_ylim(0, 1.25 * max(max(r.fit.summary()[k] for _, k in names) for r in results))
    if title:
        fig.suptitle(title, fontsize=9)
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=150)
    return fig


def compare_cases(cases: Sequence[str | Path], labels: Sequence[str] | None = None,
                  output: str | Path | None = None, title: str | None = None
                  ) -> list[dict[str, Any]]:
    """Read the cases, draw the figure (to output if given) and return each
    case's :meth:`CaseResult.summary`."""
    if labels is not None and len(labels) != len(cases):
        raise ValueError(f"{len(labels)} labels for {len(cases)} cases")
    if not 1 <= len(cases) <= len(COLOURS):
        raise ValueError(f"1 to {len(COLOURS)} cases, got {len(cases)}")
    results = [read_case(c, labels[i] if labels else None) for i, c in enumerate(cases)]
    plot_comparison(results, output, title)
    return [r.summary() for r in results]


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m granularfoam.compare",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("cases", nargs="+", type=Path, help="finished silo cases")
    ap.add_argument("--labels", nargs="+", help="one label per case (default: folder names)")
    ap.add_argument("--output", "-o", type=Path, default=Path("compare.png"),
                    help="the figure (PNG)")
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--title")
    ap.add_argument("--caps", action="store_true",
                    help="only report the mu(I) caps of each case (mu_i_caps), no figure")
    args = ap.parse_args(argv)
    try:
        if args.caps:
            print(json.dumps({str(c): mu_i_caps(c) for c in args.cases}, indent=2))
            return 0
        summary = compare_cases(args.cases, args.labels, args.output, args.title)
    except (FileNotFoundError, ValueError) as e:
        print(f"granularfoam.compare: {e}", file=sys.stderr)
        return 1
    text = json.dumps(summary, indent=2)
    if args.json:
        args.json.write_text(text + "\n")
    print(text)
    print(f"granularfoam.compare: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
