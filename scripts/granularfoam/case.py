# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Silo case set-up: copy the tutorial, write parameter overrides, mesh it.

The tutorial (tutorials/granularPimpleFoam/silo) keeps its physical
parameters in the plain dictionary ``caseParameters``; transportProperties,
0.orig/U and 0.orig/theta read them with ``#include`` and ``$name``.  The
set-up reads and writes that file with foamlib, so OpenFOAM and Python see the
same values.  ``granularfoam-setup DEST --set mu=0.2 --set slipRatio=5`` is the
command-line form.  A set-up case's silo, density and gravity are read back
with :func:`case_geometry`, :func:`case_density` and :func:`case_gravity`.
"""

from __future__ import annotations

import argparse
import math
import numbers
import os
import re
import shutil
import subprocess
import sys
import warnings
from dataclasses import dataclass
from fnmatch import fnmatch
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from foamlib import FoamFile

from .foam import repo_dir, require
from .geometry import (PRESETS, MeshResolution, SiloGeometry, add_geometry_arguments,
                       geometry_from_arguments)
from .mesh import make_silo_mesh

PARAMETERS_FILE = "caseParameters"
#: What the tutorial's Allclean removes: not copied from the template.
GENERATED = ("0", "[1-9]*", "0.[0-9]*", "processor*", "postProcessing", "log.*",
             "silo.msh", "geometry.json", "results", "*.foam")


@dataclass(frozen=True)
class CaseParameter:
    """A parameter of the silo case: name, unit, meaning, type, allowed range."""

    name: str
    unit: str
    description: str
    kind: type = float
    positive: bool = True        # > 0 if True, else >= 0 (numbers only)

    def check(self, value: Any) -> float | bool:
        """The value as float (or bool); ValueError naming the parameter if it is bad."""
        if self.kind is bool:
            if not isinstance(value, bool):
                raise ValueError(f"parameter {self.name!r} must be true or false, "
                                 f"got {value!r}")
            return value
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ValueError(f"parameter {self.name!r} must be a number [{self.unit}], "
                             f"got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"parameter {self.name!r} must be finite, got {value!r}")
        if (value <= 0) if self.positive else (value < 0):
            raise ValueError(f"parameter {self.name!r} must be "
                             f"{'> 0' if self.positive else '>= 0'} [{self.unit}], "
                             f"got {value!r}")
        return value

    def parse(self, text: str) -> float | bool:
        """A value from the command line ('0.2', 'true', 'off', ...), checked."""
        if self.kind is bool:
            words = {"true": True, "yes": True, "on": True,
                     "false": False, "no": False, "off": False}
            if text.strip().lower() not in words:
                raise ValueError(f"parameter {self.name!r} must be true or false, "
                                 f"got {text!r}")
            return words[text.strip().lower()]
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"parameter {self.name!r} must be a number [{self.unit}], "
                             f"got {text!r}") from None
        return self.check(value)


_P = CaseParameter
#: The parameters set-up accepts.  slipRatio and vout are written as
#: caseParameters' slipLength = slipRatio dp and Uoutlet = (0 0 -vout).
PARAMETERS: dict[str, CaseParameter] = {p.name: p for p in (
    _P("rho", "kg/m3", "bulk density"),
    _P("dp", "m", "particle diameter"),
    _P("mu", "-", "friction coefficient"),
    _P("kPrime", "1/s", "theta conductivity k/(rho dp^2)"),
    _P("eta0", "1/s", "viscosity prefactor: nu = dp^2 eta0 exp(thetaStar/theta)"),
    _P("thetaStar", "m2/s2", "viscosity activation theta"),
    _P("slipRatio", "-", "Navier slip length over particle diameter, lambda/dp",
       positive=False),
    _P("slipLength", "m", "Navier slip length lambda (instead of slipRatio)",
       positive=False),
    _P("vout", "m/s", "outlet (feeder) discharge velocity, downward", positive=False),
    _P("rampTime", "s", "the outlet velocity is ramped from 0 to vout over rampTime"),
    _P("theta0", "m2/s2", "initial granular temperature"),
    _P("solveTheta", "-", "false freezes theta at theta0 (a Newtonian silo)", kind=bool),
    _P("startupEndTime", "s", "the start-up steps (startupDeltaT) run to this time"),
    _P("startupDeltaT", "s", "time step of the start-up from rest"),
)}
#: Written as they are into caseParameters (slipRatio and vout are derived).
STORED = ("rho", "dp", "mu", "kPrime", "eta0", "thetaStar", "slipLength",
          "rampTime", "theta0", "solveTheta")
#: Stored in the controlDict's time-step table (function object ``timeStep``)
#: when the case has one, not in caseParameters.
OPTIONAL = ("startupEndTime", "startupDeltaT")
#: The setTimeStep function object of the tutorial's controlDict
TIME_STEP_FUNCTION = "timeStep"


@dataclass(frozen=True)
class TimeSteps:
    """The time steps of a tutorial run (system/controlDict): ``startup_dt``
    [s] from rest until ``startup_end`` [s], then ``dt`` (deltaT) [s].

    The controlDict's setTimeStep function object ``timeStep`` holds them as
    the table ((0 startup_dt) (m startup_dt) (startup_end $deltaT)), the
    step being a function of the time at its start; m lies between the
    start of the last start-up step and startup_end.
    """

    startup_dt: float
    startup_end: float
    dt: float

    def table(self) -> list[list[float | str]]:
        """The setTimeStep table (m = startup_end - startup_dt/2)."""
        mid = self.startup_end - 0.5 * self.startup_dt
        return [[0, self.startup_dt], [mid, self.startup_dt], [self.startup_end, "$deltaT"]]


def read_time_steps(case: str | Path) -> TimeSteps | None:
    """The time steps of a case's controlDict; None if it has no ``timeStep``
    function object.  ValueError (naming the file) for a table of another
    form, or a start-up end that is not a whole number of start-up steps."""
    path = Path(case) / "system" / "controlDict"
    f = FoamFile(path)
    dt = float(f["deltaT"])
    if "functions" not in f or TIME_STEP_FUNCTION not in f["functions"]:
        return None
    entry = _plain(f["functions", TIME_STEP_FUNCTION, "deltaT"])
    where = f"{path}: functions/{TIME_STEP_FUNCTION}/deltaT"
    try:
        kind, rows = entry
        (x0, dt0), (mid, dt1), (end, last) = rows
        ok = (kind == "table" and x0 == 0 and dt1 == dt0 and last == "$deltaT"
              and 0 < dt0 and end - dt0 <= mid < end)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"{where}: expected table ((0 dt0) (m dt0) (T $deltaT)) with "
                         f"T - dt0 <= m < T, got {entry!r}")
    steps = end / dt0
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        raise ValueError(f"{where}: the start-up end {end:g} s is not a whole number "
                         f"of start-up steps of {dt0:g} s")
    return TimeSteps(float(dt0), float(end), dt)


def write_time_steps(case: str | Path, startup_dt: float | None = None,
                     startup_end: float | None = None) -> TimeSteps:
    """Set the start-up of a case's time-step table; return the new steps.
    ValueError if the case has no ``timeStep`` table or the result is bad."""
    old = read_time_steps(case)
    if old is None:
        raise ValueError(f"{Path(case) / 'system' / 'controlDict'} has no "
                         f"{TIME_STEP_FUNCTION} function object to set the start-up in")
    new = TimeSteps(old.startup_dt if startup_dt is None else float(startup_dt),
                    old.startup_end if startup_end is None else float(startup_end), old.dt)
    steps = new.startup_end / new.startup_dt
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        raise ValueError(f"startupEndTime {new.startup_end:g} s is not a whole number "
                         f"of start-up steps of {new.startup_dt:g} s (startupDeltaT)")
    with FoamFile(Path(case) / "system" / "controlDict") as f:
        f["functions", TIME_STEP_FUNCTION, "deltaT"] = ("table", new.table())
    return new


def template_dir() -> Path:
    """The silo tutorial: $GRANULARFOAM_TUTORIALS/granularPimpleFoam/silo, else the repo's."""
    root = os.environ.get("GRANULARFOAM_TUTORIALS")
    base = Path(root) if root else Path(__file__).resolve().parents[2] / "tutorials"
    path = base / "granularPimpleFoam" / "silo"
    if not (path / PARAMETERS_FILE).is_file():
        raise FileNotFoundError(f"silo tutorial not found at {path} "
                                "(source etc/bashrc or set GRANULARFOAM_TUTORIALS)")
    return path


def _plain(value: Any) -> Any:
    """foamlib values -> Python numbers, bools and lists."""
    if hasattr(value, "tolist"):
        return value.tolist()
    return value


def read_case_parameters(case: str | Path) -> dict[str, float | bool]:
    """The parameters in a case's caseParameters, with slipRatio and vout
    derived, and the start-up of its controlDict's time-step table
    (startupEndTime, startupDeltaT; :func:`read_time_steps`) if it has one.

    Returns {name: value} for every name of :data:`PARAMETERS`.
    """
    path = Path(case) / PARAMETERS_FILE
    if not path.is_file():
        raise FileNotFoundError(f"{path} missing: not a case set up from the silo tutorial")
    raw = {k: _plain(v) for k, v in FoamFile(path).as_dict().items() if k != "FoamFile"}
    missing = [k for k in (*STORED, "Uoutlet") if k not in raw]
    if missing:
        raise ValueError(f"{path}: entries {missing} missing")
    params: dict[str, float | bool] = {}
    for name in STORED:
        try:
            params[name] = PARAMETERS[name].check(raw[name])
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None
    steps = read_time_steps(case) if (Path(case) / "system" / "controlDict").is_file() else None
    if steps is not None:
        params["startupEndTime"] = steps.startup_end
        params["startupDeltaT"] = steps.startup_dt
    u = raw["Uoutlet"]
    if not (isinstance(u, list) and len(u) == 3 and u[0] == 0 and u[1] == 0):
        raise ValueError(f"{path}: Uoutlet must be (0 0 -vout), got {u!r}")
    params["vout"] = PARAMETERS["vout"].check(-float(u[2]) if u[2] else 0.0)
    params["slipRatio"] = params["slipLength"] / params["dp"]
    return params


def check_overrides(overrides: Mapping[str, Any]) -> dict[str, float | bool]:
    """Validated overrides: ValueError for an unknown name or a bad value (naming it)."""
    unknown = [k for k in overrides if k not in PARAMETERS]
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r}; the silo case has "
                         f"{', '.join(PARAMETERS)}")
    if "slipRatio" in overrides and "slipLength" in overrides:
        raise ValueError("give slipRatio or slipLength, not both")
    return {k: PARAMETERS[k].check(v) for k, v in overrides.items()}


def write_case_parameters(case: str | Path,
                          overrides: Mapping[str, Any]) -> dict[str, float | bool]:
    """Write overrides into a case's caseParameters; return all parameters after it.

    slipRatio is written as slipLength = slipRatio dp; a new dp alone keeps
    the case's slipRatio (the paper's parameter is lambda/dp).  vout is
    written as Uoutlet = (0 0 -vout).
    """
    new = check_overrides(overrides)
    params = read_case_parameters(case)
    absent = [k for k in new if k in OPTIONAL and k not in params]
    if absent:
        raise ValueError(f"parameter {absent[0]!r} is not used by "
                         f"{Path(case) / 'system' / 'controlDict'} (no {TIME_STEP_FUNCTION} "
                         "function object)")
    if "dp" in new and "slipLength" not in new and "slipRatio" not in new:
        new["slipRatio"] = params["slipRatio"]
    params.update(new)
    if "slipRatio" in new:
        params["slipLength"] = params["slipRatio"] * params["dp"]
    params["slipRatio"] = params["slipLength"] / params["dp"]
    if any(k in new for k in OPTIONAL):
        write_time_steps(case, new.get("startupDeltaT"), new.get("startupEndTime"))
    with FoamFile(Path(case) / PARAMETERS_FILE) as f:
        for name in STORED:
            if name in new or (name == "slipLength" and "slipRatio" in new):
                f[name] = params[name]
        if "vout" in new:
            f["Uoutlet"] = [0.0, 0.0, -params["vout"] if params["vout"] else 0.0]
    return params


def write_top_inflow(case: str | Path, geometry: SiloGeometry, vout: float) -> None:
    """Write caseParameters' Utop = (0 0 -vout (r_outlet/R_bin)^2) [m/s].

    The material that leaves is replaced at the top as a plug: the same
    volume flux as the outlet's (the planar wedge's patch areas scale as r^2).
    """
    ratio = (geometry.outlet_radius / geometry.bin_radius) ** 2
    with FoamFile(Path(case) / PARAMETERS_FILE) as f:
        f["Utop"] = [0.0, 0.0, -vout * ratio if vout else 0.0]


def write_mesh_top_inflow(case: str | Path) -> list[float] | None:
    """Write caseParameters' Utop = Uoutlet A_outlet/A_top with the areas of
    the case's meshed outlet and top patches, so that the top's inflow
    carries the outlet's volume flux on the mesh itself: a 3-D mesh's
    polygonal circles are not in the ratio (r_outlet/R_bin)^2 of
    :func:`write_top_inflow` (the 3-D silo's coarse outlet: 3.7% less).
    Nothing without a caseParameters Uoutlet; returns the Utop written."""
    from .preflight import patch_areas       # (preflight imports this module)
    path = Path(case) / PARAMETERS_FILE
    if not path.is_file():
        return None
    with FoamFile(path) as f:
        if "Uoutlet" not in f:
            return None
        areas = patch_areas(case, ("outlet", "top"))
        if set(areas) != {"outlet", "top"} or not areas["top"] > 0:
            return None
        utop = [float(c) * areas["outlet"] / areas["top"] for c in f["Uoutlet"]]
        f["Utop"] = utop
    return utop


def write_control(case: str | Path, control: Mapping[str, Any]) -> None:
    """Set top-level entries of system/controlDict (endTime, deltaT, ...).

    Only entries the controlDict already has may be set (ValueError otherwise):
    this is for run length and output, not for adding features.  An endTime
    set here is the end the run is meant to have: reaching it without the
    steady state is then no error (:func:`allow_unsteady_end`).
    ``adjustTimeStep`` false makes every step deltaT: the time-step table
    (function object ``timeStep``, which needs adjustTimeStep) is removed.
    """
    with FoamFile(Path(case) / "system" / "controlDict") as f:
        unknown = [k for k in control if k not in f]
        if unknown:
            raise ValueError(f"controlDict has no entry {unknown[0]!r} to set")
        for k, v in control.items():
            if not isinstance(v, (bool, numbers.Real, str)):
                raise ValueError(f"controlDict {k!r}: a number, switch or word, got {v!r}")
            f[k] = v
        if control.get("adjustTimeStep") is False and "functions" in f \
                and TIME_STEP_FUNCTION in f["functions"]:
            del f["functions", TIME_STEP_FUNCTION]
    if "endTime" in control:
        allow_unsteady_end(case)


def allow_unsteady_end(case: str | Path) -> list[str]:
    """Set ``failAtEnd no`` in every granularSteadyState condition of a case's
    controlDict (runTimeControl function objects), so that a run cut short
    on purpose ends normally at its endTime, not steady (the tutorial's
    endTime is only a bound: reaching it is an error).  Returns the
    conditions changed, as "function/condition"."""
    changed = []
    with FoamFile(Path(case) / "system" / "controlDict") as f:
        functions = f["functions"].as_dict() if "functions" in f else {}
        for fo, entry in functions.items():
            if not isinstance(entry, dict) or entry.get("type") != "runTimeControl":
                continue
            for name, cond in (entry.get("conditions") or {}).items():
                if isinstance(cond, dict) and cond.get("type") == "granularSteadyState":
                    f["functions", fo, "conditions", name, "failAtEnd"] = False
                    changed.append(f"{fo}/{name}")
    return changed


def foam_file(case: str | Path) -> Path:
    """The case's .foam file for ParaView (created as <case name>.foam if it has none)."""
    case = Path(case)
    existing = sorted(case.glob("*.foam"))
    if existing:
        return existing[0]
    path = case / f"{case.resolve().name}.foam"
    path.touch()
    return path


def copy_template(template: Path, dest: Path) -> None:
    """Copy the tutorial into a new case folder, without what a run of it
    generates, and write this checkout into its Allrun
    (:func:`write_environment_path`)."""
    def ignore(folder: str, names: list[str]) -> set[str]:
        here = Path(folder)
        skip = set()
        if here == template:
            skip |= {n for n in names if any(fnmatch(n, g) for g in GENERATED)}
        if here == template / "constant":
            skip |= {"polyMesh"} & set(names)
        return skip

    shutil.copytree(template, dest, ignore=ignore)
    write_environment_path(dest)


def write_environment_path(case: str | Path, repo: str | Path | None = None) -> bool:
    """Write the granularFoam checkout (default: this package's) into the
    case's Allrun (its ``granularFoamDir=`` line), so that the case finds
    etc/bashrc wherever it is on disk.  False if there is nothing to write."""
    repo = repo or repo_dir()
    allrun = Path(case) / "Allrun"
    if repo is None or not allrun.is_file():
        return False
    text = allrun.read_text()
    new, n = re.subn(r"^granularFoamDir=.*$", f'granularFoamDir="{Path(repo).resolve()}"',
                     text, count=1, flags=re.M)
    if n:
        allrun.write_text(new)
    return bool(n)


def setup_silo_case(dest: str | Path, mesh: str | MeshResolution = "coarse",
                    overrides: Mapping[str, Any] | None = None,
                    geometry: SiloGeometry | None = None,
                    control: Mapping[str, Any] | None = None,
                    overwrite: bool = False,
                    template: str | Path | None = None) -> Path:
    """A ready-to-run silo case in ``dest``: the tutorial, overrides written, meshed.

    mesh: a preset name ('coarse', 'standard', 'fine') or a MeshResolution;
    overrides: {parameter: value}, names from :data:`PARAMETERS` (e.g.
    {"mu": 0.2, "slipRatio": 5, "vout": 0.02}); geometry: the silo
    (default: the paper's); control: controlDict entries (e.g. endTime);
    overwrite: replace an existing ``dest``.  Writes 0/ from 0.orig/ and a
    .foam file, and this checkout into its Allrun (it sources its
    etc/bashrc when run without the environment).  Needs the OpenFOAM
    environment (etc/bashrc).
    """
    overrides = dict(overrides or {})
    check_overrides(overrides)                   # fail before copying anything
    require("gmshToFoam", "checkMesh")
    if isinstance(mesh, str):
        mesh = MeshResolution.preset(mesh)
    geometry = SiloGeometry() if geometry is None else geometry
    template = template_dir() if template is None else Path(template)
    dest = Path(dest)
    if dest.exists():
        if not overwrite:
            raise FileExistsError(f"{dest} exists (overwrite=True replaces it)")
        shutil.rmtree(dest)
    copy_template(template, dest)
    params = write_case_parameters(dest, overrides)
    write_top_inflow(dest, geometry, float(params["vout"]))
    if control:
        write_control(dest, control)
    make_silo_mesh(dest, geometry, mesh, dp=float(params["dp"]))
    shutil.copytree(dest / "0.orig", dest / "0")
    foam_file(dest)
    return dest


def resolve_parameter(case: str | Path, value: Any) -> Any:
    """A dictionary value, with a ``$name`` of caseParameters replaced by its
    value (also scoped, ``$caseParameters/name`` or ``$../caseParameters/name``,
    as the tutorial's transportProperties writes it)."""
    if isinstance(value, str) and value.startswith("$"):
        path = Path(case) / PARAMETERS_FILE
        name = value[1:].strip("{}")
        scope = f"{PARAMETERS_FILE}/"
        while name.startswith("../"):
            name = name[3:]
        if name.startswith(scope):
            name = name[len(scope):]
        if path.is_file():
            f = FoamFile(path)
            if name in f:
                return _plain(f[name])
        raise ValueError(f"{value} is not in {path}")
    return value


#: What granularfoam-mesh writes of a case's silo (SiloGeometry.to_json)
GEOMETRY_FILE = "geometry.json"


def case_geometry(case: str | Path) -> SiloGeometry:
    """The SiloGeometry of a case meshed by granularfoam-mesh (its geometry.json)."""
    path = Path(case) / GEOMETRY_FILE
    if not path.is_file():
        raise FileNotFoundError(f"{path} missing: mesh the case with granularfoam-mesh")
    return SiloGeometry.from_json(path)


def case_resolution(case: str | Path) -> str | None:
    """The name of the resolution a case was meshed at (its geometry.json's
    resolution), or None without one."""
    import json
    try:
        res = json.loads((Path(case) / GEOMETRY_FILE).read_text()).get("resolution")
    except (OSError, ValueError, AttributeError):
        return None
    name = res.get("name") if isinstance(res, dict) else None
    return name if isinstance(name, str) and name != "custom" else None


def require_hopper_silo(case: str | Path, tool: str, axisymmetric: bool = False) -> None:
    """ValueError if the case is the flat-bottomed silo (geometry.json kind
    flatSilo), whose walls are a bin and a floor, not a bin and a hopper:
    its results have their own tool.  axisymmetric: also if it is the 3-D
    silo (kind silo3D), whose eccentric outlet the axisymmetric fits,
    figures and EN 1991-4 loads do not describe (its report is
    ``python -m granularfoam.silo3d CASE --report``)."""
    import json
    path = Path(case) / GEOMETRY_FILE
    kind = json.loads(path.read_text()).get("kind") if path.is_file() else None
    if kind == "flatSilo":
        raise ValueError(f"{case} is a flat-bottomed silo ({path}: kind flatSilo), with "
                         f"no hopper: {tool} reads a bin and a hopper; its results are "
                         f"'python -m granularfoam.flatresults {case}'")
    if axisymmetric and kind == "silo3D":
        raise ValueError(f"{case} is the 3-D silo with an eccentric outlet ({path}: kind "
                         f"silo3D): {tool} treats a case as axisymmetric (its profiles, "
                         "fits, flow figure and EN 1991-4 loads would be of a concentric "
                         f"silo); its results are 'python -m granularfoam.silo3d {case} "
                         "--report'")


def case_density(case: str | Path) -> float | None:
    """rho [kg/m3] from constant/transportProperties, or None if it has none."""
    path = Path(case) / "constant" / "transportProperties"
    if not path.is_file():
        return None
    f = FoamFile(path)
    if "rho" not in f:
        return None
    rho = f["rho"]
    # plain value, dimensioned (dims value), or a $name of caseParameters
    value = getattr(rho, "value", rho)
    if isinstance(value, tuple):
        value = value[-1]
    return float(resolve_parameter(case, value))


def case_gravity(case: str | Path) -> float | None:
    """|g| [m/s2] from constant/g, or None if the case has none."""
    path = Path(case) / "constant" / "g"
    if not path.is_file():
        return None
    return float(np.linalg.norm(np.asarray(FoamFile(path)["value"], dtype=float)))


def _parse_control(text: str) -> tuple[str, Any]:
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise ValueError(f"expected KEY=VALUE, got {text!r}")
    for conv in (int, float):
        try:
            return key, conv(value)
        except ValueError:
            pass
    words = {"true": True, "yes": True, "false": False, "no": False}
    return key, words.get(value.lower(), value)


def parse_overrides(items: Sequence[str]) -> dict[str, float | bool]:
    """['mu=0.2', 'solveTheta=false', ...] -> checked {name: value}."""
    out: dict[str, float | bool] = {}
    for text in items:
        name, sep, value = text.partition("=")
        if not sep:
            raise ValueError(f"expected NAME=VALUE, got {text!r}")
        if name not in PARAMETERS:
            check_overrides({name: value})        # raises, naming it
        out[name] = PARAMETERS[name].parse(value)
    return check_overrides(out)


def main(argv: Sequence[str] | None = None) -> int:
    """granularfoam-setup: a silo case from the tutorial, with overrides, meshed."""
    table = "\n".join(f"  {p.name:11s} [{p.unit}] {p.description}"
                      for p in PARAMETERS.values())
    p = argparse.ArgumentParser(
        prog="granularfoam-setup",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Copy the silo tutorial to CASE, write parameter overrides into "
                    "its caseParameters (and controlDict), mesh it with gmsh and "
                    "copy 0.orig to 0.  Needs etc/bashrc's environment.",
        epilog="parameters (--set NAME=VALUE):\n" + table)
    p.add_argument("case", type=Path, help="new case folder")
    p.add_argument("--mesh", choices=sorted(PRESETS), default="coarse",
                   help="mesh preset (default: %(default)s)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter override (repeatable), e.g. mu=0.2")
    p.add_argument("--control", action="append", default=[], metavar="KEY=VALUE",
                   help="a controlDict entry (repeatable), e.g. endTime=10")
    add_geometry_arguments(p)
    p.add_argument("--force", action="store_true", help="replace CASE if it exists")
    args = p.parse_args(argv)
    try:
        overrides = parse_overrides(args.set)
        control = dict(_parse_control(t) for t in args.control)
        geometry = geometry_from_arguments(args)
    except ValueError as e:
        p.error(str(e))
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        try:
            setup_silo_case(args.case, args.mesh, overrides, geometry, control,
                            overwrite=args.force)
        except (FileExistsError, ValueError, RuntimeError,
                subprocess.CalledProcessError) as e:
            print(f"granularfoam-setup: {e}", file=sys.stderr)
            return 1
    params = read_case_parameters(args.case)
    print(f"{args.case}: silo case, mesh {args.mesh}; "
          + ", ".join(f"{k} = {v:g}" if not isinstance(v, bool) else f"{k} = {v}"
                      for k, v in params.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
