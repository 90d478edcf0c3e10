# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Analysis of a case: the fits of its wall stress (Janssen in the bin, Walker
in the hopper), its shear band, and the study's summary of it.

``granularfoam-fit CASE`` reads the latest granularWallStress tables, fits,
and writes fit.json and the figures (Fig. 5 style) into the case.
``granularfoam-results CASE --output-dir DIR`` is the whole results step: the
fit and its figures, the Fig. 4 style flow field, and the ParaView images.
:func:`analyse_case` is everything granularfoam-study reads from a finished
case (cached in the case).

Shear band width (:func:`shear_band_width`): at mid-bin height, the
velocity deficit d(r) = 1 - w(r)/w_c (w = -u_z the downward velocity, w_c
its value at the cell nearest the axis) grows from 0 in the plug to d_w at
the wall (the slip velocity).  The width is the distance from the wall over
which d falls to ``BAND_FRACTION`` (10%) of d_w, in particle diameters;
between cell centres d is interpolated log-linearly (exact for an
exponential band).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
from foamlib import FoamCase

from . import age, checks, en1991
from .case import (GEOMETRY_FILE, PARAMETERS_FILE, case_density, case_geometry, case_gravity,
                   foam_file, read_case_parameters, require_hopper_silo)
from .checks import (discharge_problem, mass_balance, negative_wall_stress, non_finite,
                     solver_log)
from .foam import read_log
from .fits import (JANSSEN_PHI_W_BOUNDS, WALKER_F_BOUNDS, WALKER_PHI_BOUNDS, SiloFit, at_bound,
                   fit_silo)
from .flowfield import plot_flow_field, read_flow_field
from .geometry import SiloGeometry
from .plotting import plot_wall_friction, plot_wall_normal_stress
from .results import (DEFAULT_NAME, TABLE_COLUMNS, TOP_CORNER, WallProfile,
                      read_wall_profile, write_times)
from .sweep import write_atomic

#: The shear band edge: where the velocity deficit is this fraction of the wall's
BAND_FRACTION = 0.1
#: The study's analysis of a case, cached in the case (:func:`analyse_case`)
ANALYSIS_FILE = "study-analysis.json"
ANALYSIS_VERSION = 2


def fit_profile(profile: WallProfile, geometry: SiloGeometry, rho: float,
                g: float = 9.81, K: float | None = 1.0,
                top_corner: float = TOP_CORNER) -> SiloFit:
    """Fit Janssen to the binWall faces and Walker to the hopperWall faces of a profile.

    Bin faces within top_corner [m] of the free surface are left out: the
    corner of the free surface and the wall is a stress singularity.
    """
    b, h = profile.select("binWall"), profile.select("hopperWall")
    keep = b.z < geometry.free_surface_height - top_corner
    b = WallProfile(**{c: getattr(b, c)[keep] for c in (*TABLE_COLUMNS, "patch")},
                    time=b.time)
    return fit_silo(b.z, b.sigma_n, h.z, h.sigma_n, geometry, rho, g, K=K)


#: Janssen lengths L = D/(4 K mu_w) below the free surface from which the
#: bin counts as saturated: sigma_v has reached 1 - exp(-2) = 86% of its
#: asymptote there
SATURATION_DEPTHS = 2.0


def _mean(values: np.ndarray, weights: np.ndarray) -> float:
    return float(np.sum(values * weights) / np.sum(weights))


def measured_wall_friction(profile: WallProfile, fit: SiloFit,
                           geometry: SiloGeometry) -> dict[str, Any]:
    """The measured wall friction mu_w = tau_w/sigma_n of the wall faces
    (area-weighted means): over the bin's saturated part (deeper than
    SATURATION_DEPTHS Janssen lengths of the fit, the free-surface corner
    left out) and over the hopper.  Each entry: mu_w, its angle atan(mu_w)
    [deg], the faces and their z range [m]; None where there is no face
    (a bin too short to saturate)."""
    L = geometry.bin_diameter / (4 * fit.janssen.K * max(fit.janssen.mu_w, 1e-12))
    z_sat = geometry.free_surface_height - SATURATION_DEPTHS * L
    b, h = profile.select("binWall"), profile.select("hopperWall")
    parts = {
        "bin_saturated": (b, (b.z <= z_sat) & (b.z < geometry.free_surface_height - TOP_CORNER),
                          f"binWall faces below z = {z_sat:.3g} m ({SATURATION_DEPTHS:g} Janssen "
                          f"lengths D/(4 K tan phi_w) = {L:.3g} m under the free surface)"),
        "hopper": (h, np.ones(len(h), dtype=bool), "all hopperWall faces"),
    }
    out: dict[str, Any] = {"what": "measured: mu_w = tau_w/sigma_n on the wall faces, "
                                   "area-weighted mean"}
    for name, (prof, m, where) in parts.items():
        m = m & np.isfinite(prof.mu_w)
        if not m.any():
            out[name] = None
            out[f"{name}_why"] = f"no face: {where}"
            continue
        mu = _mean(prof.mu_w[m], prof.area[m])
        out[name] = {"mu_w": mu, "angle": float(np.degrees(np.arctan(mu))),
                     "faces": int(m.sum()),
                     "z_range": [float(prof.z[m].min()), float(prof.z[m].max())],
                     "where": where}
    return out


BOUNDS_TEXT = {"phi": f"phi hit its bound {WALKER_PHI_BOUNDS} deg",
               "phi_w_bin": f"phi_w (bin) hit its bound {JANSSEN_PHI_W_BOUNDS} deg",
               "phi_w_hopper": f"phi_w/phi (hopper) hit its bound {WALKER_F_BOUNDS}"}


def case_title(case: str | Path, time: str | float | None = None) -> str:
    """What a case is, for a figure's title: the silo (D, bin height, hopper
    half-angle, outlet), mu, lambda/dp, vout, the mesh and the time."""
    case = Path(case)
    parts = []
    gpath = case / GEOMETRY_FILE
    if gpath.is_file():
        info = json.loads(gpath.read_text())
        g = SiloGeometry.from_json(gpath)
        parts.append(f"D = {g.bin_diameter:g} m, bin {g.bin_height:g} m, hopper "
                     f"{g.hopper_half_angle:.3g}°, outlet {g.outlet_diameter:g} m")
        res = info.get("resolution", {})
        mesh = f"{res.get('name', 'custom')} mesh ({info.get('n_cells', '?')} cells)"
    else:
        mesh = ""
    second = []
    if (case / PARAMETERS_FILE).is_file():
        try:
            p = read_case_parameters(case)
            second.append(rf"$\mu$ = {p['mu']:g}, $\lambda/d_p$ = {p['slipRatio']:.3g}, "
                          rf"$v_{{out}}$ = {100 * p['vout']:.3g} cm/s")
        except (ValueError, FileNotFoundError):
            pass
    if mesh:
        second.append(mesh)
    if time is not None:
        second.append(f"t = {float(time):g} s")
    if second:
        parts.append(", ".join(second))
    return "\n".join(parts) or case.resolve().name


def summary_lines(summary: dict[str, Any]) -> list[str]:
    """The terminal summary of a fit.json: fitted and measured wall friction,
    each said what it is, and a warning for every fit on a bound."""
    s = summary
    lines = [f"fitted (Janssen bin / Walker hopper, K = {s['K']:.3g}"
             f"{' fixed' if s['K_fixed'] else ''}): phi = {s['phi']:.2f} ± {s['phi_err']:.2f} deg, "
             f"phi_w bin = {s['phi_w_bin']:.2f} ± {s['phi_w_bin_err']:.2f} deg, "
             f"phi_w hopper = {s['phi_w_hopper']:.2f} ± {s['phi_w_hopper_err']:.2f} deg; "
             f"RMS {s['rms_bin']:.3g} Pa (bin), {s['rms_hopper']:.3g} Pa (hopper)"]
    m = s.get("wall_friction", {}).get("measured", {})
    parts = []
    for key, label in (("bin_saturated", "bin (saturated part)"), ("hopper", "hopper")):
        e = m.get(key)
        parts.append(f"{label} {e['mu_w']:.3f} ({e['angle']:.2f} deg, {e['faces']} faces)"
                     if e else f"{label}: none ({m.get(key + '_why', '')})")
    if m:
        lines.append("measured mu_w = tau_w/sigma_n along the wall (mean): " + ", ".join(parts))
    for name in s.get("at_bound", []):
        lines.append(f"WARNING: {BOUNDS_TEXT[name]}: the fit is not determined by the "
                     "profile (do not use it; check the run: granularfoam-check)")
    return lines


def fit_case(case: str | Path, name: str = DEFAULT_NAME, time: str | None = None,
             rho: float | None = None, g: float | None = None, K: float | None = 1.0,
             output_dir: str | Path | None = None) -> tuple[SiloFit, dict[str, Any]]:
    """Fit a case's wall stresses (default: latest time); write fit.json and PNGs.

    rho [kg/m3] and g [m/s2] default to the case's transportProperties and
    constant/g (else 1000 and 9.81); K fixed (default 1) or None to fit it.
    Returns the fit and the fit.json content.
    """
    case = Path(case)
    out = case if output_dir is None else Path(output_dir)
    out.mkdir(parents=True, exist_ok=True)
    geometry = case_geometry(case)
    rho = rho if rho is not None else (case_density(case) or 1000.0)
    g = g if g is not None else (case_gravity(case) or 9.81)
    profile = read_wall_profile(case, time, name)
    fit = fit_profile(profile, geometry, rho, g, K)
    summary = {"case": case.resolve().name, "time": profile.time, "function_object": name,
               **fit.summary()}
    summary["wall_friction"] = {
        "fitted": {"what": "phi_w of the fits of sigma_n: Janssen (bin) and Walker "
                           f"(hopper), K = {fit.janssen.K:g}"
                           + (" fixed" if fit.janssen.K_fixed else " fitted"),
                   "phi_w_bin": fit.janssen.phi_w, "phi_w_hopper": fit.walker.phi_w,
                   "mu_w_bin": fit.janssen.mu_w,
                   "mu_w_hopper": float(np.tan(np.radians(fit.walker.phi_w)))},
        "measured": measured_wall_friction(profile, fit, geometry)}
    if K is not None:
        # The same fits with the bin's stress ratio K free, for comparison
        free = fit_profile(profile, geometry, rho, g, None).summary()
        summary["K_free"] = {k: free[k] for k in (
            "phi", "phi_err", "phi_w_bin", "phi_w_bin_err", "phi_w_hopper",
            "phi_w_hopper_err", "K", "K_err", "rms_bin", "rms_hopper")}
    (out / "fit.json").write_text(json.dumps(summary, indent=2) + "\n")
    title = case_title(case, profile.time)
    fig = plot_wall_normal_stress(fit, profile, out / "wallNormalStress.png", title=title,
                                  at_bound=summary["at_bound"],
                                  measured=summary["wall_friction"]["measured"])
    en1991.add_to_results(fig, summary, geometry, rho, g, profile, out)  # design curves
    plot_wall_friction(profile, fit, out / "wallFriction.png", title=title,
                       measured=summary["wall_friction"]["measured"])
    return fit, summary


def refuse_bad_run(case: str | Path, time: str | None = None) -> None:
    """ValueError naming the cause if a run's latest write (or ``time``) is
    no result at all: the run failed (its solver log ends in an error, for
    the latest write) or did not reach the steady state (for the latest
    write: an unsteady state is taken only by its time), NaN or Inf in the
    fields or the wall stress,
    sigma_n < 0 on a wall face, or the discharge reversed or zero (material
    in at the outlet or out at the top, or nothing out; if the case has the
    flux tables) (granularfoam.checks)."""
    log = Path(case) / solver_log(case)
    if time is None and log.is_file():
        summary = read_log(log)
        if summary.fatal:
            raise ValueError(
                f"{case}: the run failed ({log.name}: {summary.fatal}): its latest write "
                "is not a result, no results written (granularfoam-check; --time T "
                "for a write of one's own choosing)")
        if summary.steady_time is None:
            end = "" if summary.time is None else f" at t = {summary.time:g} s"
            how = "ended" if summary.ended else "stopped (killed or still running)"
            raise ValueError(
                f"{case}: the run {how}{end} without the steady state ({log.name} has "
                "no 'steady state reached'): its latest write is not a steady "
                "discharge, no results written (granularfoam-check; resume the run, "
                "or --time T for a write of one's own choosing)")
    bad = non_finite(case, time)
    if bad:
        raise ValueError(f"{case}: NaN or Inf in " + "; ".join(bad)
                         + ": no results written (granularfoam-check)")
    neg = negative_wall_stress(case, time)
    if neg["negative"]:
        raise ValueError(
            f"{case}: sigma_n < 0 on {neg['negative']} of {neg['faces']} wall faces at "
            f"t = {neg['time']} (down to {neg['sigma_n_min']:.4g} Pa at z = "
            f"{neg['z_min']:.3g} m): the material pulls on the wall, no results "
            "written; is constant/hRef the top's height? (granularfoam-check)")
    try:
        mb = mass_balance(case)
    except (FileNotFoundError, ValueError):
        return
    problem = discharge_problem(mb)
    if problem:
        raise ValueError(f"{case}: {problem}: no results written (granularfoam-check)")


def case_results(case: str | Path, output_dir: str | Path, time: str | None = None,
                 K: float | None = 1.0, render: bool = True,
                 name: str = DEFAULT_NAME, check: bool = True) -> dict[str, Any]:
    """The results step: every output of a case at one time (default: latest tables).

    Writes into output_dir: fit.json, wallNormalStress.png (Fig. 5 with the
    Janssen/Walker fits), wallFriction.png (mu_w), flowField.png (Fig. 4 style:
    velocity vectors, theta, nu in the r-z section), paraview/*.png
    (pvbatch: U, theta, nu, p, wallNormalStress on the walls; skipped, with the
    reason in results.json, if pvbatch or xvfb-run is missing or render is
    False) and results.json listing them.  Makes sure the case has a .foam
    file for ParaView.  check: first :func:`refuse_bad_run` (ValueError,
    nothing written).
    """
    from .paraview import RenderUnavailable, render_case

    case, out = Path(case), Path(output_dir)
    if check and name == DEFAULT_NAME:
        refuse_bad_run(case, time)
    out.mkdir(parents=True, exist_ok=True)
    _, summary = fit_case(case, name=name, time=time, K=K, output_dir=out)
    t = summary["time"]
    geometry = case_geometry(case)
    field = read_flow_field(case, float(t))
    plot_flow_field(field, geometry, out / "flowField.png", title=case_title(case, t))
    results: dict[str, Any] = {
        "case": case.resolve().name, "time": t,
        "foam_file": foam_file(case).name,
        "files": {"fit": "fit.json", "wall_normal_stress": "wallNormalStress.png",
                  "wall_friction": "wallFriction.png", "flow_field": "flowField.png",
                  "en1991": "en1991.json"},       # written by fit_case's EN 1991-4 step
    }
    results["age"] = age.add_to_results(case, out, float(t), geometry,
                                        geometry.planar_wedge_volume)  # age.png, age.json
    if render:
        try:
            images = render_case(case, out / "paraview", time=float(t))
            results["paraview"] = {k: str(p.relative_to(out)) for k, p in images.items()}
        except RenderUnavailable as e:
            results["paraview"] = {"skipped": str(e)}
    else:
        results["paraview"] = {"skipped": "render=False"}
    (out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    return results


# --- the shear band ----------------------------------------------------------------

def shear_band_width(r: np.ndarray, w: np.ndarray, wall_radius: float,
                     w_wall: float | None = None,
                     fraction: float = BAND_FRACTION) -> float:
    """Shear band width [m] of a downward velocity profile w(r) [m/s] across a bin.

    r: radii [m] of the points (cell centres on a horizontal line), w their
    downward velocity; w_wall: the velocity at the wall (the slip velocity;
    default: extrapolated linearly from the two outermost points).  With the
    deficit d = 1 - w/w_c (w_c at the innermost point) and d_w its wall
    value, the width is the distance from the wall to where d falls to
    ``fraction`` d_w, interpolated log-linearly between points (linearly
    where d <= 0).  NaN if there is no deficit at the wall or the band
    reaches the innermost point (no plug).
    """
    r = np.asarray(r, dtype=float)
    w = np.asarray(w, dtype=float)
    order = np.argsort(r)
    r, w = r[order], w[order]
    if r.size < 2 or r[-1] >= wall_radius:
        raise ValueError("need at least 2 points inside the wall radius")
    if w_wall is None:
        w_wall = w[-1] + (w[-1] - w[-2]) * (wall_radius - r[-1]) / (r[-1] - r[-2])
    rr = np.append(r, wall_radius)
    d = 1.0 - np.append(w, w_wall) / w[0]
    dw = d[-1]
    if not dw > 0:
        return float("nan")
    target = fraction * dw
    for k in range(rr.size - 2, -1, -1):          # inward from the wall
        if d[k] <= target:
            if k == 0:                            # only the innermost point: no plug
                return float("nan")
            r0, r1, d0, d1 = rr[k], rr[k + 1], d[k], d[k + 1]
            if d0 > 0:
                s = math.log(target / d0) / math.log(d1 / d0)
            else:
                s = (target - d0) / (d1 - d0)
            return float(wall_radius - (r0 + s * (r1 - r0)))
    return float("nan")


@dataclass(frozen=True)
class VelocityProfile:
    """Downward velocity w = -u_z [m/s] at height z [m] across the bin: cell
    centres at radii r [m], and the wall's (slip) velocity w_wall at R [m]."""

    z: float
    r: np.ndarray
    w: np.ndarray
    R: float
    w_wall: float


def _rows(z: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    zs = np.unique(np.round(z / tol) * tol)
    return zs


def mid_bin_velocity(case: str | Path, time: str, z: float | None = None) -> VelocityProfile:
    """The bin's velocity profile at height z (default: mid-bin), from the cell
    centres of the two cell rows around z (interpolated linearly in z) and the
    bin wall's face values."""
    case = Path(case)
    geo = case_geometry(case)
    z = 0.5 * (geo.hopper_height + geo.free_surface_height) if z is None else z
    f = read_flow_field(case, float(time))
    in_bin = f.z > geo.hopper_height
    rows = _rows(f.z[in_bin])
    lo, hi = rows[rows <= z], rows[rows >= z]
    if not lo.size or not hi.size:
        raise ValueError(f"{case}: no cell rows around z = {z} m")
    z0, z1 = lo.max(), hi.min()

    def row(zr: float) -> tuple[np.ndarray, np.ndarray]:
        m = in_bin & (np.abs(f.z - zr) < 1e-6)
        i = np.argsort(f.r[m])
        return f.r[m][i], -f.u_z[m][i]

    r0, w0 = row(z0)
    r1, w1 = row(z1)
    s = 0.0 if z1 == z0 else (z - z0) / (z1 - z0)
    w = (1 - s) * w0 + s * np.interp(r0, r1, w1)
    t = FoamCase(case)[time]
    C = np.asarray(t["C"].boundary_field["binWall"]["value"], dtype=float)
    U = np.asarray(t["U"].boundary_field["binWall"]["value"], dtype=float)
    if U.ndim == 1:
        U = np.broadcast_to(U, C.shape)
    i = np.argsort(C[:, 2])
    w_wall = float(-np.interp(z, C[i, 2], U[i, 2]))
    return VelocityProfile(z=float(z), r=r0, w=w, R=geo.bin_radius, w_wall=w_wall)


# --- analysis of one case ----------------------------------------------------------

def profile_summary(profile: WallProfile, geometry: SiloGeometry, rho: float,
                    g: float) -> dict[str, Any]:
    """Largest sigma_n in the bin and on the whole wall [Pa] (the top corner
    left out), its height, and the Janssen/Walker fits (K = 1, and K free)."""
    H, zt = geometry.free_surface_height, geometry.hopper_height
    keep = profile.z < H - TOP_CORNER
    z, s = profile.z[keep], profile.sigma_n[keep]
    b = z > zt
    i = int(np.argmax(s))
    out: dict[str, Any] = {
        "sigma_n_bin_max": float(s[b].max()), "sigma_n_peak": float(s[i]),
        "z_peak": float(z[i]), "sigma_n_outlet": float(s[0]),
    }
    try:
        fit = fit_profile(profile, geometry, rho, g, K=1.0).summary()
        out.update({k: fit[k] for k in ("phi", "phi_err", "phi_w_bin", "phi_w_bin_err",
                                        "phi_w_hopper", "phi_w_hopper_err",
                                        "rms_bin", "rms_hopper")})
        out["at_bound"] = at_bound(fit)
    except (ValueError, RuntimeError) as e:
        out["fit_error"] = str(e)
    try:
        out["K_fit"] = fit_profile(profile, geometry, rho, g, K=None).janssen.K
    except (ValueError, RuntimeError) as e:
        out["K_fit_error"] = str(e)
    return out


def _final_time(case: Path) -> str:
    return write_times(case)[-1]


def analyse_case(case: str | Path, snapshots: Iterable[float] = (),
                 force: bool = False) -> dict[str, Any]:
    """Everything the study reads from a finished case, cached in
    case/study-analysis.json (written atomically; redone when the case's
    final time changes, a snapshot is missing from it, or ``force``)."""
    case = Path(case)
    path = case / ANALYSIS_FILE
    final = _final_time(case)
    wanted = sorted({f"{t:g}" for t in snapshots})
    if path.is_file() and not force:
        old = json.loads(path.read_text())
        if (old.get("version") == ANALYSIS_VERSION and old.get("time") == final
                and all(t in old.get("snapshots", {}) for t in wanted)):
            return old
    geo = case_geometry(case)
    rho = case_density(case) or 1000.0
    g = case_gravity(case) or 9.81
    params = read_case_parameters(case)
    out: dict[str, Any] = {"version": ANALYSIS_VERSION, "case": case.name, "time": final,
                           "steady_time": checks.steady_time(case),
                           **profile_summary(read_wall_profile(case, final), geo, rho, g)}
    try:
        out["K"] = checks.stress_ratio(case, final)["K_mean"]
    except Exception as e:                         # postProcess failed: say so
        out["K_error"] = str(e)
    try:
        out["force_residual"] = checks.force_balance(case)["residual"]
    except Exception as e:
        out["force_error"] = str(e)
    try:
        b = checks.bounds_report(case, final)
        out["cells_at_bounds"] = max(b[z][k] for z in ("bin", "hopper")
                                     for k in ("at_thetaMin", "at_nuMax"))
    except Exception as e:
        out["bounds_error"] = str(e)
    try:
        vp = mid_bin_velocity(case, final)
        width = shear_band_width(vp.r, vp.w, vp.R, vp.w_wall)
        out["shear_band"] = {"z": vp.z, "R": vp.R, "r": vp.r.tolist(),
                             "w": vp.w.tolist(), "w_wall": vp.w_wall,
                             "width": width, "width_dp": width / float(params["dp"])}
    except Exception as e:
        out["shear_band_error"] = str(e)
    times = {float(t): t for t in write_times(case)}
    snaps: dict[str, Any] = {}
    for t in wanted:
        name = next((n for v, n in times.items() if abs(v - float(t)) < 1e-9), None)
        if name is None:
            snaps[t] = {"error": f"no wall-stress table at t = {t} s (the run ended at "
                                 f"t = {final} s)"}
        else:
            snaps[t] = {"time": name, **profile_summary(read_wall_profile(case, name),
                                                        geo, rho, g)}
    out["snapshots"] = snaps
    write_atomic(path, json.dumps(out, indent=2) + "\n")
    return out


# --- the commands --------------------------------------------------------------

def results_main(argv: Sequence[str] | None = None) -> int:
    """granularfoam-results: fit, figures and ParaView images of a case."""
    p = argparse.ArgumentParser(
        prog="granularfoam-results",
        description="The results of a silo case at the latest wall-stress time: "
                    "fit.json, wallNormalStress.png (Fig. 5, Janssen/Walker fits and "
                    "the EN 1991-4 loads), en1991.json, wallFriction.png, flowField.png "
                    "(Fig. 4 style), age.png and age.json (the residence time, if the "
                    "run solved it) and paraview/*.png (pvbatch through xvfb-run), "
                    "listed in results.json.")
    p.add_argument("case", type=Path, help="case folder (meshed by granularfoam-mesh)")
    p.add_argument("--output-dir", type=Path, default=None,
                   help="where to write (default: CASE/results)")
    p.add_argument("--time", default=None, help="time folder (default: the latest)")
    p.add_argument("--name", default=DEFAULT_NAME,
                   help="wall-stress function object name (default: %(default)s)")
    k = p.add_mutually_exclusive_group()
    k.add_argument("--K", type=float, default=1.0,
                   help="Janssen stress ratio, held fixed (default: %(default)s)")
    k.add_argument("--fit-K", action="store_true", help="fit K as well")
    p.add_argument("--no-render", action="store_true", help="skip the ParaView images")
    p.add_argument("--no-check", action="store_true",
                   help="write results even with NaN or sigma_n < 0 in the run")
    args = p.parse_args(argv)
    out = args.output_dir or args.case / "results"
    try:
        require_hopper_silo(args.case, "granularfoam-results", axisymmetric=True)
        r = case_results(args.case, out, args.time, None if args.fit_K else args.K,
                         render=not args.no_render, name=args.name,
                         check=not args.no_check)
    except (FileNotFoundError, ValueError, RuntimeError) as e:
        print(f"granularfoam-results: {e}", file=sys.stderr)
        return 1
    for line in summary_lines(json.loads((out / r["files"]["fit"]).read_text())):
        print(line)
    age_files = [r["age"][k] for k in ("figure", "json") if k in r["age"]]
    print(f"{args.case} t = {r['time']}: results in {out}: "
          + ", ".join([*r["files"].values(), *age_files])
          + (", paraview/ (" + ", ".join(sorted(r["paraview"])) + ")"
             if "skipped" not in r["paraview"]
             else f"; ParaView images skipped: {r['paraview']['skipped']}"))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """granularfoam-fit: Janssen/Walker fit of a case's wall normal stress."""
    p = argparse.ArgumentParser(
        prog="granularfoam-fit",
        description="Fit Janssen (bin) and Walker (hopper, passive state) to the wall "
                    "normal stress of a case (postProcessing/<name>/<time>/"
                    "{binWall,hopperWall}.dat) and write fit.json, wallNormalStress.png "
                    "(Fig. 5) and wallFriction.png.")
    p.add_argument("case", type=Path, help="case folder (meshed by granularfoam-mesh)")
    p.add_argument("--name", default=DEFAULT_NAME,
                   help="wall-stress function object name (default: %(default)s)")
    p.add_argument("--time", default=None, help="time folder (default: the latest)")
    p.add_argument("--rho", type=float, default=None,
                   help="bulk density [kg/m3] (default: transportProperties, else 1000)")
    p.add_argument("--g", type=float, default=None,
                   help="|g| [m/s2] (default: constant/g, else 9.81)")
    k = p.add_mutually_exclusive_group()
    k.add_argument("--K", type=float, default=1.0,
                   help="Janssen stress ratio, held fixed (default: %(default)s)")
    k.add_argument("--fit-K", action="store_true", help="fit K as well")
    p.add_argument("--output-dir", type=Path, default=None,
                   help="where to write fit.json and the PNGs (default: the case)")
    args = p.parse_args(argv)
    try:
        require_hopper_silo(args.case, "granularfoam-fit", axisymmetric=True)
        _, s = fit_case(args.case, args.name, args.time, args.rho, args.g,
                        None if args.fit_K else args.K, args.output_dir)
    except (FileNotFoundError, ValueError, RuntimeError) as e:
        print(f"granularfoam-fit: {e}", file=sys.stderr)
        return 1
    print(f"{args.case} t = {s['time']}:")
    for line in summary_lines(s):
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
