# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Checks of a silo run that cannot be tuned: is it steady, does it balance.

- steady: the log of the steady criterion (granularSteadyState);
- force balance: the weight of the material against the vertical forces on
  the walls, the outlet and the top, from OpenFOAM's own ``forces`` function
  object (pressure + viscous), and the walls' share also from granularWallStress;
- mass balance: the volume flux out of the outlet against the flux in at the top;
- bounds: the fraction of bin and hopper cells at thetaMin and at nuMax (for
  the mu(I) law: the cells and wall faces at its caps, nuMax and pMin);
- shape: Janssen-like saturation in the bin, the maximum near the transition,
  decay toward the outlet;
- the bin's stress ratio sigma_rr/sigma_zz in the bulk (the paper: 1).

Of these, five pass or fail (:func:`verdicts`): the steady state reached,
no NaN or Inf in the latest fields and wall-stress tables, no negative wall
normal stress (the material pulling on the wall), a discharge going the
right way (out of the outlet, in at the top) and the forces balancing
(within 2% of the weight, :data:`FORCE_BALANCE_TOLERANCE`).

Command line: ``granularfoam-check CASE [--log LOG] [--json FILE]``: exit 0
if all five pass, 1 if one fails (the failures are printed), 2 if an input
is missing (the message names it).  ``granularfoam-check --before-run CASE``
runs the pre-flight checks instead (granularfoam.preflight).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from foamlib import FoamCase, FoamFile

from .case import (case_density, case_geometry, case_gravity, require_hopper_silo,
                   resolve_parameter)
from .flowfield import read_flow_field
from .foam import EnvironmentMissing, read_log, require
from .results import TOP_CORNER, read_history, read_wall_profile

SOLVER_LOG = "log.granularPimpleFoam"
#: |residual| of the force balance (a fraction of the weight) that fails the
#: check: twice the steady criterion's (steadyForceBalance 0.01), which also
#: counts the momentum flux that OpenFOAM's forces leave out
FORCE_BALANCE_TOLERANCE = 0.02
#: sigma_n below -this fraction of the largest |sigma_n| fails the check (the
#: steady criterion's negativeStressTolerance in the tutorial's controlDict)
NEGATIVE_STRESS_TOLERANCE = 1e-3
#: A volume flux [m3/s] this small counts as zero (a silo at rest)
FLUX_NOISE = 1e-12
#: The fields of the latest write that must be finite
FIELDS = ("U", "p", "p_rgh", "theta", "nu")


def _numbers(line: str) -> list[float]:
    return [float(v) for v in line.replace("(", " ").replace(")", " ").split()]


def last_row(path: str | Path) -> list[float]:
    """The last data row of an OpenFOAM postProcessing .dat file, parentheses removed."""
    rows = [l for l in Path(path).read_text().splitlines()
            if l.strip() and not l.lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return _numbers(rows[-1])


def _latest_dat(case: Path, name: str, file: str) -> Path:
    base = case / "postProcessing" / name
    files = sorted(base.glob(f"*/{file}"), key=lambda p: float(p.parent.name))
    if not files:
        raise FileNotFoundError(f"no {file} under {base}")
    return files[-1]


def solver_log(case: str | Path) -> str:
    """The name of a case's solver log: the newer of ``log.granularPimpleFoam``
    (granularfoam-run's, and the Allrun's copy after a run that succeeded)
    and ``log.granularPimpleFoam.run`` (the Allrun's own, also after a run
    that failed); SOLVER_LOG if neither exists."""
    case = Path(case)
    logs = [p for p in (case / SOLVER_LOG, case / f"{SOLVER_LOG}.run") if p.is_file()]
    if not logs:
        return SOLVER_LOG
    return max(logs, key=lambda p: p.stat().st_mtime).name


def steady_time(case: str | Path, log: str = SOLVER_LOG) -> float | None:
    """The time at which granularSteadyState declared the steady state, or None.

    FileNotFoundError naming the log if the case has none."""
    return read_log(Path(case) / log).steady_time


def _rho_g(case: Path) -> tuple[float, float]:
    """rho [kg/m3] and |g| [m/s2] of a case (transportProperties, constant/g)."""
    rho, g = case_density(case), case_gravity(case)
    if rho is None or g is None:
        raise ValueError(f"{case}: no rho in transportProperties or no constant/g")
    return rho, g


def mesh_volume(case: str | Path) -> float:
    """Total cell volume [m3] (checkMesh's figure in log.checkMesh if present)."""
    log = Path(case) / "log.checkMesh"
    if log.exists():
        m = re.search(r"Total volume = (\S+)\.?\s", log.read_text())
        if m:
            return float(m.group(1).rstrip("."))
    require("checkMesh")
    out = subprocess.run(["checkMesh", "-case", str(case), "-constant", "-noTopology"],
                         capture_output=True, text=True, check=True).stdout
    m = re.search(r"Total volume = (\S+)", out)
    if not m:
        raise RuntimeError("checkMesh printed no total volume")
    return float(m.group(1).rstrip("."))


def force_balance(case: str | Path) -> dict[str, float]:
    """Vertical force balance [N] of the latest write: walls + outlet + top = weight.

    The forces function objects (rhoInf 1, so kinematic) give the force of the
    material on each patch group; at a steady state (momentum flux negligible) their sum is the
    weight rho g V, pointing down.
    """
    case = Path(case)
    rho, g = _rho_g(case)
    weight = rho * g * mesh_volume(case)
    # forces with rhoInf 1 (kinematic, m4/s2): times rho gives N
    fz = {name: rho * last_row(_latest_dat(case, f"forces{name}", "force.dat"))[3]
          for name in ("Walls", "Outlet", "Top")}
    # granularWallStress's own integral of the walls (history: Fn + Ft per patch)
    hist = read_history(case)
    cols = hist.columns
    walls_fo = sum(cols[f"{p}:{c}_z"][-1] for p in ("binWall", "hopperWall")
                   for c in ("Fn", "Ft"))
    total = fz["Walls"] + fz["Outlet"] + fz["Top"]
    return {
        "weight": weight,
        "walls": -fz["Walls"], "outlet": -fz["Outlet"], "top": -fz["Top"],
        "walls_granularWallStress": -walls_fo,
        "residual": (-total - weight) / weight,
        "walls_difference": (walls_fo - fz["Walls"]) / weight,
    }


def mass_balance(case: str | Path) -> dict[str, float]:
    """Volume fluxes [m3/s] out of the outlet and in at the top (latest write)."""
    case = Path(case)
    out = last_row(_latest_dat(case, "fluxOutlet", "surfaceFieldValue.dat"))[1]
    top = last_row(_latest_dat(case, "fluxTop", "surfaceFieldValue.dat"))[1]
    return {"outflow": out, "inflow": -top,
            "residual": (out + top) / max(abs(out), 1e-300)}


def discharge_problem(mb: Mapping[str, float]) -> str | None:
    """Why the fluxes of :func:`mass_balance` are not a silo's discharge
    (reversed: material in at the outlet or out at the top; or nothing out),
    or None."""
    if mb["outflow"] < -FLUX_NOISE or mb["inflow"] < -FLUX_NOISE:
        return (f"the flow is reversed: {mb['outflow']:.4g} m3/s out of the outlet, "
                f"{mb['inflow']:.4g} m3/s in at the top (postProcessing/fluxOutlet, "
                "fluxTop); are Uoutlet and Utop (0 0 -v)?")
    if not mb["outflow"] > FLUX_NOISE:
        return (f"nothing leaves the outlet ({mb['outflow']:.4g} m3/s, "
                "postProcessing/fluxOutlet): not a discharging silo; "
                "Uoutlet = (0 0 -vout) needs vout > 0")
    return None


def _cell_centres(case: Path, time: str) -> np.ndarray:
    c = FoamCase(case)
    if not (case / time / "C").exists():
        require("postProcess")
        subprocess.run(["postProcess", "-case", str(case), "-func", "writeCellCentres",
                        "-time", time], capture_output=True, check=True)
    return np.asarray(c[time]["C"].internal_field, dtype=float)


def bounds_report(case: str | Path, time: str | None = None) -> dict[str, Any]:
    """Fractions of bin and hopper cells at thetaMin and at nuMax."""
    case = Path(case)
    c = FoamCase(case)
    time = time or str(c[-1].name)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        theta_min = float(resolve_parameter(case, tp["thetaMin"].value))
        nu_max = float(resolve_parameter(case, tp["exponentialCoeffs"]["nuMax"].value))
    theta = np.asarray(c[time]["theta"].internal_field, dtype=float)
    nu = np.asarray(c[time]["nu"].internal_field, dtype=float)
    z = _cell_centres(case, time)[:, 2]
    zt = case_geometry(case).hopper_height
    out: dict[str, Any] = {"time": time, "thetaMin": theta_min, "nuMax": nu_max}
    for zone, m in (("bin", z > zt), ("hopper", z <= zt)):
        out[zone] = {
            "cells": int(m.sum()),
            "at_thetaMin": float(np.mean(theta[m] <= theta_min * (1 + 1e-9))),
            "at_nuMax": float(np.mean(nu[m] >= nu_max * (1 - 1e-9))),
            "theta_range": [float(theta[m].min()), float(theta[m].max())],
            "nu_range": [float(nu[m].min()), float(nu[m].max())],
        }
    return out


def mu_i_caps(case: str | Path, time: str | None = None) -> dict[str, Any]:
    """Where a mu(I) case is at its caps at a time (default: latest): the
    cells at nuMax and with p < pMin, as counts and fractions of the bin's
    and the hopper's cells, the radii r/R of the bin's capped cells, and
    the wall faces at nuMax (their nu is the adjacent cell's)."""
    case = Path(case)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        if tp["viscosityLaw"] != "muI":
            raise ValueError(f"{case}: viscosityLaw is {tp['viscosityLaw']}, not muI")
        coeffs = tp["muICoeffs"]
        nu_max = float(resolve_parameter(case, getattr(coeffs["nuMax"], "value",
                                                        coeffs["nuMax"])))
        p_min = float(resolve_parameter(case, getattr(coeffs["pMin"], "value", coeffs["pMin"])))
    field = read_flow_field(case, None if time is None else float(time))
    t = FoamCase(case)[f"{field.time:g}"]
    if field.nu is None:
        raise ValueError(f"{case}: no nu written at t = {field.time:g} (writeNu true)")
    p = np.asarray(t["p"].internal_field, dtype=float)
    at_max = field.nu >= nu_max * (1 - 1e-9)
    at_min = p < p_min
    geo = case_geometry(case)
    out: dict[str, Any] = {"time": f"{field.time:g}", "nuMax": nu_max, "pMin": p_min,
                           "cells": int(at_max.size), "at_nuMax": int(at_max.sum()),
                           "at_pMin": int(at_min.sum())}
    for zone, m in (("bin", field.z > geo.hopper_height), ("hopper", field.z <= geo.hopper_height)):
        out[zone] = {"cells": int(m.sum()),
                     "at_nuMax": int((at_max & m).sum()),
                     "at_nuMax_fraction": float((at_max & m).sum() / max(m.sum(), 1)),
                     "at_pMin": int((at_min & m).sum())}
    in_bin = at_max & (field.z > geo.hopper_height)
    if in_bin.any():
        out["bin"]["at_nuMax_r_over_R"] = [float(field.r[in_bin].min() / geo.bin_radius),
                                           float(field.r[in_bin].max() / geo.bin_radius)]
    nu_b = t["nu"].boundary_field
    for wall in ("binWall", "hopperWall"):
        v = np.atleast_1d(np.asarray(nu_b[wall]["value"], dtype=float))
        out[wall] = {"faces_at_nuMax": int((v >= nu_max * (1 - 1e-9)).sum()),
                     "nu_range": [float(v.min()), float(v.max())]}
    return out


def profile_shape(case: str | Path, time: str | None = None) -> dict[str, Any]:
    """The qualitative shape of the wall normal stress profile.

    bin_saturates: in the bin, sigma_n grows with depth but less in the lower
    half than in the upper half, and stays below half the hydrostatic value;
    peak_near_transition: the largest sigma_n lies within 0.3 hopper heights
    of the transition; decays_to_outlet: sigma_n at the lowest wall face is
    below 0.3 of the maximum.  Faces within TOP_CORNER of the free surface
    are not used (a singularity).
    """
    case = Path(case)
    geo = case_geometry(case)
    prof = read_wall_profile(case, time)
    rho, g = _rho_g(case)
    zt, H = geo.hopper_height, geo.free_surface_height
    # The top corner is left out (results.TOP_CORNER)
    keep = prof.z < H - TOP_CORNER
    z, s = prof.z[keep], prof.sigma_n[keep]
    b = z > zt

    def at(zq: float) -> float:
        return float(np.interp(zq, z[b], s[b]))

    top, mid, bottom = at(H - 0.05), at(0.5 * (zt + H)), at(zt + 0.05)
    hydro = rho * g * (H - zt - 0.05)
    i = int(np.argmax(s))
    return {
        "sigma_bin": [top, mid, bottom],
        "bin_saturates": bool(bottom > mid > top and (bottom - mid) < (mid - top)
                              and bottom < 0.5 * hydro),
        "z_max": float(z[i]), "sigma_max": float(s[i]),
        "peak_near_transition": bool(abs(z[i] - zt) < 0.3 * zt),
        "sigma_outlet": float(s[0]),
        "decays_to_outlet": bool(s[0] < 0.3 * s[i]),
    }


def stress_ratio(case: str | Path, time: str | None = None,
                 wall_gap: float = 0.05, end_gap: float = 0.3) -> dict[str, float]:
    """The bin's stress ratio K = sigma_rr/sigma_zz in the bulk.

    sigma_ii = p - 2 nu dU_i/dx_i (compressive positive, kinematic), over the
    bin cells more than wall_gap [m] from the wall and more than end_gap [m]
    from the free surface and the transition.  The paper: K = 1, since the
    viscous stress has no normal stress difference in developed flow.
    """
    case = Path(case)
    c = FoamCase(case)
    time = time or str(c[-1].name)
    if not (case / time / "grad(U)").exists():
        require("postProcess")
        subprocess.run(["postProcess", "-case", str(case), "-func", "grad(U)",
                        "-time", time], capture_output=True, check=True)
    grad = np.asarray(c[time]["grad(U)"].internal_field, dtype=float)
    p = np.asarray(c[time]["p"].internal_field, dtype=float)
    nu = np.asarray(c[time]["nu"].internal_field, dtype=float)
    C = _cell_centres(case, time)
    geo = case_geometry(case)
    r, z = np.hypot(C[:, 0], C[:, 1]), C[:, 2]
    m = ((r < geo.bin_radius - wall_gap) & (z > geo.hopper_height + end_gap)
         & (z < geo.free_surface_height - end_gap))
    s_rr = p[m] - 2 * nu[m] * grad[m, 0]          # d Ux/dx (radial on the wedge)
    s_zz = p[m] - 2 * nu[m] * grad[m, 8]          # d Uz/dz
    K = s_rr / s_zz
    return {"cells": int(m.sum()), "K_mean": float(K.mean()),
            "K_min": float(K.min()), "K_max": float(K.max())}


def negative_wall_stress(case: str | Path, time: str | None = None,
                         tolerance: float = NEGATIVE_STRESS_TOLERANCE) -> dict[str, Any]:
    """Wall faces (all of them, the top corner too) where sigma_n < 0 by
    more than ``tolerance`` of the largest |sigma_n|: the material pulling on
    the wall, which a granular material cannot do."""
    prof = read_wall_profile(case, time)
    scale = float(np.nanmax(np.abs(prof.sigma_n))) if len(prof) else 0.0
    neg = prof.sigma_n < -tolerance * scale
    out: dict[str, Any] = {"time": prof.time, "faces": len(prof),
                           "negative": int(neg.sum())}
    if neg.any():
        i = int(np.argmin(prof.sigma_n))
        out.update({"sigma_n_min": float(prof.sigma_n[i]), "z_min": float(prof.z[i]),
                    "patch": str(prof.patch[i])})
    return out


def _values(field: Any) -> list[np.ndarray]:
    """The numbers of a foamlib field: internal and boundary values (an
    initial field's unexpanded ``uniform $name`` is not a number: left out)."""
    arrays = []
    try:
        arrays.append(np.asarray(field.internal_field, dtype=float).ravel())
    except (TypeError, ValueError):
        pass
    for patch in field.boundary_field.values():
        if not isinstance(patch, Mapping):
            continue
        for key in ("value", "gradient"):
            if key in patch:
                try:
                    arrays.append(np.asarray(patch[key], dtype=float).ravel())
                except (TypeError, ValueError):
                    pass
    return arrays


def non_finite(case: str | Path, time: str | None = None) -> list[str]:
    """Where the latest write (or ``time``) and its wall-stress tables hold
    NaN or Inf: ['U at t = 60 (3 values)', 'wall stress binWall.dat', ...]."""
    case = Path(case)
    c = FoamCase(case)
    if not len(c):
        raise FileNotFoundError(f"{case}: no time folders")
    t = c[-1] if time is None else c[time]
    found = []
    for name in FIELDS:
        if name in t:
            bad = sum(int((~np.isfinite(a)).sum()) for a in _values(t[name]))
            if bad:
                found.append(f"{name} at t = {t.name} ({bad} values)")
    prof = read_wall_profile(case, None)
    for col in ("sigma_n", "tau_w"):
        bad = int((~np.isfinite(getattr(prof, col))).sum())
        if bad:
            found.append(f"wall stress {col} at t = {prof.time} ({bad} faces)")
    return found


def verdicts(case: str | Path, log: str = SOLVER_LOG,
             tolerance: float = FORCE_BALANCE_TOLERANCE) -> list[dict[str, Any]]:
    """The five checks that pass or fail: [{'check', 'passed', 'message'}].

    FileNotFoundError or ValueError (naming the file) if an input is missing."""
    case = Path(case)
    out = []
    summary = read_log(case / log)
    steady = summary.steady_time
    out.append({"check": "steady", "passed": steady is not None,
                "message": (f"steady state reached at t = {steady:g} s ({log})"
                            if steady is not None else
                            f"{log} has no 'steady state reached': the run ended at "
                            f"t = {summary.time} s without the steady state"
                            + (f" ({summary.fatal})" if summary.fatal else ""))})
    nan = non_finite(case)
    out.append({"check": "finite", "passed": not nan,
                "message": "no NaN or Inf in " + ", ".join(FIELDS) + " and the wall stress"
                if not nan else "NaN or Inf in " + "; ".join(nan)})
    neg = negative_wall_stress(case)
    out.append({"check": "wall_normal_stress", "passed": neg["negative"] == 0,
                "message": (f"sigma_n >= 0 (to {NEGATIVE_STRESS_TOLERANCE:g} of its largest) on "
                            f"all {neg['faces']} wall faces at t = {neg['time']}"
                            if neg["negative"] == 0 else
                            f"sigma_n < 0 (the material pulling on the wall) on "
                            f"{neg['negative']} of {neg['faces']} wall faces at t = "
                            f"{neg['time']}: down to {neg['sigma_n_min']:.4g} Pa at "
                            f"z = {neg['z_min']:.3g} m ({neg['patch']}); is constant/hRef "
                            "the top's height?")})
    if nan:
        for name in ("discharge", "force_balance"):
            out.append({"check": name, "passed": False,
                        "message": "not computed: the fields are not finite"})
        return out
    mb = mass_balance(case)
    problem = discharge_problem(mb)
    out.append({"check": "discharge", "passed": problem is None,
                "message": (f"the outlet is an outflow ({mb['outflow']:.4g} m3/s) and the "
                            f"top an inflow ({mb['inflow']:.4g} m3/s)" if problem is None
                            else problem)})
    fb = force_balance(case)
    ok = bool(np.isfinite(fb["residual"]) and abs(fb["residual"]) <= tolerance)
    out.append({"check": "force_balance", "passed": ok,
                "message": f"walls + outlet + top = weight to {fb['residual']:+.1e} of it "
                           f"(walls {fb['walls']:.4g} N, outlet {fb['outlet']:.4g} N, top "
                           f"{fb['top']:.4g} N, weight {fb['weight']:.4g} N; "
                           f"tolerance {tolerance:.0%})"})
    return out


def check_silo(case: str | Path, log: str = SOLVER_LOG) -> dict[str, Any]:
    """All the checks of a finished silo run (the figures; :func:`verdicts`
    says which pass).  One that cannot be computed holds {'error': why}."""
    case = Path(case)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        law = tp.get("viscosityLaw", "exponential")
    items = {"force_balance": force_balance, "mass_balance": mass_balance,
             "bounds": mu_i_caps if law == "muI" else bounds_report,
             "shape": profile_shape, "stress_ratio": stress_ratio}
    out: dict[str, Any] = {"steady_time": steady_time(case, log)}
    for name, fn in items.items():
        try:
            out[name] = fn(case)
        except (ValueError, IndexError, FileNotFoundError,
                subprocess.CalledProcessError) as e:
            out[name] = {"error": str(e)}
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """granularfoam-check: the checks of a finished silo run (or, with
    --before-run, of a case about to run)."""
    # the module's docstring without its Sphinx roles (:func:`x` -> x)
    ap = argparse.ArgumentParser(prog="granularfoam-check",
                                 description=re.sub(r":\w+:`([^`]*)`", r"\1", __doc__),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", type=Path)
    ap.add_argument("--log", default=None,
                    help=f"the solver log in CASE (default: the newer of {SOLVER_LOG} "
                         f"and {SOLVER_LOG}.run, which a failed Allrun leaves)")
    ap.add_argument("--json", type=Path, help="write the checks to this file")
    ap.add_argument("--before-run", action="store_true",
                    help="the pre-flight checks of a case before its solver runs")
    ap.add_argument("--quiet", action="store_true", help="print only the failures")
    args = ap.parse_args(argv)
    prog = "granularfoam-check"
    if args.before_run:
        from .preflight import PreflightError, preflight
        try:
            report = preflight(args.case)
        except (PreflightError, FileNotFoundError) as e:
            # the case's own name when run in it (Allrun: '.')
            name = args.case.resolve().name if str(args.case) == "." else args.case
            print(f"{prog}: {name} must not be run: {e}", file=sys.stderr)
            return 1
        # what could not be checked is said even with --quiet
        unchecked = report["discharge"].get("unchecked")
        if unchecked:
            print(f"{prog}: warning: {unchecked}", file=sys.stderr)
        if not args.quiet:
            flux = ("outlet outflow" + (" (the top's inflow not checked)" if unchecked
                                        else " and top inflow of the same flux"))
            print(f"{prog}: {args.case}: pre-flight checks passed (constant/hRef, "
                  f"caseParameters keywords, {flux})")
        return 0
    log = args.log or solver_log(args.case)
    try:
        require_hopper_silo(args.case, prog)
        result = {"checks": verdicts(args.case, log), **check_silo(args.case, log)}
    except (FileNotFoundError, ValueError, KeyError, EnvironmentMissing,
            subprocess.CalledProcessError) as e:
        what = e.args[0] if isinstance(e, KeyError) and e.args else e
        hint = (" (a log of another name: --log NAME)"
                if "no solver log" in str(what) else "")
        print(f"{prog}: cannot check {args.case}: {what}{hint}", file=sys.stderr)
        return 2
    failed = [c for c in result["checks"] if not c["passed"]]
    text = json.dumps(result, indent=2)
    if args.json:
        args.json.write_text(text + "\n")
    if not args.quiet:
        print(text)
    for c in result["checks"]:
        if not c["passed"] or not args.quiet:
            print(f"{prog}: {'passed' if c['passed'] else 'FAILED'}: {c['check']}: "
                  f"{c['message']}", file=sys.stderr if not c["passed"] else sys.stdout)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
