# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's parameter study (Artoni et al. 2009, Figs. 4-12) in one command.

Every run is the silo tutorial with Table 1, except the swept parameter:

- ``mu``: friction coefficient 0.1 ... 0.6 (Figs. 6-7);
- ``slip``: slip length lambda/dp 0.1 ... 50 (Figs. 8-9);
- ``vout``: outlet velocity 1 ... 10 cm/s (Figs. 10-11); the top's plug
  inflow follows;
- ``transient``: vout ramped from 0 to 1 cm/s over 20 s from rest; the wall
  stress at t = 10, 20, 40, 80, 400 s (Fig. 12), with every step at the
  start-up dt (:func:`transient_control`);
- ``shearband``: thetaStar 5 ... 30 at lambda/dp = 0.1 (Fig. 4); the shear
  band width is measured in every steady run, so its dependence on
  lambda/dp comes from the ``slip`` study.

Theta wall variants (``--variant``, repeatable, or ``both``): ``insulated``
(the paper as written) and ``slipWork`` (slipWorkFlux on both walls with
alpha = ``--alpha``, default :func:`calibrated_alpha` of the mesh, calibrated
on Table 1: 0.14 on coarse, 0.28 on standard and fine;
the cases are named slipWork-<alpha>_<case>).  ``--steady`` runs the steady
cases in the tutorial's steady mode (``./Allrun -steady``); the transient's
case always runs as a transient.

Command line::

    granularfoam-study [STUDY ...] [--values STUDY=V1,V2,...] [--sweep NAME=V1,...]
                       [--mesh coarse] [-j 2] [--workdir results/study]
                       [--output DIR] [--set NAME=VALUE] [--control KEY=VALUE]
                       [--variant insulated|slipWork|both] [--alpha A] [--steady]

Cases with the same settings are run once (Table 1 is mu = 0.3, lambda/dp = 1
and vout = 5 cm/s; the transient is the vout = 1 cm/s run).  They run
``-j`` at a time in WORKDIR/<mesh>/<case> (granularfoam.sweep: resumable,
each keeps its logs, progress shown).  Then each case is analysed (Janssen
and Walker fits, the bin's stress ratio, the shear band), and OUTPUT
(default WORKDIR/<mesh>/reproduction) gets results.csv (a variant column),
one figure per paper figure (fig04 ... fig12; a sweep's figure shows every
variant) and profiles/<variant>/<study>-<value>.dat, each written
atomically.

The analysis of a case is granularfoam.analysis (:func:`analysis.analyse_case`:
the fits, the shear band), the figures granularfoam.study_plots.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from foamlib import FoamFile

from .analysis import analyse_case, fit_profile
from .case import (PARAMETERS, case_density, case_geometry, case_gravity, parse_overrides,
                   read_case_parameters, template_dir)
from .flowfield import plot_flow_field, read_flow_field
from .geometry import PRESETS, SiloGeometry
from .plotting import plot_wall_normal_stress
from .results import DEFAULT_NAME, TOP_CORNER, output_dir, read_wall_profile
from .study_plots import (plot_angles_by_variant, plot_profiles_by_variant, plot_shear_band,
                          save_png)
from . import study_tables
from .sweep import Variant, case_state, run_variants, write_atomic

MESH_CELLS = {"coarse": 1200, "standard": 6000, "fine": 24000}
#: The theta wall conditions the study runs (--variant): the paper's insulated
#: wall, or slipWorkFlux (a fraction alpha of the slip work into theta)
WALL_VARIANTS = ("insulated", "slipWork")
#: slipWorkFlux's alpha of the slipWork variant, calibrated on Table 1's
#: phi_w bin = 11.4 deg alone, per mesh: the calibrated value depends on the
#: mesh (docs/reproduction/REPRODUCTION.md, "Calibration").  A mesh without its
#: own calibration (fine) takes the standard mesh's, so that its Table 1 run
#: is the standard study's mesh check.
SLIP_WORK_ALPHA_BY_MESH = {"coarse": 0.14, "standard": 0.28}
SLIP_WORK_ALPHA = SLIP_WORK_ALPHA_BY_MESH["coarse"]


def calibrated_alpha(mesh: str) -> float:
    """The slipWork variant's default alpha on ``mesh``: its own calibration,
    else the standard mesh's."""
    return SLIP_WORK_ALPHA_BY_MESH.get(mesh, SLIP_WORK_ALPHA_BY_MESH["standard"])


WALL_PATCHES = ("binWall", "hopperWall")


@dataclass(frozen=True)
class Study:
    """A one-parameter study: value v of the study sets the case parameter
    ``parameter`` to v * scale; ``fixed`` are its other overrides.  The
    transient study's values are times [s] of one run."""

    name: str
    parameter: str
    unit: str
    label: str
    values: tuple[float, ...]
    scale: float = 1.0
    fixed: Mapping[str, float] = field(default_factory=dict)
    log_axis: bool = False
    figures: tuple[str, str] | None = None      # (stress figure, angles figure)

    def overrides(self, value: float) -> dict[str, float]:
        """The case parameters of one value."""
        if self.name == "transient":
            return dict(self.fixed)
        return {**self.fixed, self.parameter: value * self.scale}


STUDIES: dict[str, Study] = {s.name: s for s in (
    Study("mu", "mu", "-", r"friction coefficient $\mu$",
          (0.1, 0.2, 0.3, 0.4, 0.5, 0.6), figures=("fig06", "fig07")),
    Study("slip", "slipRatio", "-", r"slip length $\lambda/d_p$",
          (0.1, 1, 2, 5, 10, 30, 50), log_axis=True, figures=("fig08", "fig09")),
    Study("vout", "vout", "cm/s", r"outlet velocity $v_{out}$ [cm/s]",
          (1, 2, 5, 10), scale=0.01, figures=("fig10", "fig11")),
    Study("transient", "time", "s", "time t [s]", (10, 20, 40, 80, 400),
          fixed={"vout": 0.01, "rampTime": 20.0}),
    Study("shearband", "thetaStar", "m2/s2", r"$\theta^*$ [m$^2$/s$^2$]",
          (5, 7.5, 10, 15, 20, 25, 30), fixed={"slipRatio": 0.1}),
)}
#: Snapshot times and write intervals are multiples of this [s]
TIME_RESOLUTION = 1e-3


@dataclass(frozen=True)
class PlanItem:
    """One row of results.csv: a study, its value, the case that gives it and,
    for the transient, the time."""

    study: str
    value: float
    case: str
    time: float | None = None
    variant: str = "insulated"


@dataclass
class Plan:
    """What the study runs: the rows, and the distinct cases behind them."""

    items: list[PlanItem]
    variants: list[Variant]
    mesh: str
    studies: dict[str, Study]
    walls: tuple[str, ...] = ("insulated",)
    alpha: float = SLIP_WORK_ALPHA

    def variant(self, name: str) -> Variant:
        return next(v for v in self.variants if v.name == name)


class StudyInputError(ValueError):
    """Bad study input; the message names the item."""


def parse_values(item: str, text: str, study: Study | None = None) -> tuple[float, ...]:
    """'0.1,0.2' -> (0.1, 0.2); StudyInputError naming ``item`` if the list is
    empty or a value is not a number (or not allowed for the study)."""
    words = [w.strip() for w in text.split(",")]
    if not any(words):
        raise StudyInputError(f"{item}: empty value list")
    values = []
    for w in words:
        if not w:
            raise StudyInputError(f"{item}: empty value in {text!r}")
        try:
            v = float(w)
        except ValueError:
            raise StudyInputError(f"{item}: {w!r} is not a number") from None
        if not math.isfinite(v):
            raise StudyInputError(f"{item}: {w!r} is not a finite number")
        if v not in values:
            values.append(v)
    if study is not None:
        for v in values:
            if study.name == "transient":
                if v <= 0:
                    raise StudyInputError(f"{item}: time {v:g} s must be > 0")
            else:
                try:
                    PARAMETERS[study.parameter].check(v * study.scale)
                except ValueError as e:
                    raise StudyInputError(f"{item}: {e}") from None
    return tuple(values)


def _split(item: str, text: str) -> tuple[str, str]:
    name, sep, rest = text.partition("=")
    if not sep or not name.strip():
        raise StudyInputError(f"{item} {text!r}: expected NAME=V1,V2,...")
    return name.strip(), rest


def parse_studies(names: Sequence[str] = (), values: Sequence[str] = (),
                  sweeps: Sequence[str] = ()) -> dict[str, Study]:
    """The studies to run: names (or 'all'), with ``--values STUDY=...`` value
    lists and ``--sweep PARAMETER=...`` studies of any case parameter.
    StudyInputError naming the bad item."""
    chosen: list[str] = []
    for n in names:
        if n == "all":
            chosen += [s for s in STUDIES if s not in chosen]
        elif n in STUDIES:
            chosen += [n] if n not in chosen else []
        else:
            raise StudyInputError(f"unknown study {n!r}; studies: "
                                  f"{', '.join(STUDIES)}, all")
    studies = {n: STUDIES[n] for n in chosen}
    for text in values:
        name, rest = _split("--values", text)
        if name not in STUDIES:
            raise StudyInputError(f"--values {text!r}: unknown study {name!r}; "
                                  f"studies: {', '.join(STUDIES)}")
        s = STUDIES[name]
        studies[name] = replace(s, values=parse_values(f"--values {name}", rest, s))
    numeric = [p.name for p in PARAMETERS.values() if p.kind is float]
    for text in sweeps:
        name, rest = _split("--sweep", text)
        if name not in numeric:
            raise StudyInputError(f"--sweep {text!r}: unknown parameter {name!r}; "
                                  f"parameters: {', '.join(numeric)}")
        if name in studies:
            raise StudyInputError(f"--sweep {name}: given twice")
        p = PARAMETERS[name]
        s = Study(name, name, p.unit, f"{name} [{p.unit}]", ())
        studies[name] = replace(s, values=parse_values(f"--sweep {name}", rest, s))
    if not studies:
        studies = dict(STUDIES)
    return studies


def _template_parameters() -> dict[str, Any]:
    return read_case_parameters(template_dir())


def _template_control(key: str) -> float:
    return float(FoamFile(template_dir() / "system" / "controlDict")[key])


def check_snapshot_time(t: float, parameters: Mapping[str, Any],
                        control: Mapping[str, Any]) -> None:
    """t must be a time step of the run: a multiple of startupDeltaT up to
    startupEndTime (the start-up of the time-step table), then of deltaT."""
    t_start = float(parameters["startupEndTime"])
    dt0 = float(parameters["startupDeltaT"])
    dt = float(control.get("deltaT", _template_control("deltaT")))
    steps = t / dt0 if t <= t_start else (t - t_start) / dt
    if abs(steps - round(steps)) > 1e-6:
        raise StudyInputError(
            f"--values transient: time {t:g} s is not a time step of the run "
            f"(steps of {dt0:g} s to t = {t_start:g} s, then of {dt:g} s)")


def transient_control(parameters: Mapping[str, Any],
                      control: Mapping[str, Any]) -> dict[str, Any]:
    """controlDict overrides of the transient's run: after the start-up it
    keeps stepping at the start-up dt (if that is the smaller), unless the
    overrides set deltaT.  The tutorial's larger dt after the start-up is for
    the steady state, not for a time-resolved transient: at t = 80 s it moved
    the coarse mesh's sigma_n by 4% of its maximum (docs/numerics.md)."""
    ctrl = dict(control)
    if "deltaT" not in ctrl:
        dt0 = float(parameters["startupDeltaT"])
        if dt0 < float(_template_control("deltaT")):
            ctrl["deltaT"] = dt0
    return ctrl


def check_control(control: Mapping[str, Any]) -> None:
    """controlDict overrides: only entries the tutorial's controlDict has."""
    ctrl = FoamFile(template_dir() / "system" / "controlDict")
    for k, v in control.items():
        if k not in ctrl or k in ("functions", "libs"):
            raise StudyInputError(f"--control {k}: the tutorial's controlDict has no "
                                  f"entry {k!r} to set")
        if not isinstance(v, (bool, int, float, str)):
            raise StudyInputError(f"--control {k}: a number, switch or word, got {v!r}")


def case_name(parameters: Mapping[str, Any]) -> str:
    """'reference' for Table 1, else e.g. 'thetaStar-20_slipRatio-0.1'."""
    if not parameters:
        return "reference"
    order = list(PARAMETERS)

    def word(v: Any) -> str:
        return str(v).lower() if isinstance(v, bool) else f"{v:g}"

    return "_".join(f"{k}-{word(parameters[k])}"
                    for k in sorted(parameters, key=order.index))


def _differing(overrides: Mapping[str, Any], template: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in overrides.items():
        t = template.get(k)
        if isinstance(v, bool) or isinstance(t, bool):
            if v != t:
                out[k] = v
        elif t is None or not math.isclose(float(v), float(t), rel_tol=1e-12, abs_tol=0):
            out[k] = float(v)
    return out


def wall_boundary(wall: str, alpha: float = SLIP_WORK_ALPHA) -> dict[str, Any]:
    """The 0.orig boundary overrides of a theta wall variant (sweep.Variant's
    boundary): none for insulated, slipWorkFlux with alpha on both walls
    for slipWork."""
    if wall == "insulated":
        return {}
    if wall != "slipWork":
        raise StudyInputError(f"--variant {wall!r}: one of {', '.join(WALL_VARIANTS)}")
    if not (isinstance(alpha, (int, float)) and 0 <= alpha <= 1):
        raise StudyInputError(f"--alpha {alpha!r}: slipWorkFlux's alpha must lie in [0, 1]")
    return {"theta": {p: {"type": "slipWorkFlux", "alpha": float(alpha)}
                      for p in WALL_PATCHES}}


def wall_case_name(wall: str, name: str, alpha: float = SLIP_WORK_ALPHA) -> str:
    """The case folder of a wall variant: the insulated case keeps its name,
    slipWork's is prefixed with alpha (e.g. slipWork-0.1_reference)."""
    return name if wall == "insulated" else f"{wall}-{alpha:g}_{name}"


def _gcd_interval(times: Iterable[float], base: float) -> float:
    units = [round(t / TIME_RESOLUTION) for t in (*times, base)]
    return math.gcd(*units) * TIME_RESOLUTION


def make_plan(studies: Mapping[str, Study], mesh: str = "coarse",
              base: Mapping[str, Any] | None = None,
              control: Mapping[str, Any] | None = None,
              walls: Sequence[str] = ("insulated",),
              alpha: float | None = None, steady: bool = False) -> Plan:
    """The rows and distinct cases of ``studies``, for each theta wall
    variant of ``walls`` (:data:`WALL_VARIANTS`; slipWork with ``alpha``,
    default :func:`calibrated_alpha` of the mesh).
    base: caseParameters overrides of every case; control: controlDict
    entries of every case.  A case whose snapshot times are not write times
    gets a smaller writeInterval.  steady: the steady cases run in the steady
    mode (``./Allrun -steady``); the transient's snapshots then come from a
    case of their own (<name>-transient), run only to the last snapshot."""
    walls = tuple(dict.fromkeys(walls))
    if not walls:
        raise StudyInputError("--variant: no variant")
    alpha = calibrated_alpha(mesh) if alpha is None else alpha
    for w in walls:
        wall_boundary(w, alpha)
    if mesh not in PRESETS:
        raise StudyInputError(f"--mesh {mesh!r}: one of {', '.join(sorted(PRESETS))}")
    base = dict(base or {})
    control = dict(control or {})
    check_control(control)
    template = _template_parameters()
    items: list[PlanItem] = []
    params: dict[str, dict[str, Any]] = {}
    snapshots: dict[str, set[float]] = {}
    transient_ctrl: dict[str, dict[str, Any]] = {}      # per transient case
    boundary: dict[str, dict[str, Any]] = {}
    for s, wall in ((s, w) for w in walls for s in studies.values()):
        if not s.values:
            raise StudyInputError(f"study {s.name}: empty value list")
        for v in s.values:
            p = _differing({**base, **s.overrides(v)}, template)
            name = wall_case_name(wall, case_name(p), alpha)
            if steady and s.name == "transient":
                name += "-transient"
            params[name] = p
            boundary[name] = wall_boundary(wall, alpha)
            items.append(PlanItem(s.name, v, name, v if s.name == "transient" else None,
                                  wall))
            if s.name == "transient":
                full = {**template, **p}
                if name not in transient_ctrl:
                    transient_ctrl[name] = transient_control(full, control)
                check_snapshot_time(v, full, transient_ctrl[name])
                snapshots.setdefault(name, set()).add(v)
    interval = float(control.get("writeInterval", _template_control("writeInterval")))
    variants = []
    for name, p in params.items():
        ctrl = dict(control)
        if name in snapshots:
            ctrl = dict(transient_ctrl[name])
            w = _gcd_interval(snapshots[name], interval)
            if not math.isclose(w, interval):
                ctrl["writeInterval"] = w
            if steady:                        # the steady state is another case's
                ctrl.setdefault("endTime", max(snapshots[name]))
        variants.append(Variant(name, mesh=mesh, parameters=p, control=ctrl,
                                boundary=boundary[name],
                                steady=steady and name not in snapshots))
    # the slowest first (a small vout takes the longest to become steady)
    vout = float(template["vout"])
    variants.sort(key=lambda v: float(v.parameters.get("vout", vout)))
    return Plan(items, variants, mesh, dict(studies), walls, alpha)


# --- results: the table, the profiles, the figures ---------------------------------

COLUMNS = ("variant", "study", "value", "unit", "case", "mesh", "time", "steady_time",
           "phi", "phi_err", "phi_w_bin", "phi_w_bin_err", "phi_w_hopper",
           "phi_w_hopper_err", "rms_bin", "rms_hopper", "K", "K_fit",
           "sigma_n_bin_max", "sigma_n_peak", "z_peak", "shear_band_width_dp",
           "force_residual", "cells_at_bounds", "note")


def _fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        if not math.isfinite(value):
            return ""
        return f"{value:.{digits}g}"
    return str(value)


def result_rows(plan: Plan, analyses: Mapping[str, dict[str, Any] | BaseException]
                ) -> list[dict[str, str]]:
    """One row per plan item (results.csv); a failed case gives a row with its error."""
    rows = []
    for it in plan.items:
        s = plan.studies[it.study]
        row = {c: "" for c in COLUMNS}
        row.update(variant=it.variant, study=it.study, value=f"{it.value:g}", unit=s.unit,
                   case=it.case, mesh=plan.mesh)
        a = analyses.get(it.case)
        if isinstance(a, BaseException) or a is None:
            row["note"] = f"failed: {a}" if a is not None else "not run"
            rows.append(row)
            continue
        src = a
        if it.time is not None:
            src = a["snapshots"].get(f"{it.time:g}", {"error": "not analysed"})
            if "error" in src:
                row["note"] = src["error"]
                rows.append(row)
                continue
            row["time"] = src["time"]
        else:
            row["time"] = a["time"]
            row["steady_time"] = _fmt(a.get("steady_time"))
            row["K"] = _fmt(a.get("K"), 3)
            row["force_residual"] = _fmt(a.get("force_residual"), 2)
            row["cells_at_bounds"] = _fmt(a.get("cells_at_bounds"), 2)
            sb = a.get("shear_band") or {}
            row["shear_band_width_dp"] = _fmt(sb.get("width_dp"), 3)
            if a.get("steady_time") is None:
                row["note"] = "not steady"
        for k in ("phi", "phi_err", "phi_w_bin", "phi_w_bin_err", "phi_w_hopper",
                  "phi_w_hopper_err"):
            row[k] = _fmt(src.get(k), 4)
        row["K_fit"] = _fmt(src.get("K_fit"), 3)
        for k in ("sigma_n_bin_max", "sigma_n_peak"):
            row[k] = _fmt(src.get(k), 5)
        for k in ("rms_bin", "rms_hopper"):
            row[k] = _fmt(src.get(k), 3)
        row["z_peak"] = _fmt(src.get("z_peak"), 4)
        notes = [row["note"]] if row["note"] else []
        if "fit_error" in src:
            notes.append("fit failed")
        if src.get("at_bound"):
            notes.append(" ".join(src["at_bound"]) + " at the fit's bound")
        row["note"] = "; ".join(notes)
        rows.append(row)
    return rows


def write_results_csv(rows: Sequence[Mapping[str, str]], path: str | Path) -> Path:
    """results.csv, written atomically (a temporary file, then a rename)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({c: r.get(c, "") for c in COLUMNS})
    return write_atomic(path, buf.getvalue())


def write_profile_table(case: str | Path, time: str, path: str | Path,
                        header: str, name: str = DEFAULT_NAME) -> Path:
    """The wall-stress table of one time in the function object's format: the
    hopperWall rows, then the binWall rows (each sorted by z), as written."""
    base = output_dir(case, name) / time
    lines = [f"# {header}",
             "# rows: hopperWall, then binWall (granularWallStress tables, sorted by z)",
             "# x y z sigma_n tau_w mu_w area"]
    for patch in ("hopperWall", "binWall"):
        lines += [l for l in (base / f"{patch}.dat").read_text().splitlines()
                  if l.strip() and not l.lstrip().startswith("#")]
    return write_atomic(path, "\n".join(lines) + "\n")


def mesh_text(mesh: str) -> str:
    """'coarse mesh (1200 cells)': a mesh preset for titles and messages."""
    n = MESH_CELLS.get(mesh)
    return f"{mesh} mesh" + (f" ({n} cells)" if n else "")



def _variant_text(plan: Plan, wall: str) -> str:
    return f"slipWork (alpha {plan.alpha:g})" if wall == "slipWork" else wall


def write_outputs(plan: Plan, workdir: Path, analyses: Mapping[str, Any],
                  output: Path) -> list[Path]:
    """results.csv, profiles/<variant>/<study>-<value>.dat and the figures
    into output.  A figure of a sweep shows every wall variant of the plan;
    Figs. 4 and 5 are drawn once per variant (file name suffix -<variant>
    when the plan has more than one)."""
    output.mkdir(parents=True, exist_ok=True)
    rows = result_rows(plan, analyses)
    written = [write_results_csv(rows, output / "results.csv"),
               write_atomic(output / "tables.md", study_tables.tables(rows) + "\n")]
    ok = {n: a for n, a in analyses.items() if isinstance(a, dict)}
    mesh = mesh_text(plan.mesh)
    walls = plan.walls

    def case(name: str) -> Path:
        return workdir / name

    def suffix(wall: str) -> str:
        return f"-{wall}" if len(walls) > 1 else ""

    for it in plan.items:
        a = ok.get(it.case)
        if a is None:
            continue
        if it.time is not None:
            snap = a["snapshots"].get(f"{it.time:g}", {})
            if "time" not in snap:
                continue
            t = snap["time"]
        else:
            t = a["time"]
        header = (f"study {it.study}, value {it.value:g} "
                  f"[{plan.studies[it.study].unit}], theta walls "
                  f"{_variant_text(plan, it.variant)}, case {it.case}, {mesh}, t = {t} s")
        written.append(write_profile_table(
            case(it.case), t,
            output / "profiles" / it.variant / f"{it.study}-{it.value:g}.dat", header))
    geo = None
    for name in ok:
        geo = case_geometry(case(name))
        break
    if geo is None:
        return written
    zt = geo.hopper_height
    # Fig. 5: Table 1, per variant
    for wall in walls:
        ref = wall_case_name(wall, "reference", plan.alpha)
        if ref not in ok:
            continue
        c = case(ref)
        prof = read_wall_profile(c, ok[ref]["time"])
        fit = fit_profile(prof, geo, case_density(c) or 1000.0, case_gravity(c) or 9.81)
        fig = plot_wall_normal_stress(
            fit, prof, None, title=f"Fig. 5: Table 1, theta walls "
                                   f"{_variant_text(plan, wall)}, {mesh}, t = {prof.time} s")
        written.append(save_png(fig, output / f"fig05-wall-normal-stress{suffix(wall)}.png"))
    for s in plan.studies.values():
        by_wall = {w: [it for it in plan.items if it.study == s.name and it.variant == w
                       and it.case in ok] for w in walls}
        if not any(by_wall.values()):
            continue
        if s.name == "transient":
            curves: dict[str, list] = {}
            ramp = ""
            for w, items in by_wall.items():
                curves[_variant_text(plan, w)] = []
                for it in items:
                    snap = ok[it.case]["snapshots"].get(f"{it.value:g}", {})
                    if "time" in snap:
                        p = read_wall_profile(case(it.case), snap["time"])
                        curves[_variant_text(plan, w)].append((f"t = {it.value:g} s", p.z,
                                                               p.sigma_n))
                if items:
                    cp = read_case_parameters(case(items[0].case))
                    ramp = f"vout 0 -> {100 * cp['vout']:g} cm/s in {cp['rampTime']:g} s"
            fig = plot_profiles_by_variant(curves, parameter=ramp, hopper_height=zt,
                                           title=f"Fig. 12: start-up, wall normal stress, "
                                                 f"{mesh}")
            for ax in fig.axes:
                ax.set_ylim(0, 1.5 * zt)
            written.append(save_png(fig, output / "fig12-transient.png"))
            continue
        if s.name == "shearband":
            continue
        curves = {}
        series = {}
        for w, items in by_wall.items():
            cw = []
            for it in items:
                p = read_wall_profile(case(it.case), ok[it.case]["time"])
                keep = p.z < geo.free_surface_height - TOP_CORNER
                cw.append((f"{it.value:g}", p.z[keep], p.sigma_n[keep]))
            curves[_variant_text(plan, w)] = cw
            series[w] = ([it.value for it in items], [ok[it.case] for it in items])
        if s.figures:
            stress, angles = (f"{f}-{s.name}" for f in s.figures)
            prefix = f"Fig. {int(s.figures[0][3:])}: ", f"Fig. {int(s.figures[1][3:])}: "
        else:
            stress = angles = f"sweep-{s.name}"
            prefix = "", ""
        fig = plot_profiles_by_variant(curves, parameter=s.label, hopper_height=zt,
                                       title=prefix[0] + f"wall normal stress vs {s.name}\n"
                                       f"{mesh} (the top-corner face left out)")
        written.append(save_png(fig, output / f"{stress}-stress.png"))
        fig = plot_angles_by_variant(series, s.label,
                                     prefix[1] + f"fitted angles vs {s.name} (K = 1)\n{mesh}"
                                     + (f"; slipWork alpha {plan.alpha:g}"
                                        if "slipWork" in walls else ""),
                                     log_axis=s.log_axis, tan_vs_mu=(s.name == "mu"))
        written.append(save_png(fig, output / f"{angles}-angles.png"))
    # Fig. 4: the shear band, per variant
    if "shearband" in plan.studies:
        for wall in walls:
            written += _write_shear_band(plan, wall, ok, case, geo, mesh, output,
                                         suffix(wall))
    return written


def _write_shear_band(plan: Plan, wall: str, ok: Mapping[str, Any], case, geo: SiloGeometry,
                      mesh: str, output: Path, suffix: str) -> list[Path]:
    """Fig. 4 of one wall variant: the band profiles and widths, the flow field."""
    written: list[Path] = []
    sb_items = [it for it in plan.items if it.study == "shearband" and it.variant == wall
                and it.case in ok and "shear_band" in ok[it.case]]
    slip_items = [it for it in plan.items if it.study == "slip" and it.variant == wall
                  and it.case in ok and "shear_band" in ok[it.case]]
    if not sb_items and not slip_items:
        return written
    dp = float(read_case_parameters(case((sb_items or slip_items)[0].case))["dp"])
    sb_items.sort(key=lambda it: it.value)
    slip_items.sort(key=lambda it: it.value)
    shown_slip = [it for it in slip_items if it.value in (0.1, 1, 10)] or slip_items
    walls = _variant_text(plan, wall)
    fig = plot_shear_band(
        [(f"{it.value:g}", ok[it.case]["shear_band"]) for it in sb_items],
        [(f"{it.value:g}", ok[it.case]["shear_band"]) for it in shown_slip],
        [(it.value, ok[it.case]["shear_band"]["width_dp"]) for it in sb_items],
        [(it.value, ok[it.case]["shear_band"]["width_dp"]) for it in slip_items],
        dp, f"Fig. 4: shear band at mid-bin height, theta walls {walls}, {mesh}")
    written.append(save_png(fig, output / f"fig04-shear-band{suffix}.png"))
    ref = next((it for it in sb_items if it.value == 10), sb_items[0] if sb_items else None)
    if ref is not None:
        c = case(ref.case)
        fld = read_flow_field(c, float(ok[ref.case]["time"]))
        fig = plot_flow_field(fld, geo, None,
                              title=f"Fig. 4: flow field, lambda/dp = 0.1, "
                                    f"thetaStar = {ref.value:g}, theta walls {walls}, "
                                    f"{mesh}, t = {fld.time:g} s")
        written.append(save_png(fig, output / f"fig04-flow-field{suffix}.png"))
    return written


# --- the command -------------------------------------------------------------------

def run_study(plan: Plan, workdir: Path, output: Path, jobs: int = 2, np_ranks: int = 1,
              interval: float = 30.0, run: bool = True, reanalyse: bool = False
              ) -> dict[str, Any]:
    """Run the plan's cases (unless run=False: only those finished), analyse
    them, write the outputs.  Returns {case: analysis or exception}."""
    cases_dir = workdir / plan.mesh
    if run:
        runs = run_variants(plan.variants, cases_dir, jobs, np_ranks, interval)
    else:
        runs = {v.name: (cases_dir / v.name if case_state(cases_dir / v.name) == "finished"
                         else RuntimeError("not finished"))
                for v in plan.variants}
    snapshots: dict[str, list[float]] = {}
    for it in plan.items:
        if it.time is not None:
            snapshots.setdefault(it.case, []).append(it.time)
    analyses: dict[str, Any] = {}
    for name, r in runs.items():
        if isinstance(r, BaseException):
            analyses[name] = r
            continue
        try:
            analyses[name] = analyse_case(r, snapshots.get(name, ()), force=reanalyse)
        except Exception as e:
            print(f"  {name}: analysis failed: {e}", flush=True)
            analyses[name] = e
    written = write_outputs(plan, cases_dir, analyses, output)
    print(f"granularfoam-study: {len(written)} files in {output} "
          f"({mesh_text(plan.mesh)})", flush=True)
    return analyses


def _parse_control(items: Sequence[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for text in items:
        key, sep, value = text.partition("=")
        if not sep or not key:
            raise StudyInputError(f"--control {text!r}: expected KEY=VALUE")
        for conv in (int, float):
            try:
                out[key] = conv(value)
                break
            except ValueError:
                pass
        else:
            out[key] = value
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="granularfoam-study", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("studies", nargs="*", metavar="STUDY",
                   help=f"{', '.join(STUDIES)} or all (default: all, unless --sweep)")
    p.add_argument("--values", action="append", default=[], metavar="STUDY=V1,V2,...",
                   help="other values for a study (vout in cm/s, transient in s)")
    p.add_argument("--sweep", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="a study of any case parameter (granularfoam-setup --help lists them)")
    p.add_argument("--mesh", default="coarse", help="mesh preset (default: %(default)s)")
    p.add_argument("-j", "--jobs", type=int, default=2,
                   help="cases run at once (default: %(default)s)")
    p.add_argument("-np", type=int, default=1, dest="np_ranks",
                   help="MPI ranks per case (default: %(default)s)")
    p.add_argument("--workdir", type=Path, default=Path("results") / "study",
                   help="cases go to WORKDIR/<mesh>/ (default: %(default)s)")
    p.add_argument("--output", type=Path, default=None,
                   help="results.csv, figures, profiles (default: WORKDIR/<mesh>/reproduction)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a caseParameters override for every case")
    p.add_argument("--control", action="append", default=[], metavar="KEY=VALUE",
                   help="a controlDict entry for every case (e.g. endTime=100)")
    p.add_argument("--interval", type=float, default=30.0,
                   help="seconds between progress lines off a terminal (default: %(default)s)")
    p.add_argument("--variant", action="append", default=[], metavar="WALL",
                   help=f"theta wall condition: {', '.join(WALL_VARIANTS)} or both "
                        f"(repeatable; default: insulated)")
    p.add_argument("--alpha", type=float, default=None,
                   help="slipWorkFlux's alpha of the slipWork variant (default: the "
                        "value calibrated on --mesh: "
                        + ", ".join(f"{m} {a:g}" for m, a in SLIP_WORK_ALPHA_BY_MESH.items())
                        + "; fine takes the standard's)")
    p.add_argument("--steady", action="store_true",
                   help="run the steady cases in the steady mode (./Allrun -steady); "
                        "the transient's case stays transient")
    p.add_argument("--list", action="store_true", help="print the cases and stop")
    p.add_argument("--no-run", action="store_true",
                   help="only analyse the finished cases and write the outputs")
    p.add_argument("--reanalyse", action="store_true", help="redo the cached analyses")
    args = p.parse_args(argv)
    try:
        if args.jobs < 1:
            raise StudyInputError(f"-j {args.jobs}: must be >= 1")
        if args.np_ranks < 1:
            raise StudyInputError(f"-np {args.np_ranks}: must be >= 1")
        studies = parse_studies(args.studies or ([] if args.sweep else ["all"]),
                                args.values, args.sweep)
        try:
            base = parse_overrides(args.set)
        except ValueError as e:
            raise StudyInputError(f"--set: {e}") from None
        walls = [w for v in (args.variant or ["insulated"])
                 for w in (WALL_VARIANTS if v == "both" else (v,))]
        plan = make_plan(studies, args.mesh, base, _parse_control(args.control),
                         walls, args.alpha, args.steady)
    except StudyInputError as e:
        p.error(str(e))
    output = args.output or args.workdir / plan.mesh / "reproduction"
    print(f"granularfoam-study: {len(plan.items)} results from {len(plan.variants)} "
          f"cases, {mesh_text(plan.mesh)}, in {args.workdir / plan.mesh}", flush=True)
    if args.list:
        for v in plan.variants:
            rows = [f"{it.study}={it.value:g}" for it in plan.items if it.case == v.name]
            print(f"  {v.name:<32} {', '.join(rows)}")
        return 0
    try:
        analyses = run_study(plan, args.workdir, output, args.jobs, args.np_ranks,
                             args.interval, run=not args.no_run, reanalyse=args.reanalyse)
    except KeyboardInterrupt:
        print("\ngranularfoam-study: interrupted; the finished cases are kept, and the "
              "same command resumes the others", file=sys.stderr)
        return 130
    failed = [n for n, a in analyses.items() if isinstance(a, BaseException)]
    if failed:
        print(f"granularfoam-study: {len(failed)} case(s) failed or unfinished: "
              f"{', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
