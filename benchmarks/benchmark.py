# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Performance benchmark of granularPimpleFoam on the silo tutorial.

One run measures, on one mesh (default: standard):

1. ``overhead_ratio``: seconds per time step of granularPimpleFoam over
   seconds per time step of Debian's pimpleFoam, both restarted from the same
   developed state of the silo, with the same mesh, dt, fvSolution (a fixed
   number of outer correctors: residual control removed), fvSchemes and wall
   boundary conditions; pimpleFoam's fluid is Newtonian with nu = the volume
   average of the state's nu.  pimpleFoam has no gravity (its p is the state's
   p_rgh): that changes the pressure, not the cost of a step.  The two take
   turns for ``--overhead-rounds`` rounds (default 5), and the ratio is the
   median round's: the machine's speed drifts between runs.  Both run with
   the allocator settings granularPimpleFoam gives itself (SAME_ALLOCATOR),
   so that the ratio is the cost of the physics, not of page faults, and
   both solve p to its Final settings in every outer corrector, as v1912's
   pimpleFoam does (PIMPLE ``finalSolverOnLastOuter``, if set, is removed).
   In each round a third run, pimpleFoam built from the OpenFOAM source
   with the project's wmake rules (``pimpleFoamSameBuild``), gives the
   ratio without the compilers' difference (Debian builds at -O3, the
   project at -O2): the table's line under overhead_ratio.  With
   ``--instructions`` the three also run under valgrind's callgrind, and the
   table gives their instructions per step and the ratios of those, which do
   not move with the machine's speed.
2. ``speedup_to_steady``: solver wall time from rest to the steady state of
   granularSteadyState's criterion with the plain baseline (one run at a
   fixed dt at Courant number 0.5, ``nOuterCorrectors 1``, everything else the
   tutorial's) over the same with the tutorial's own method (its Allrun, as it
   is when the benchmark runs).  Both steady wall-stress profiles must agree
   within 1% (:func:`granularfoam.verify.profile_difference`).  The baseline
   runs within a wall-time budget; if it diverges or runs out of budget, its
   time to steady is projected (its wall time per simulated second times the
   projection time) and the speedup is reported as a lower bound.  The
   projection time is the tutorial method's steady time or, if the tutorial
   steps on with a larger dt after its start-up, the earlier steady time of
   the tutorial run with every step at the start-up dt (run too, and
   reported: a large dt reaches the steady state later in simulated time).
3. ``parallel_speedup_2``: the tutorial's method to steady on 1 rank over 2
   ranks (Allrun -np 2: scotch decomposition).  The two take turns for
   ``--parallel-rounds`` rounds (default 3), and the speedup is the median
   round's.
4. Cost scaling over coarse, standard and fine: seconds per step (a short
   run from rest), per cell, and the time to steady.
5. ``steady_mode_speedup_fine``: the tutorial's method (its Allrun) over the
   steady mode (Allrun -steady), wall time from rest to the same steady
   criterion, 1 rank, on ``--steady-mode-mesh`` (default fine; also on
   ``--mesh``), with the two steady profiles compared, the iterations, the
   cost per cell and iteration and the peak resident memory.

It prints progress (part, run, simulated time), a table, writes
``WORKDIR/benchmark.json`` (atomically, after each part) and ends with the line
``overhead_ratio X speedup_to_steady Y parallel_speedup_2 Z steady_mode_speedup_fine W``.
docs/performance.md describes every number.  Command line: ``scripts/benchmark``
or ``python benchmarks/benchmark.py``; ``--help`` lists the options.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shutil
import signal
import subprocess
import sys
import time as _time
import warnings
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence, TextIO

import numpy as np
from foamlib import FoamCase, FoamFile

from granularfoam.case import (TIME_STEP_FUNCTION, allow_unsteady_end, copy_template,
                               read_case_parameters, setup_silo_case, template_dir)
from granularfoam.foam import (COURANT, EXECUTION_TIME, SOLVE, STEADY, TIME, case_env,
                               duration)
from granularfoam.geometry import PRESETS
from granularfoam.run import LogMonitor, Progress
from granularfoam.runs import last_complete_time
from granularfoam.sweep import write_atomic

SOLVER = "granularPimpleFoam"
NEWTONIAN_SOLVER = "pimpleFoam"
MESHES = ("coarse", "standard", "fine")
PARTS = ("overhead", "speedup", "parallel", "steadymode", "scaling")
#: the steady mode against the tutorial's method on this mesh (and on --mesh)
STEADY_MODE_MESH = "fine"
RESULT_FILE = "benchmark.json"
#: Largest difference of the steady profiles for the same steady state
PROFILE_TOLERANCE = 0.01
#: Courant number of the plain baseline's fixed time step
BASELINE_COURANT = 0.5
#: The parallel part's rank count (parallel_speedup_2)
PARALLEL_RANKS = 2
#: Rounds of the overhead part and of the parallel part: odd, so that the
#: median is a measured round, and enough that one slow run (the machine's
#: speed drifts) does not decide it
OVERHEAD_ROUNDS = 5
PARALLEL_ROUNDS = 3
#: glibc's allocator as granularPimpleFoam sets it for itself
#: (applications/solvers/granularPimpleFoam/granularMalloc.H).  The overhead part
#: runs both solvers with it, so that pimpleFoam's floor is not raised by
#: page faults that granularPimpleFoam avoids: the ratio is the physics'.
SAME_ALLOCATOR = {"MALLOC_MMAP_THRESHOLD_": str(32 * 1024**2),
                  "MALLOC_TRIM_THRESHOLD_": str(1024**3),
                  "MALLOC_TOP_PAD_": str(64 * 1024**2)}

_TIME, _EXEC, _COURANT, _SOLVE, _STEADY = TIME, EXECUTION_TIME, COURANT, SOLVE, STEADY
_OWNER_NOTE = re.compile(rb"nCells:\s*(\d+)")


# --------------------------------------------------------------------------- #
# Solver logs
# --------------------------------------------------------------------------- #

@dataclass(frozen=True)
class Step:
    """One complete time step of a log: its time [s], the solver's
    ExecutionTime (CPU seconds since start) and ClockTime (wall, whole s)."""

    time: float
    execution: float
    clock: float


@dataclass(frozen=True)
class LogSummary:
    """What a solver log says: its complete steps, the last Courant number,
    the steady time (granularSteadyState), the error that stopped it, whether
    it ended normally, and linear-solver iterations per step."""

    steps: tuple[Step, ...] = ()
    courant_max: float | None = None
    steady_time: float | None = None
    error: str | None = None
    ended: bool = False
    iterations: tuple[dict[str, int], ...] = ()

    @property
    def time(self) -> float | None:
        """The last simulated time reached (None before the first step)."""
        return self.steps[-1].time if self.steps else None

    @property
    def wall(self) -> float:
        """Wall seconds to the last complete step: ClockTime (whole seconds)
        or ExecutionTime (CPU) if larger (a serial solver's CPU time cannot
        exceed its wall time, so this is the better of the two estimates)."""
        if not self.steps:
            return 0.0
        s = self.steps[-1]
        return max(s.clock, s.execution)

    @property
    def cpu(self) -> float:
        """ExecutionTime of the last complete step [s]."""
        return self.steps[-1].execution if self.steps else 0.0

    @property
    def dt(self) -> float | None:
        """The last time step [s] (difference of the last two times)."""
        if len(self.steps) < 2:
            return None
        # to the times' printed precision (0.2 - 0.1 is not 0.1 in floating point)
        return float(f"{self.steps[-1].time - self.steps[-2].time:.8g}")


def fatal_reason(text: str) -> str | None:
    """Why a solver stopped, from its log: the FOAM FATAL (IO) ERROR message,
    or a floating point exception / segmentation fault; None if neither."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if "FOAM FATAL" in line and "ERROR" in line:
            msg = []
            for follow in lines[i + 1:i + 12]:
                s = follow.strip()
                if s.startswith("From ") or (not s and msg):
                    break
                if s:
                    msg.append(s)
            head = line.split(":", 1)[1].strip() if ":" in line else ""
            return " ".join([head, *msg]).strip() or "FOAM FATAL ERROR"
    # (the banner's 'trapFpe: Floating point exception trapping enabled' is not one)
    if "sigFpe::sigHandler" in text or re.search(r"^Floating point exception", text, re.M):
        return "floating point exception (SIGFPE)"
    if "sigSegv::sigHandler" in text or re.search(r"^Segmentation fault", text, re.M):
        return "segmentation fault"
    return None


def parse_log(text: str) -> LogSummary:
    """Parse a granularPimpleFoam or pimpleFoam log (the whole text).

    A step counts when its 'Time = ' line is followed by its ExecutionTime
    line (a step cut short by a kill or an error does not).
    """
    steps: list[Step] = []
    iterations: list[dict[str, int]] = []
    pending: float | None = None
    current: dict[str, int] = {}
    courant: float | None = None
    ended = False
    for raw in text.splitlines():
        line = raw.strip()
        if m := _TIME.match(line):
            pending, current = float(m.group(1)), {}
        elif m := _EXEC.match(line):
            if pending is not None:
                steps.append(Step(pending, float(m.group(1)), float(m.group(2))))
                iterations.append(current)
            pending, current = None, {}
        elif m := _COURANT.match(line):
            courant = float(m.group(2))
        elif m := _SOLVE.search(line):
            name = m.group(1)
            name = name[:-1] if name[-1] in "xyz" and name[:-1] == "U" else name
            current[name] = current.get(name, 0) + int(m.group(2))
        elif line == "End":
            ended = True
    m = _STEADY.search(text)
    return LogSummary(steps=tuple(steps), courant_max=courant,
                      steady_time=float(m.group(1)) if m else None,
                      error=fatal_reason(text), ended=ended,
                      iterations=tuple(iterations))


def read_log(path: str | Path) -> LogSummary:
    """:func:`parse_log` of a file (an empty summary if it does not exist)."""
    path = Path(path)
    if not path.is_file():
        return LogSummary()
    return parse_log(path.read_text(errors="replace"))


def seconds_per_step(steps: Sequence[Step], skip: int) -> float:
    """CPU seconds per step after the first ``skip`` steps (skip >= 1).

    (ExecutionTime after the last step - ExecutionTime after step ``skip``)
    / (number of steps - skip): the solver's start-up (reading, the first
    steps) is left out.  nan if there are not at least skip + 1 steps.
    """
    if skip < 1:
        raise ValueError(f"skip must be >= 1, got {skip!r}")
    n = len(steps)
    if n <= skip:
        return math.nan
    return (steps[-1].execution - steps[skip - 1].execution) / (n - skip)


def iterations_per_step(summary: LogSummary, skip: int) -> dict[str, float]:
    """Linear-solver iterations per step and field, over the steps after ``skip``."""
    window = summary.iterations[skip:]
    if not window:
        return {}
    names = sorted({k for d in window for k in d})
    return {k: sum(d.get(k, 0) for d in window) / len(window) for k in names}


# --------------------------------------------------------------------------- #
# Numbers of the summary
# --------------------------------------------------------------------------- #

def ratio(numerator: float | None, denominator: float | None) -> float:
    """numerator/denominator, nan if either is missing, not finite or the
    denominator is not > 0."""
    if numerator is None or denominator is None:
        return math.nan
    if not (math.isfinite(numerator) and math.isfinite(denominator)) or denominator <= 0:
        return math.nan
    return numerator / denominator


def _number(x: float | None) -> str:
    """A number for the last line and the table: 3 significant digits, nan."""
    if x is None or not math.isfinite(x):
        return "nan"
    return f"{x:.3g}"


def last_line(overhead_ratio: float | None, speedup_to_steady: float | None,
              parallel_speedup_2: float | None,
              steady_mode_speedup_fine: float | None = None) -> str:
    """``overhead_ratio X speedup_to_steady Y parallel_speedup_2 Z
    steady_mode_speedup_fine W``; a number that could not be measured (a part
    skipped or failed) is ``nan``."""
    return (f"overhead_ratio {_number(overhead_ratio)} "
            f"speedup_to_steady {_number(speedup_to_steady)} "
            f"parallel_speedup_2 {_number(parallel_speedup_2)} "
            f"steady_mode_speedup_fine {_number(steady_mode_speedup_fine)}")


@dataclass
class RunRecord:
    """One run toward the steady state.

    status: 'steady' (granularSteadyState's criterion ended it), 'ended'
    (reached endTime without it, e.g. a --quick run), 'diverged' (the solver
    stopped with an error: reason), 'budget' (killed at the wall-time budget)
    or 'failed' (a step before the solver failed).  wall: solver wall seconds
    (summed over Allrun's stages; meshing, decomposition and reconstruction
    are not included); time_reached: the last complete step's simulated time.
    """

    name: str
    mesh: str
    method: str
    ranks: int
    status: str
    time_reached: float | None = None
    steady_time: float | None = None
    wall: float = 0.0
    cpu: float = 0.0
    #: the largest peak resident memory of one solver process [MB]
    peak_rss_mb: float | None = None
    steps: int = 0
    dt: float | None = None
    courant_max: float | None = None
    reason: str | None = None
    case: str = ""
    stages: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def wall_to(record: RunRecord, target: float | None) -> tuple[float, str]:
    """Wall seconds of a run to the simulated time ``target`` and how it is known.

    'measured': the run reached its steady state, or ``target`` (a --quick
    run that ended there); 'projected': it stopped earlier (diverged, budget,
    failed), so its wall time per simulated second times ``target`` (a lower
    bound if it diverged, since then it never gets there); 'none': nothing
    to go on (no step, or no target).
    """
    if record.status == "steady" and record.steady_time is not None:
        return record.wall, "measured"
    t = record.time_reached
    if target is None or not math.isfinite(target) or t is None or t <= 0:
        return math.nan, "none"
    if t >= target * (1 - 1e-9):
        if record.status == "ended" and t > target * (1 + 1e-6):
            return record.wall * target / t, "projected"    # ran past it, not steady
        return record.wall, "measured"
    if record.wall <= 0:
        return math.nan, "none"
    return record.wall * target / t, "projected"


# --------------------------------------------------------------------------- #
# Case preparation
# --------------------------------------------------------------------------- #

def cell_count(case: str | Path) -> int | None:
    """Cells of a case's mesh (constant/polyMesh/owner's note, else log.checkMesh)."""
    owner = Path(case) / "constant" / "polyMesh" / "owner"
    if owner.is_file():
        with open(owner, "rb") as f:
            m = _OWNER_NOTE.search(f.read(4096))
        if m:
            return int(m.group(1))
    log = Path(case) / "log.checkMesh"
    if log.is_file():
        m = re.search(r"^\s*cells:\s+(\d+)", log.read_text(errors="replace"), re.M)
        if m:
            return int(m.group(1))
    return None


def fixed_outer_correctors(case: str | Path, n_outer: int | None = None) -> int:
    """Remove the PIMPLE outer-loop residual control of system/fvSolution (so
    every step does exactly nOuterCorrectors outer correctors), optionally set
    nOuterCorrectors; return it."""
    with FoamFile(Path(case) / "system" / "fvSolution") as f:
        pimple = f["PIMPLE"]
        for key in ("residualControl", "outerCorrectorResidualControl"):
            if key in pimple:
                del pimple[key]
        if n_outer is not None:
            pimple["nOuterCorrectors"] = n_outer
        return int(pimple.get("nOuterCorrectors", 1))


def stock_pressure_solves(case: str | Path) -> bool:
    """Make granularPimpleFoam select p_rgh's Final solver settings as v1912's
    pimpleFoam does, in the last pressure corrector of every outer corrector:
    remove PIMPLE's ``finalSolverOnLastOuter``.  Returns whether it was on."""
    with FoamFile(Path(case) / "system" / "fvSolution") as f:
        pimple = f["PIMPLE"]
        was_on = bool(pimple.get("finalSolverOnLastOuter", False))
        if "finalSolverOnLastOuter" in pimple:
            del pimple["finalSolverOnLastOuter"]
        return was_on


def pimple_settings(case: str | Path) -> dict[str, Any]:
    """The PIMPLE dictionary of a case's fvSolution, as plain values."""
    pimple = FoamFile(Path(case) / "system" / "fvSolution")["PIMPLE"]
    out: dict[str, Any] = {}
    for k, v in pimple.as_dict().items():
        out[k] = v if isinstance(v, (bool, int, float, str)) else str(v)
    return out


def _short_run_control(case: Path, start: float, dt: float, steps: int) -> None:
    """controlDict for a run of exactly ``steps`` fixed steps from ``start``,
    writing nothing and without function objects (the solver's cost alone)."""
    with FoamFile(case / "system" / "controlDict") as f:
        f["startFrom"] = "startTime"
        f["startTime"] = start
        f["endTime"] = start + steps * dt
        f["deltaT"] = dt
        f["adjustTimeStep"] = False
        f["writeControl"] = "timeStep"
        f["writeInterval"] = 100 * steps
        if "functions" in f:
            del f["functions"]


def restart_case(source: str | Path, time: str, dest: str | Path, dt: float,
                 steps: int, n_outer: int | None = None) -> Path:
    """A granularPimpleFoam case in ``dest`` that runs ``steps`` steps of ``dt``
    from the write ``time`` of ``source`` (its system, constant, caseParameters,
    geometry.json and that time folder), with a fixed number of outer
    correctors and no function objects or writes."""
    source, dest = Path(source), Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for name in ("system", "constant", time):
        shutil.copytree(source / name, dest / name)
    for name in ("caseParameters", "geometry.json"):
        if (source / name).is_file():
            shutil.copy2(source / name, dest / name)
    _short_run_control(dest, float(time), dt, steps)
    fixed_outer_correctors(dest, n_outer)
    return dest


def _field(case: Path, time: str, name: str) -> np.ndarray:
    values = FoamCase(case)[time][name].internal_field
    return np.asarray(values, dtype=float)


def mean_viscosity(case: str | Path, time: str) -> float:
    """Volume average of nu [m2/s] at a write of a granularPimpleFoam case.

    Uses the written nu (writeNu), else nu = min(dp^2 eta0 exp(thetaStar/theta),
    nuMax) from theta and transportProperties.  Cell volumes from
    ``postProcess -func writeCellVolumes`` (written into that time folder).
    """
    case = Path(case)
    if not (case / time / "V").is_file():
        subprocess.run(["postProcess", "-case", str(case), "-func", "writeCellVolumes",
                        "-time", time], capture_output=True, check=True, env=case_env(case))
    volume = _field(case, time, "V")
    if (case / time / "nu").is_file():
        nu = _field(case, time, "nu")
    else:
        from granularfoam.case import resolve_parameter
        tp = FoamFile(case / "constant" / "transportProperties")
        coeffs = tp["exponentialCoeffs"]

        def value(d: Any, key: str) -> float:
            v = d[key]
            v = getattr(v, "value", v)
            return float(resolve_parameter(case, v))

        dp, eta0 = value(tp, "dp"), value(coeffs, "eta0")
        theta_star, nu_max = value(coeffs, "thetaStar"), value(coeffs, "nuMax")
        theta = _field(case, time, "theta")
        nu = np.minimum(dp**2 * eta0 * np.exp(np.minimum(theta_star / theta, 700.0)),
                        nu_max)
    volume, nu = np.broadcast_arrays(volume, nu)
    return float(np.sum(nu * volume) / np.sum(volume))


_P_RGH = re.compile(r"(?<![A-Za-z0-9_])p_rgh")


def newtonian_case(granular: str | Path, time: str, dest: str | Path,
                   nu: float) -> Path:
    """A pimpleFoam case in ``dest`` from a granularPimpleFoam case (as made by
    :func:`restart_case`): the same mesh, controlDict (application pimpleFoam,
    the same libs, so navierSlip loads), fvSchemes, fvSolution (p_rgh renamed
    p), U and phi of ``time``, p = the state's p_rgh (pimpleFoam has no
    gravity), laminar, Newtonian with viscosity ``nu`` [m2/s]."""
    granular, dest = Path(granular), Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    (dest / "constant").mkdir(parents=True)
    shutil.copytree(granular / "system", dest / "system")
    shutil.copytree(granular / "constant" / "polyMesh", dest / "constant" / "polyMesh")
    shutil.copy2(granular / "constant" / "turbulenceProperties",
                 dest / "constant" / "turbulenceProperties")
    (dest / "constant" / "transportProperties").write_text(
        "FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
        "    class       dictionary;\n    object      transportProperties;\n}\n"
        "// Newtonian at the volume average of the granular state's nu\n"
        "transportModel  Newtonian;\n"
        f"nu              [0 2 -1 0 0 0 0] {nu:.12g};\n")
    with FoamFile(dest / "system" / "controlDict") as f:
        f["application"] = NEWTONIAN_SOLVER
    fvs = dest / "system" / "fvSolution"
    fvs.write_text(_P_RGH.sub("p", fvs.read_text()))
    src, out = granular / time, dest / time
    out.mkdir()
    for name in ("U", "phi"):
        if (src / name).is_file():
            shutil.copy2(src / name, out / name)
    if (src / "uniform").is_dir():
        shutil.copytree(src / "uniform", out / "uniform")
    data = (src / "p_rgh").read_bytes()
    data = re.sub(rb"(\bobject\s+)p_rgh(\s*;)", rb"\1p\2", data, count=1)
    (out / "p").write_bytes(data)
    return dest


#: pimpleFoam built from the v1912 source with the project's wmake rules
SAME_BUILD_SOLVER = "pimpleFoamSameBuild"


def build_same_rules_newtonian(workdir: str | Path) -> tuple[Path | None, str]:
    """pimpleFoam compiled from the OpenFOAM source that ./Allsetup unpacks
    ($WM_PROJECT_DIR/applications/solvers/incompressible/pimpleFoam) with the
    wmake rules granularPimpleFoam is built with, into WORKDIR/build/bin as
    SAME_BUILD_SOLVER: Debian's pimpleFoam is an -O3 build, the project's
    code is built at -O2 (docs/performance.md), and the ratio against this
    one is the physics' alone.  (its bin folder, or None, and why not)."""
    project = os.environ.get("WM_PROJECT_DIR")
    src = Path(project or "") / "applications" / "solvers" / "incompressible" / "pimpleFoam"
    if not project or not (src / "pimpleFoam.C").is_file():
        return None, f"no pimpleFoam source in {src}"
    build = Path(workdir).resolve() / "build" / "pimpleFoam"
    bindir = build.parent / "bin"
    exe = bindir / SAME_BUILD_SOLVER
    if exe.is_file():
        return bindir, "built before"
    if build.exists():
        shutil.rmtree(build)
    build.mkdir(parents=True)
    bindir.mkdir(parents=True, exist_ok=True)
    for f in src.iterdir():
        if f.is_file():
            shutil.copy2(f, build / f.name)
    shutil.copytree(src / "Make", build / "Make")
    (build / "Make" / "files").write_text(f"pimpleFoam.C\n\nEXE = {exe}\n")
    proc = subprocess.run(["wmake"], cwd=build, capture_output=True, text=True)
    (build / "log.wmake").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0 or not exe.is_file():
        return None, f"wmake failed (see {build / 'log.wmake'})"
    return bindir, "built"


def same_build_case(newtonian: str | Path, dest: str | Path) -> Path:
    """A copy of :func:`newtonian_case`'s case that runs SAME_BUILD_SOLVER."""
    newtonian, dest = Path(newtonian), Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(newtonian, dest, ignore=shutil.ignore_patterns("log.*"))
    with FoamFile(dest / "system" / "controlDict") as f:
        f["application"] = SAME_BUILD_SOLVER
    return dest


#: the instruction counter of --instructions: valgrind's callgrind, its
#: profile discarded (the count is in its summary line)
CALLGRIND = ("valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null")
_I_REFS = re.compile(r"==\d+==\s+I\s+refs:\s+([\d,]+)")


def instruction_count(text: str) -> int | None:
    """The instructions executed, from callgrind's summary line in a log."""
    m = _I_REFS.search(text)
    return int(m.group(1).replace(",", "")) if m else None


def count_instructions(case: Path, steps: int, label: str, reporter: Reporter,
                       extra_env: Mapping[str, str] | None = None
                       ) -> tuple[int | None, str | None]:
    """The instructions of ``steps`` steps of a short-run case (a copy of it,
    ``<case>-callgrind-<steps>``, with endTime moved) under callgrind; (the
    count or None, why not)."""
    copy = case.with_name(f"{case.name}-callgrind-{steps}")
    if copy.exists():
        shutil.rmtree(copy)
    shutil.copytree(case, copy, ignore=shutil.ignore_patterns("log.*"))
    with FoamFile(copy / "system" / "controlDict") as f:
        f["endTime"] = float(f["startTime"]) + steps * float(f["deltaT"])
        app = str(f["application"])
    log = copy / f"log.{app}"
    code, _, _ = _run_watched([*CALLGRIND, app], copy, log,
                              lambda: [log] if log.is_file() else [], label, reporter,
                              None, extra_env)
    text = log.read_text(errors="replace") if log.is_file() else ""
    count = instruction_count(text)
    if code != 0 or count is None:
        return None, fatal_reason(text) or f"exit status {code}, no instruction count"
    return count, None


def instructions_per_step(cases: Mapping[str, tuple[Path, Mapping[str, str]]],
                          short: int, long: int, reporter: Reporter) -> dict[str, Any]:
    """Part 1 with --instructions: each case's instructions per step over
    steps short+1 to long, (count(long) - count(short))/(long - short), and
    the ratios of the first case to the others."""
    if shutil.which(CALLGRIND[0]) is None:
        return {"note": "valgrind not found (Debian package valgrind)"}
    per_step: dict[str, float] = {}
    errors: dict[str, str] = {}
    for name, (case, env) in cases.items():
        counts = []
        for n in (short, long):
            c, why = count_instructions(case, n, f"{name} under callgrind, {n} steps",
                                        reporter, env)
            if c is None:
                errors[name] = why or "no count"
                break
            counts.append(c)
        if len(counts) == 2:
            per_step[name] = (counts[1] - counts[0]) / (long - short)
            reporter.say(f"  {name}: {per_step[name] / 1e6:.1f} million instructions per "
                         f"step over steps {short + 1}-{long}")
    first = next(iter(cases))
    ratios = {name: ratio(per_step.get(first), v)
              for name, v in per_step.items() if name != first}
    return {"per_step": per_step, "ratios": ratios, "steps": [short, long],
            "errors": errors, "counter": " ".join(CALLGRIND)}


def truncate(case: str | Path, end_time: float) -> None:
    """End a tutorial copy's run at ``end_time`` (a --quick run): controlDict
    endTime (and writeInterval, so that it is written), reached without the
    steady state as intended (no error: :func:`allow_unsteady_end`)."""
    case = Path(case)
    with FoamFile(case / "system" / "controlDict") as f:
        f["endTime"] = end_time
        f["writeInterval"] = end_time
    allow_unsteady_end(case)


def truncate_steady(case: str | Path, end_time: float) -> None:
    """End a tutorial copy's steady-mode run (system/controlDict.steady,
    which #includes controlDict: edited as text) after ``end_time``
    iterations, and write then."""
    path = Path(case) / "system" / "controlDict.steady"
    text = path.read_text()
    for key in ("endTime", "writeInterval"):
        text, n = re.subn(rf"^{key}(\s+)[^;]*;", rf"{key}\g<1>{end_time:g};", text,
                          flags=re.M)
        if n != 1:
            raise ValueError(f"{path}: no single '{key}' entry to set")
    path.write_text(text)


def _fresh_tutorial(case: Path) -> Path:
    if case.exists():
        shutil.rmtree(case)
    case.parent.mkdir(parents=True, exist_ok=True)
    copy_template(template_dir(), case)
    return case


# --------------------------------------------------------------------------- #
# Running, with progress and a budget
# --------------------------------------------------------------------------- #

class Reporter:
    """Progress lines: rewritten in place on a terminal, else one every
    ``interval`` seconds per run (and the first and last)."""

    def __init__(self, stream: TextIO | None = None, interval: float = 30.0) -> None:
        self.stream = sys.stdout if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval = interval
        self._last = -math.inf

    def say(self, text: str) -> None:
        """A line of its own."""
        if self.tty:
            self.stream.write("\r\033[K")
        self.stream.write(text + "\n")
        self.stream.flush()
        self._last = -math.inf

    def progress(self, text: str, wall: float, final: bool = False) -> None:
        if self.tty:
            self.stream.write("\r\033[K" + text + ("\n" if final else ""))
            self.stream.flush()
        elif final or wall - self._last >= self.interval:
            self._last = wall
            self.stream.write(text + "\n")
            self.stream.flush()


def _stage_logs(case: Path) -> list[Path]:
    """Allrun's stage logs (log.granularPimpleFoam.<stage>) in the order written."""
    logs = [p for p in case.glob(f"log.{SOLVER}.*") if p.is_file()]
    return sorted(logs, key=lambda p: p.stat().st_mtime)


def _run_watched(cmd: list[str], case: Path, out_log: Path,
                 solver_logs: Callable[[], list[Path]], label: str,
                 reporter: Reporter, budget: float | None,
                 extra_env: Mapping[str, str] | None = None
                 ) -> tuple[int | None, float, float | None]:
    """Run ``cmd`` in ``case`` (its own process group), output to ``out_log``,
    reporting the simulated time of the newest solver log.  Kill the group at
    ``budget`` wall seconds.  ``extra_env`` is added to the environment.
    Returns (exit status or None if killed, wall, the largest peak resident
    memory of one process of the group [MB], sampled each second)."""
    t0 = _time.monotonic()
    env = {**case_env(case), **(extra_env or {})}
    with open(out_log, "w") as out:
        proc = subprocess.Popen(cmd, cwd=case, stdout=out, stderr=subprocess.STDOUT,
                                env=env, start_new_session=True)
        killed = False
        monitors: dict[Path, LogMonitor] = {}
        peak_kb = 0
        try:
            while True:
                try:
                    proc.wait(timeout=1.0)
                    break
                except subprocess.TimeoutExpired:
                    pass
                peak_kb = max(peak_kb, group_peak_rss_kb(proc.pid))
                wall = _time.monotonic() - t0
                logs = solver_logs()
                if logs:
                    log = logs[-1]
                    if log not in monitors:          # read incrementally
                        monitors[log] = LogMonitor(log, Progress(0.0, 0.0))
                    p = monitors[log].update(wall)
                    t = "-" if p.time is None else f"{p.time:.6g}"
                    stage = (log.name.removeprefix(f"log.{SOLVER}.")
                             if log.name.startswith(f"log.{SOLVER}.") else "")
                    reporter.progress(f"  {label}{' [' + stage + ']' if stage else ''}:"
                                      f" t = {t} s, step {p.steps},"
                                      f" wall {duration(wall)}", wall)
                else:
                    reporter.progress(f"  {label}: preparing, wall {duration(wall)}", wall)
                if budget is not None and wall > budget:
                    killed = True
                    _kill_group(proc)
                    break
        except BaseException:
            _kill_group(proc)
            raise
    wall = _time.monotonic() - t0
    return (None if killed else proc.returncode), wall, (peak_kb / 1024 if peak_kb else None)


def group_peak_rss_kb(pgid: int) -> int:
    """The largest peak resident memory (VmHWM, kB) of the processes of the
    process group ``pgid`` now running (0 if none can be read)."""
    peak = 0
    for status in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = status.read_text().rsplit(")", 1)[1].split()
            if int(fields[2]) != pgid:          # field 5 of stat: the process group
                continue
            for line in (status.parent / "status").read_text().splitlines():
                if line.startswith("VmHWM:"):
                    peak = max(peak, int(line.split()[1]))
        except (OSError, IndexError, ValueError):
            continue
    return peak


def _kill_group(proc: subprocess.Popen) -> None:
    """Stop the process group of a process this module started (by its id)."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 10.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _record(name: str, mesh: str, method: str, ranks: int, case: Path,
            logs: Sequence[Path], code: int | None, workdir: Path,
            out_log: Path, peak_rss_mb: float | None = None) -> RunRecord:
    summaries = [read_log(p) for p in logs]
    stages = [{"log": p.name, "steps": len(s.steps), "time": s.time, "wall": s.wall,
               "cpu": s.cpu} for p, s in zip(logs, summaries)]
    with_steps = [s for s in summaries if s.steps]
    last = with_steps[-1] if with_steps else LogSummary()
    steady = next((s.steady_time for s in summaries if s.steady_time is not None), None)
    errors = [s.error for s in summaries if s.error]
    if code is None:
        status, reason = "budget", "wall-time budget used up"
    elif code == 0:
        status = "steady" if steady is not None else "ended"
        reason = None
    elif logs:
        status = "diverged"
        reason = errors[-1] if errors else f"exit status {code}"
    else:
        status = "failed"
        tail = out_log.read_text(errors="replace").strip().splitlines()[-3:] \
            if out_log.is_file() else []
        reason = f"exit status {code} before the solver started: " + " | ".join(tail)
    try:
        case_rel = str(case.relative_to(workdir))
    except ValueError:
        case_rel = str(case)
    return RunRecord(
        name=name, mesh=mesh, method=method, ranks=ranks, status=status,
        time_reached=last.time, steady_time=steady,
        wall=sum(s.wall for s in summaries), cpu=sum(s.cpu for s in summaries),
        steps=sum(len(s.steps) for s in summaries), dt=last.dt,
        courant_max=last.courant_max, reason=reason, case=case_rel, stages=stages,
        peak_rss_mb=peak_rss_mb)


def run_tutorial(workdir: Path, mesh: str, ranks: int, reporter: Reporter,
                 end_time: float | None = None, budget: float | None = None,
                 label: str | None = None, delta_t: float | None = None,
                 name: str = "default", tag: str = "", steady: bool = False) -> RunRecord:
    """The tutorial's method: a fresh copy of the tutorial in
    ``workdir/<mesh>/<name>-np<ranks><tag>``, its ``./Allrun -mesh M -np N``
    (from rest to the steady state, or to ``end_time``).  ``delta_t``: the
    controlDict's deltaT (the step after the start-up stage) set to it.
    ``steady``: ``./Allrun -steady``, the steady mode (end_time is then an
    iteration count)."""
    case = _fresh_tutorial(workdir / mesh / f"{name}-np{ranks}{tag}")
    if end_time is not None:
        truncate(case, end_time)
    if delta_t is not None:
        with FoamFile(case / "system" / "controlDict") as f:
            f["deltaT"] = delta_t
    label = label or f"{name} method, {mesh}, {ranks} rank{'s' if ranks > 1 else ''}"
    out = case / "log.Allrun"
    if end_time is not None and steady:
        truncate_steady(case, end_time)
    cmd = ["./Allrun", "-mesh", mesh, "-np", str(ranks)] + (["-steady"] if steady else [])
    code, _, peak = _run_watched(cmd, case, out, lambda: _stage_logs(case), label,
                                 reporter, budget)
    rec = _record(name, mesh, name, ranks, case, _stage_logs(case), code, workdir, out,
                  peak)
    _report_record(reporter, label, rec)
    return rec


#: --quick: the runs "to steady" end after this many start-up steps
QUICK_STEPS = 5


def _tutorial_steps() -> tuple[float | None, float]:
    """The tutorial's start-up dt (caseParameters startupDeltaT; None if it
    has none) and its controlDict deltaT (the step after the start-up)."""
    params = read_case_parameters(template_dir())
    dt = float(FoamFile(template_dir() / "system" / "controlDict")["deltaT"])
    return (float(params["startupDeltaT"]) if "startupDeltaT" in params else None), dt


def quick_end_time(quick_time: float | None) -> float:
    """The end time of the --quick runs: ``quick_time``, or QUICK_STEPS steps
    of the tutorial's start-up dt (else of its controlDict deltaT)."""
    if quick_time is not None:
        return quick_time
    dt0, dt = _tutorial_steps()
    return QUICK_STEPS * (dt if dt0 is None else dt0)


def startup_delta_t() -> float | None:
    """The tutorial's start-up dt if its later dt is larger, else None (the
    whole run is at one dt)."""
    dt0, dt = _tutorial_steps()
    return dt0 if dt0 is not None and dt > dt0 * (1 + 1e-9) else None


def baseline_dt(record: RunRecord, courant: float = BASELINE_COURANT) -> float | None:
    """The baseline's fixed dt: Courant number ``courant`` at the tutorial
    run's last state, courant dt_last/Co_last (Co is proportional to dt)."""
    if record.dt is None or record.courant_max is None or not record.courant_max > 0:
        return None
    return float(f"{courant * record.dt / record.courant_max:.4g}")


def run_solver_case(case: Path, label: str, reporter: Reporter,
                    budget: float | None = None,
                    extra_env: Mapping[str, str] | None = None) -> tuple[int | None, Path]:
    """Run a case's controlDict application serially into log.<application>
    (its peak resident memory in MB goes to log.<application>.peakRSS)."""
    app = str(FoamFile(case / "system" / "controlDict")["application"])
    log = case / f"log.{app}"
    code, _, peak = _run_watched([app], case, log, lambda: [log] if log.is_file() else [],
                                 label, reporter, budget, extra_env)
    log.with_name(log.name + ".peakRSS").write_text(f"{peak or 0:.1f}\n")
    return code, log


def run_baseline(workdir: Path, mesh: str, mesh_from: Path, dt: float,
                 reporter: Reporter, budget: float | None,
                 end_time: float | None = None) -> RunRecord:
    """The plain baseline in ``workdir/<mesh>/baseline-np1``: the tutorial from
    rest in one stage at the fixed ``dt``, ``nOuterCorrectors 1`` (residual
    control removed), everything else as the tutorial; the mesh copied from
    ``mesh_from``.  Ends at the steady criterion, ``end_time`` or the budget."""
    case = _fresh_tutorial(workdir / mesh / "baseline-np1")
    shutil.copytree(mesh_from / "constant" / "polyMesh", case / "constant" / "polyMesh")
    # the mesh's free-surface height (granularfoam-mesh writes it with the mesh)
    for name in ("geometry.json", "constant/hRef"):
        if (mesh_from / name).is_file():
            shutil.copy2(mesh_from / name, case / name)
    shutil.copytree(case / "0.orig", case / "0")
    with FoamFile(case / "system" / "controlDict") as f:
        f["deltaT"] = dt
        f["adjustTimeStep"] = False
        f["startFrom"] = "startTime"
        f["startTime"] = 0
        if TIME_STEP_FUNCTION in f["functions"]:      # one fixed dt from rest
            del f["functions", TIME_STEP_FUNCTION]
    if end_time is not None:
        truncate(case, end_time)
    fixed_outer_correctors(case, 1)
    label = f"baseline (dt {dt:.3g} s, 1 outer corrector), {mesh}"
    code, log = run_solver_case(case, label, reporter, budget)
    rec = _record("baseline", mesh, "baseline", 1, case, [log], code, workdir, log)
    _report_record(reporter, label, rec)
    return rec


def _report_record(reporter: Reporter, label: str, rec: RunRecord) -> None:
    t = "-" if rec.time_reached is None else f"{rec.time_reached:.6g}"
    what = {"steady": lambda: f"steady at t = {rec.steady_time:g} s",
            "ended": lambda: f"ended at t = {t} s (no steady state)",
            "diverged": lambda: f"stopped at t = {t} s: {rec.reason}",
            "budget": lambda: f"budget used up at t = {t} s",
            "failed": lambda: f"failed: {rec.reason}"}[rec.status]()
    reporter.say(f"  {label}: {what}; solver wall {rec.wall:.1f} s, {rec.steps} steps")


@dataclass
class StepCost:
    """Per-step cost of a short run: seconds per step after ``skip`` steps,
    linear-solver iterations per step, the steps done, the error if any."""

    solver: str
    seconds_per_step: float
    steps: int
    skip: int
    iterations: dict[str, float]
    error: str | None
    case: str
    #: the solver's peak resident memory [MB]
    peak_rss_mb: float | None = None

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def median_round(rounds: Sequence[tuple[StepCost, StepCost, float]]
                 ) -> tuple[StepCost, StepCost, float]:
    """The round whose ratio is the median (the lower middle one of an even
    number; a round with a nan ratio counts as the largest)."""
    if not rounds:
        raise ValueError("no rounds")
    order = sorted(rounds, key=lambda r: math.inf if math.isnan(r[2]) else r[2])
    return order[(len(order) - 1) // 2]


def _peak_rss(log: Path) -> float | None:
    try:
        v = float(log.with_name(log.name + ".peakRSS").read_text())
    except (OSError, ValueError):
        return None
    return v if v > 0 else None


def measure_steps(case: Path, skip: int, label: str, reporter: Reporter,
                  workdir: Path, extra_env: Mapping[str, str] | None = None) -> StepCost:
    """Run a short case and measure its CPU seconds per step (ExecutionTime)."""
    code, log = run_solver_case(case, label, reporter, extra_env=extra_env)
    s = read_log(log)
    error = s.error or (None if code == 0 else f"exit status {code}")
    try:
        rel = str(case.relative_to(workdir))
    except ValueError:
        rel = str(case)
    cost = StepCost(solver=log.name.removeprefix("log."),
                    seconds_per_step=seconds_per_step(s.steps, skip),
                    steps=len(s.steps), skip=skip,
                    iterations=iterations_per_step(s, skip), error=error, case=rel,
                    peak_rss_mb=_peak_rss(log))
    reporter.say(f"  {label}: {cost.seconds_per_step:.4g} s/step over steps "
                 f"{skip + 1}-{cost.steps}" + (f" ({error})" if error else ""))
    return cost


# --------------------------------------------------------------------------- #
# The parts
# --------------------------------------------------------------------------- #

@dataclass
class Settings:
    """What a benchmark run does (the command line's options)."""

    mesh: str = "standard"
    workdir: Path = Path("results") / "benchmark"
    quick: bool = False
    skip: frozenset[str] = frozenset()
    steps: int = 30
    skip_steps: int = 5
    #: overhead: rounds of (granularPimpleFoam, pimpleFoam), alternating
    overhead_rounds: int = OVERHEAD_ROUNDS
    #: parallel: rounds of (1 rank, 2 ranks) runs to steady, alternating
    parallel_rounds: int = PARALLEL_ROUNDS
    baseline_budget: float | None = 600.0
    steady_budget: float | None = None
    baseline_dt: float | None = None
    fine_steady: bool = True
    #: steadymode: the steady mode against the tutorial's method on this mesh
    #: (W of the last line) and on ``mesh``
    steady_mode_mesh: str = STEADY_MODE_MESH
    interval: float = 30.0
    #: --quick: the runs "to steady" end at this simulated time instead
    #: (None: QUICK_STEPS steps of the tutorial's start-up dt)
    quick_time: float | None = None
    #: overhead: also count the instructions per step (callgrind)
    instructions: bool = False

    @property
    def scaling_meshes(self) -> tuple[str, ...]:
        if self.quick:
            return tuple(dict.fromkeys(("coarse", self.mesh)))
        return MESHES


def machine_info() -> dict[str, Any]:
    """The machine, for the record: CPUs, CPU model, load, OpenFOAM, Python."""
    model = None
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = list(os.getloadavg())
    except OSError:
        load = None
    return {"cpus": os.cpu_count(), "cpu_model": model, "load_average": load,
            "system": platform.platform(), "python": platform.python_version(),
            "openfoam": os.environ.get("WM_PROJECT_VERSION")}


def write_json_atomic(path: str | Path, data: Any) -> Path:
    """Write JSON atomically (granularfoam.sweep.write_atomic): a reader sees
    the old file or the new one, never a part."""
    return write_atomic(path, json.dumps(data, indent=2, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    if isinstance(o, Path):
        return str(o)
    if isinstance(o, (set, frozenset)):
        return sorted(o)
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not JSON serialisable: {o!r}")


def _clean(x: Any) -> Any:
    """nan/inf -> None for JSON (strict JSON has no nan)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def _profile_difference(case: Path, reference: Path) -> float | None:
    from granularfoam.verify import profile_difference
    try:
        return profile_difference(case, reference)
    except (FileNotFoundError, ValueError):
        return None


class Benchmark:
    """Runs the parts in order and keeps the result (written after each part)."""

    def __init__(self, settings: Settings, reporter: Reporter | None = None) -> None:
        self.s = settings
        self.r = reporter or Reporter(interval=settings.interval)
        self.workdir = Path(settings.workdir)
        self.runs: dict[str, RunRecord] = {}
        self.result: dict[str, Any] = {
            "benchmark": "granularFoam silo", "mesh": settings.mesh,
            "quick": settings.quick,
            "settings": {k: v for k, v in asdict(settings).items()},
            "machine": machine_info(),
            "tutorial": {"pimple": pimple_settings(template_dir())},
            "started": _time.strftime("%Y-%m-%d %H:%M:%S"),
        }

    # -- bookkeeping --------------------------------------------------------
    def save(self) -> None:
        self.result["runs"] = {k: v.to_json() for k, v in self.runs.items()}
        write_json_atomic(self.workdir / RESULT_FILE, _clean(self.result))

    def _end_time(self) -> float | None:
        return quick_end_time(self.s.quick_time) if self.s.quick else None

    def tutorial_run(self, mesh: str, ranks: int = 1, round_: int = 0) -> RunRecord:
        """The tutorial's method on ``ranks`` ranks (``round_`` > 0: a repeat,
        in its own folder ``default-np<ranks>-r<round_ + 1>``)."""
        tag = f"-r{round_ + 1}" if round_ else ""
        key = f"{mesh}/default-np{ranks}{tag}"
        if key not in self.runs:
            label = (f"default method, {mesh}, {ranks} rank{'s' if ranks > 1 else ''}"
                     + (f", round {round_ + 1}" if round_ else ""))
            self.runs[key] = run_tutorial(self.workdir, mesh, ranks, self.r,
                                          end_time=self._end_time(),
                                          budget=self.s.steady_budget, label=label,
                                          tag=tag)
            self.save()
        return self.runs[key]

    def small_step_run(self, mesh: str) -> RunRecord | None:
        """The tutorial with every step at its start-up dt, on 1 rank, if the
        tutorial steps on with a larger one (None otherwise).  Its steady time
        is the closer to the physical transient: the baseline's projection
        goes to the earlier of the two steady times, not to the later one that
        a large dt reaches (the slow outer iteration, docs/numerics.md)."""
        dt0 = startup_delta_t()
        if dt0 is None:
            return None
        key = f"{mesh}/startupdt-np1"
        if key not in self.runs:
            self.runs[key] = run_tutorial(
                self.workdir, mesh, 1, self.r, end_time=self._end_time(),
                budget=self.s.steady_budget, delta_t=dt0, name="startupdt",
                label=f"the tutorial at dt {dt0:g} s throughout, {mesh}, 1 rank")
            self.save()
        return self.runs[key]

    # -- parts --------------------------------------------------------------
    def speedup(self) -> dict[str, Any]:
        """Part 2: the baseline against the tutorial's method, 1 rank."""
        self.r.say(f"[speedup_to_steady] {self.s.mesh} mesh")
        ref = self.tutorial_run(self.s.mesh, 1)
        out: dict[str, Any] = {"default": ref.name, "target_time": None}
        target = ref.steady_time if ref.status == "steady" else (
            ref.time_reached if self.s.quick and ref.status == "ended" else None)
        out["target_time"] = target
        dt = self.s.baseline_dt or baseline_dt(ref)
        if dt is not None and self.s.quick and ref.dt:
            dt = min(dt, ref.dt)            # the quick run's state is not developed
        out["baseline_dt"] = dt
        out["baseline_courant"] = BASELINE_COURANT if not self.s.baseline_dt else None
        if dt is None or target is None:
            out.update(value=math.nan, kind="none",
                       note=f"the default method did not reach a steady state "
                            f"({ref.status}: {ref.reason})" if target is None
                       else "no Courant number in the default run's log")
            self.result["speedup"] = out
            self.save()
            return out
        small = self.small_step_run(self.s.mesh)
        projection = target
        if small is not None:
            out["small_step"] = {"dt": small.dt, "status": small.status,
                                 "steady_time": small.steady_time, "wall": small.wall}
            if small.status == "steady" and small.steady_time is not None:
                projection = min(target, small.steady_time)
                out["small_step"]["speedup"] = ratio(small.wall, ref.wall)
                out["small_step"]["profile_difference"] = _profile_difference(
                    self.workdir / ref.case, self.workdir / small.case)
        out["projection_time"] = projection
        base = run_baseline(self.workdir, self.s.mesh,
                            self.workdir / self.s.mesh / "default-np1", dt, self.r,
                            self.s.baseline_budget, end_time=self._end_time())
        self.runs[f"{self.s.mesh}/baseline-np1"] = base
        diff = None
        if base.status in ("steady", "ended") and ref.status in ("steady", "ended"):
            diff = _profile_difference(self.workdir / base.case, self.workdir / ref.case)
        wrong = (base.status == "steady" and not self.s.quick
                 and (diff is None or diff > PROFILE_TOLERANCE))
        if wrong:
            # its criterion was met by another profile: it has not reached the
            # steady state of the default method, like a run that diverged
            base_wall, kind = wall_to(replace(base, status="diverged"), projection)
        else:
            base_wall, kind = wall_to(base, projection)
        default_wall, _ = wall_to(ref, target)
        value = ratio(base_wall, default_wall)
        if kind == "projected":
            kind = ("lower_bound_wrong_profile" if wrong
                    else "lower_bound_diverged" if base.status in ("diverged", "failed")
                    else "projected_budget")
        out.update(value=value, kind=kind, baseline_wall_to_target=base_wall,
                   default_wall=default_wall, profile_difference=diff,
                   same_profile=(None if diff is None else diff <= PROFILE_TOLERANCE),
                   baseline={"status": base.status, "time_reached": base.time_reached,
                             "steady_time": base.steady_time, "wall": base.wall,
                             "reason": base.reason})
        if self.s.quick:
            out["kind"] = "quick_" + out["kind"]
        self.result["speedup"] = out
        self.save()
        return out

    def parallel(self) -> dict[str, Any]:
        """Part 3: the tutorial's method on 1 and 2 ranks."""
        self.r.say(f"[parallel_speedup_2] {self.s.mesh} mesh")
        one = self.tutorial_run(self.s.mesh, 1)
        target = one.steady_time if one.status == "steady" else (
            one.time_reached if self.s.quick and one.status == "ended" else None)
        if target is None:                # nothing to compare a 2-rank run with
            out = {"value": math.nan, "kind": "none", "status_1": one.status,
                   "note": f"the 1-rank run did not reach a steady state "
                           f"({one.status}: {one.reason}); no 2-rank run"}
            self.result["parallel"] = out
            self.save()
            return out
        # The machine's speed drifts by tens of per cent over minutes: 1 and 2
        # ranks take turns for parallel_rounds rounds (the first 1-rank run is
        # the speedup part's), and the speedup is the median round's
        rounds: list[dict[str, Any]] = []
        for k in range(self.s.parallel_rounds):
            one_k = one if k == 0 else self.tutorial_run(self.s.mesh, 1, k)
            two_k = self.tutorial_run(self.s.mesh, PARALLEL_RANKS, k)
            w1, _ = wall_to(one_k, target)
            w2, kind = wall_to(two_k, target)
            diff = None
            if one_k.status in ("steady", "ended") and two_k.status in ("steady", "ended"):
                diff = _profile_difference(self.workdir / two_k.case,
                                           self.workdir / one.case)
            rounds.append({"wall_1": w1, "wall_2": w2, "kind": kind,
                           "value": ratio(w1, w2), "profile_difference": diff,
                           "status_1": one_k.status, "status_2": two_k.status})
            if not math.isfinite(rounds[-1]["value"]):
                break                     # a run that failed: no more rounds
        finite = sorted((r for r in rounds if math.isfinite(r["value"])),
                        key=lambda r: r["value"])
        mid = finite[(len(finite) - 1) // 2] if finite else rounds[0]
        diffs = [r["profile_difference"] for r in rounds
                 if r["profile_difference"] is not None]
        diff = max(diffs) if diffs else None
        out = {"value": mid["value"], "kind": ("quick_" if self.s.quick else "") + mid["kind"],
               "wall_1": mid["wall_1"], "wall_2": mid["wall_2"], "target_time": target,
               "status_1": mid["status_1"], "status_2": mid["status_2"],
               "profile_difference": diff,
               "same_profile": None if diff is None else diff <= PROFILE_TOLERANCE,
               "rounds": rounds}
        self.result["parallel"] = out
        self.save()
        return out

    def steady_mode_run(self, mesh: str, ranks: int = 1) -> RunRecord:
        """The tutorial's steady mode (``./Allrun -steady``) from rest."""
        key = f"{mesh}/steady-np{ranks}"
        if key not in self.runs:
            self.runs[key] = run_tutorial(
                self.workdir, mesh, ranks, self.r, end_time=self._end_time(),
                budget=self.s.steady_budget, name="steady", steady=True,
                label=f"steady mode, {mesh}, {ranks} rank{'s' if ranks > 1 else ''}")
            self.save()
        return self.runs[key]

    def steadymode(self) -> dict[str, Any]:
        """Part 5: the steady mode against the tutorial's method, both from
        rest to granularSteadyState's criterion, 1 rank, on steady_mode_mesh
        (the value: W) and on the main mesh."""
        meshes = tuple(dict.fromkeys((self.s.steady_mode_mesh, self.s.mesh)))
        self.r.say("[steady_mode_speedup] " + ", ".join(meshes))
        rows: dict[str, dict[str, Any]] = {}
        for mesh in meshes:
            ref = self.tutorial_run(mesh, 1)
            st = self.steady_mode_run(mesh, 1)
            measured = ref.status == "steady" and st.status == "steady"
            if self.s.quick:
                measured = ref.status in ("steady", "ended") and st.status in ("steady", "ended")
            diff = (_profile_difference(self.workdir / st.case, self.workdir / ref.case)
                    if measured else None)
            cells = cell_count(self.workdir / st.case)
            rows[mesh] = {
                "cells": cells,
                "value": ratio(ref.wall, st.wall) if measured else math.nan,
                "cpu_ratio": ratio(ref.cpu, st.cpu) if measured else math.nan,
                "kind": ("quick_measured" if self.s.quick else "measured") if measured
                        else "none",
                "tutorial": {"status": ref.status, "steady_time": ref.steady_time,
                             "steps": ref.steps, "wall": ref.wall, "cpu": ref.cpu,
                             "peak_rss_mb": ref.peak_rss_mb},
                "steady": {"status": st.status, "iterations": st.steady_time,
                           "steps": st.steps, "wall": st.wall, "cpu": st.cpu,
                           "reason": st.reason, "peak_rss_mb": st.peak_rss_mb,
                           "microseconds_per_cell_iteration": steady_cost_per_cell(
                               st.cpu, st.steps, cells)},
                "profile_difference": diff}
        main = rows[self.s.steady_mode_mesh]
        out = {"value": main["value"], "kind": main["kind"],
               "mesh": self.s.steady_mode_mesh, "meshes": rows}
        self.result["steadymode"] = out
        self.save()
        return out

    def _state(self) -> tuple[Path, str] | None:
        """A developed state on the main mesh: the latest complete write of
        the 1-rank tutorial run to steady (run now if the other parts did
        not run it, so that the overhead is measured on the same state
        whichever parts run; --quick: to its end time)."""
        key = f"{self.s.mesh}/default-np1"
        if key not in self.runs:
            self.r.say("  (state for the overhead: the tutorial run to steady)")
        case = self.workdir / self.tutorial_run(self.s.mesh, 1).case
        t = last_complete_time(case)
        return None if t is None or float(t) <= 0 else (case, t)

    def overhead(self) -> dict[str, Any]:
        """Part 1: granularPimpleFoam against pimpleFoam, per step."""
        self.r.say(f"[overhead_ratio] {self.s.mesh} mesh")
        state = self._state()
        if state is None:
            out = {"value": math.nan, "note": "no developed state written"}
            self.result["overhead"] = out
            self.save()
            return out
        source, t = state
        rec = self.runs[f"{self.s.mesh}/default-np1"]
        stage_dts = [read_log(source / st["log"]).dt for st in rec.stages]
        dt = next((d for d in reversed(stage_dts) if d), None) or float(
            FoamFile(source / "system" / "controlDict")["deltaT"])
        base = self.workdir / self.s.mesh
        g_case = restart_case(source, t, base / "overhead-granular", dt, self.s.steps)
        n_outer = fixed_outer_correctors(g_case)
        # the same pressure solves as pimpleFoam's (p_rghFinal's settings in
        # every outer corrector), so that the ratio is the physics'
        final_on_last_outer = stock_pressure_solves(g_case)
        nu = mean_viscosity(g_case, t)
        n_case = newtonian_case(g_case, t, base / "overhead-pimpleFoam", nu)
        self.r.say(f"  state t = {t} s of {rec.case}, dt = {dt:g} s, {self.s.steps} "
                   f"steps, {n_outer} outer correctors, mean nu = {nu:.4g} m2/s")
        # The machine's speed drifts by tens of per cent over minutes: the two
        # solvers take turns, and the ratio is the median of the rounds' ratios
        # pimpleFoam built as granularPimpleFoam is: the same rounds, beside
        bindir, built = build_same_rules_newtonian(self.workdir)
        self.r.say(f"  {SAME_BUILD_SOLVER} (the project's wmake rules): {built}")
        # (its case, its environment: its bin folder first on PATH), if built
        same_run = (same_build_case(n_case, base / "overhead-pimpleFoamSameBuild"),
                    {**SAME_ALLOCATOR, "PATH": f"{bindir}{os.pathsep}{os.environ['PATH']}"}
                    ) if bindir else None
        rounds: list[tuple[StepCost, StepCost, float]] = []
        same: list[tuple[StepCost, StepCost, float]] = []
        for k in range(self.s.overhead_rounds):
            tag = f", round {k + 1}/{self.s.overhead_rounds}"
            g = measure_steps(g_case, self.s.skip_steps, f"{SOLVER}, {self.s.mesh}{tag}",
                              self.r, self.workdir, SAME_ALLOCATOR)
            n = measure_steps(n_case, self.s.skip_steps,
                              f"{NEWTONIAN_SOLVER} (nu {nu:.3g}), {self.s.mesh}{tag}",
                              self.r, self.workdir, SAME_ALLOCATOR)
            rounds.append((g, n, ratio(g.seconds_per_step, n.seconds_per_step)))
            if same_run:
                m = measure_steps(same_run[0], self.s.skip_steps,
                                  f"{SAME_BUILD_SOLVER}, {self.s.mesh}{tag}",
                                  self.r, self.workdir, same_run[1])
                same.append((g, m, ratio(g.seconds_per_step, m.seconds_per_step)))
        g, n, value = median_round(rounds)
        instructions = None
        if self.s.instructions:
            # the instruction counts do not depend on what else runs
            runs = {SOLVER: (g_case, SAME_ALLOCATOR), NEWTONIAN_SOLVER: (n_case, SAME_ALLOCATOR)}
            if same_run:
                runs[SAME_BUILD_SOLVER] = same_run
            instructions = instructions_per_step(runs, self.s.skip_steps, self.s.steps,
                                                 self.r)
        cells = cell_count(g_case)
        out = {"value": value,
               "state_time": float(t), "state_case": rec.case, "dt": dt,
               "steps": self.s.steps, "skip": self.s.skip_steps,
               "outer_correctors": n_outer, "nu_mean": nu, "cells": cells,
               "allocator_env": SAME_ALLOCATOR,
               "tutorial_finalSolverOnLastOuter": final_on_last_outer,
               "rounds": [{"granular": a.seconds_per_step, "newtonian": b.seconds_per_step,
                           "ratio": r} for a, b, r in rounds],
               "granular": g.to_json(), "newtonian": n.to_json(),
               "same_build": _same_build_result(same, built)}
        if instructions is not None:
            out["instructions"] = instructions
        self.result["overhead"] = out
        self.save()
        return out

    def scaling(self) -> list[dict[str, Any]]:
        """Part 4: cost per cell per step (from rest) and time to steady, per mesh."""
        self.r.say("[scaling] " + ", ".join(self.s.scaling_meshes))
        rows: list[dict[str, Any]] = []
        params = read_case_parameters(template_dir())
        dt = float(params.get("startupDeltaT", 0)) or float(
            FoamFile(template_dir() / "system" / "controlDict")["deltaT"])
        for mesh in self.s.scaling_meshes:
            case = self.workdir / "scaling" / f"{mesh}-steps"
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                with open(os.devnull, "w") as devnull:
                    stdout, sys.stdout = sys.stdout, devnull
                    try:
                        setup_silo_case(case, mesh, overwrite=True)
                    finally:
                        sys.stdout = stdout
            _short_run_control(case, 0.0, dt, self.s.steps)
            n_outer = fixed_outer_correctors(case)
            cost = measure_steps(case, self.s.skip_steps, f"{SOLVER} from rest, {mesh}",
                                 self.r, self.workdir)
            cells = cell_count(case)
            row: dict[str, Any] = {
                "mesh": mesh, "cells": cells, "dt": dt, "outer_correctors": n_outer,
                "seconds_per_step": cost.seconds_per_step,
                "microseconds_per_cell_step": (1e6 * ratio(cost.seconds_per_step, cells)
                                               if cells else math.nan),
                "microseconds_per_cell_iteration": (
                    1e6 * ratio(cost.seconds_per_step, cells * n_outer)
                    if cells and n_outer else math.nan),
                "peak_rss_mb": cost.peak_rss_mb,
                "step_error": cost.error, "steady": None}
            steady_run = (mesh == self.s.mesh and f"{mesh}/default-np1" in self.runs) or (
                not self.s.quick and (mesh != "fine" or self.s.fine_steady))
            if steady_run:
                rec = self.tutorial_run(mesh, 1)
                row["steady"] = {"status": rec.status, "steady_time": rec.steady_time,
                                 "time_reached": rec.time_reached, "wall": rec.wall,
                                 "steps": rec.steps, "reason": rec.reason}
            rows.append(row)
            self.result["scaling"] = rows
            self.save()
        return rows

    def run(self) -> dict[str, Any]:
        """All parts not skipped, in the order speedup, parallel, scaling,
        overhead (they share the 1-rank tutorial run; the overhead restarts
        from its last write); then the summary."""
        self.workdir.mkdir(parents=True, exist_ok=True)
        m = self.result["machine"]
        self.r.say(f"granularFoam benchmark: {self.s.mesh} mesh"
                   f"{' (--quick: runs end at t = %g s, not at the steady state)' % self._end_time() if self.s.quick else ''}"
                   f", workdir {self.workdir}")
        if m["load_average"] and m["cpus"] and m["load_average"][0] > 0.25 * m["cpus"]:
            self.r.say(f"  note: load average {m['load_average'][0]:.2f} on {m['cpus']} "
                       "CPUs: the machine is busy, the timings are not valid measurements")
        for part in ("speedup", "parallel", "steadymode", "scaling", "overhead"):
            if part not in self.s.skip:
                getattr(self, part)()
        self.result["finished"] = _time.strftime("%Y-%m-%d %H:%M:%S")
        self.result["machine"]["load_average_end"] = machine_info()["load_average"]
        self.result["summary"] = summary(self.result)
        self.save()
        return self.result


def _same_build_result(same: Sequence[tuple[StepCost, StepCost, float]], built: str
                       ) -> dict[str, Any]:
    """The overhead against SAME_BUILD_SOLVER: its median round, or why not."""
    if not same:
        return {"value": math.nan, "note": built}
    _, m, value = median_round(same)
    return {"value": value, "newtonian": m.to_json(),
            "rounds": [{"granular": a.seconds_per_step, "newtonian": b.seconds_per_step,
                        "ratio": r} for a, b, r in same]}


def summary(result: dict[str, Any]) -> dict[str, Any]:
    """The three numbers of the last line and how each is known."""
    def get(part: str) -> tuple[float, str | None]:
        d = result.get(part) or {}
        v = d.get("value")
        return (math.nan if v is None else float(v)), d.get("kind")

    o, _ = get("overhead")
    s, s_kind = get("speedup")
    p, p_kind = get("parallel")
    w, w_kind = get("steadymode")
    return {"overhead_ratio": o, "speedup_to_steady": s, "speedup_kind": s_kind,
            "parallel_speedup_2": p, "parallel_kind": p_kind,
            "steady_mode_speedup_fine": w, "steady_mode_kind": w_kind}


# --------------------------------------------------------------------------- #
# The table
# --------------------------------------------------------------------------- #

_KIND_NOTE = {
    "measured": "measured",
    "projected_budget": "PROJECTED: the baseline ran out of its wall-time budget; its "
                        "time to steady = wall per simulated second x the projection time",
    "lower_bound_diverged": "LOWER BOUND: the baseline diverged (never reaches the steady "
                            "state); projected from its wall per simulated second",
    "lower_bound_wrong_profile": "LOWER BOUND: the baseline met the steady criterion with a "
                                 "profile more than 1% off (not the steady state); projected "
                                 "from its wall per simulated second",
    "projected": "PROJECTED from wall per simulated second",
    "none": "not measured",
}


def _note_and_value(lines: list[str], name: str, part: dict[str, Any]) -> None:
    """A part's closing lines of the table: its note, then "name = value [kind]"."""
    if part.get("note"):
        lines.append(f"   {part['note']}")
    lines.append(f"   {name} = {_f(part.get('value'))}   [{_kind_note(part.get('kind'))}]")


def _kind_note(kind: str | None) -> str:
    if not kind:
        return "not measured"
    quick = kind.startswith("quick_")
    base = _KIND_NOTE.get(kind.removeprefix("quick_"), kind)
    return ("QUICK (to t = quick end time, not to steady): " if quick else "") + base


def _f(x: Any, fmt: str = ".3g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, (int, float)):
        return format(x, fmt)
    return str(x)


def steady_cost_per_cell(cpu: float | None, iterations: int | None,
                         cells: int | None) -> float:
    """CPU microseconds per cell and iteration of a steady-mode run (nan
    without a count)."""
    if not cpu or not iterations or not cells:
        return math.nan
    return 1e6 * cpu / (iterations * cells)


def format_table(result: dict[str, Any]) -> str:
    """The human-readable table of a benchmark result (as in benchmark.json)."""
    lines: list[str] = []
    m = result.get("machine", {})
    lines.append(f"granularFoam benchmark, {result.get('mesh')} mesh"
                 + (" (--quick: not valid measurements)" if result.get("quick") else ""))
    load = m.get("load_average")
    lines.append(f"machine: {m.get('cpus')} CPUs, {m.get('cpu_model')}, "
                 f"load average at start {_f(load[0] if load else None, '.2f')}")
    runs = result.get("runs", {})

    o = result.get("overhead")
    lines.append("")
    lines.append("1. overhead per time step (CPU s/step from ExecutionTime)")
    if o and "granular" in o:
        lines.append(f"   state t = {_f(o['state_time'], 'g')} s, dt = {_f(o['dt'], 'g')} s, "
                     f"{o['outer_correctors']} outer correctors, steps "
                     f"{o['skip'] + 1}-{o['steps']}, {o['cells']} cells")
        for key, name in (("granular", SOLVER),
                          ("newtonian", f"{NEWTONIAN_SOLVER} (nu = {_f(o['nu_mean'], '.4g')} m2/s)")):
            c = o[key]
            its = ", ".join(f"{k} {v:.1f}" for k, v in c["iterations"].items())
            lines.append(f"   {name:<34} {_f(c['seconds_per_step'], '.4g'):>9} s/step"
                         f"   linear iterations/step: {its or '-'}"
                         + (f"   ({c['error']})" if c.get("error") else ""))
    elif o:
        lines.append(f"   not measured: {o.get('note')}")
    else:
        lines.append("   skipped")
    if o and o.get("rounds"):
        lines.append("   rounds (granular / pimpleFoam s/step = ratio): " + ", ".join(
            f"{_f(r['granular'], '.4g')} / {_f(r['newtonian'], '.4g')} = "
            f"{_f(r['ratio'], '.3g')}" for r in o["rounds"]) + "; the median round above")
    lines.append(f"   overhead_ratio = {_f((o or {}).get('value'))}")
    sb = (o or {}).get("same_build")
    if sb and sb.get("rounds"):
        lines.append(f"   against {SAME_BUILD_SOLVER} (pimpleFoam built with the project's "
                     "rules), rounds: " + ", ".join(
                         f"{_f(r['ratio'], '.3g')}" for r in sb["rounds"])
                     + f"; median {_f(sb.get('value'))}")
    elif sb:
        lines.append(f"   against {SAME_BUILD_SOLVER}: not measured ({sb.get('note')})")
    ins = (o or {}).get("instructions")
    if ins and ins.get("per_step"):
        a, b = ins["steps"]
        lines.append(f"   instructions per step (callgrind, steps {a + 1}-{b}): " + ", ".join(
            f"{name} {v / 1e6:.1f} M" for name, v in ins["per_step"].items())
            + "; " + SOLVER + " over " + ", ".join(
            f"{name} {_f(r, '.4g')}" for name, r in ins["ratios"].items())
            + "".join(f"; {name}: {why}" for name, why in ins.get("errors", {}).items()))
    elif ins:
        lines.append(f"   instructions per step: not counted ({ins.get('note') or ins.get('errors')})")

    lines.append("")
    lines.append("2. time to steady, 1 rank (solver wall time)")
    head = (f"   {'method':<9} {'dt [s]':>8} {'status':<9} {'t reached':>10} "
            f"{'steady t':>9} {'wall [s]':>9}")
    sp = result.get("speedup")
    if sp:
        lines.append(head)
        for key, name in ((f"{result.get('mesh')}/default-np1", "default"),
                          (f"{result.get('mesh')}/startupdt-np1", "small dt"),
                          (f"{result.get('mesh')}/baseline-np1", "baseline")):
            r = runs.get(key)
            if r:
                lines.append(f"   {name:<9} {_f(r.get('dt'), '.3g'):>8} {r['status']:<9} "
                             f"{_f(r.get('time_reached'), 'g'):>10} "
                             f"{_f(r.get('steady_time'), 'g'):>9} {_f(r['wall'], '.1f'):>9}"
                             + (f"   {r['reason']}" if r.get("reason") else ""))
        if sp.get("baseline_wall_to_target") is not None:
            measured = (sp.get("kind") or "").removeprefix("quick_") == "measured"
            lines.append(f"   baseline wall to t = "
                         f"{_f(sp.get('projection_time', sp.get('target_time')), 'g')} s: "
                         f"{_f(sp.get('baseline_wall_to_target'), '.1f')} s"
                         + ("" if measured else " (projected)"))
        small = sp.get("small_step") or {}
        if small.get("speedup") is not None:
            lines.append(f"   the default against every step at the start-up dt "
                         f"{_f(small.get('dt'), 'g')} s: {_f(small['speedup'], '.3g')} times "
                         f"faster, steady profiles differ by "
                         f"{100 * (small.get('profile_difference') or math.nan):.3f}%")
        if sp.get("profile_difference") is not None:
            ok = "within" if sp.get("same_profile") else "NOT within"
            lines.append(f"   steady profiles differ by {100 * sp['profile_difference']:.3f}% "
                         f"({ok} {100 * PROFILE_TOLERANCE:g}%)")
        _note_and_value(lines, "speedup_to_steady", sp)
    else:
        lines.append("   skipped")

    lines.append("")
    lines.append(f"3. parallel, default method (solver wall time)")
    pa = result.get("parallel")
    if pa:
        for ranks, key in ((1, "wall_1"), (PARALLEL_RANKS, "wall_2")):
            r = runs.get(f"{result.get('mesh')}/default-np{ranks}", {})
            lines.append(f"   {ranks} rank{'s' if ranks > 1 else ' '} {r.get('status', '-'):<9} "
                         f"steady t {_f(r.get('steady_time'), 'g'):>8}  "
                         f"wall {_f(pa.get(key), '.1f'):>8} s")
        if len(pa.get("rounds") or []) > 1:
            lines.append("   rounds (1 rank / 2 ranks wall = ratio): " + ", ".join(
                f"{_f(r['wall_1'], '.1f')} / {_f(r['wall_2'], '.1f')} = {_f(r['value'], '.3g')}"
                for r in pa["rounds"]) + "; the median round above")
        if pa.get("profile_difference") is not None:
            lines.append(f"   profiles 2 ranks vs 1 differ by {100 * pa['profile_difference']:.2g}%")
        _note_and_value(lines, "parallel_speedup_2", pa)
    else:
        lines.append("   skipped")

    lines.append("")
    lines.append("4. cost scaling (per step: a short run from rest; to steady: default method, 1 rank)")
    sc = result.get("scaling")
    if sc:
        lines.append(f"   {'mesh':<9} {'cells':>7} {'s/step':>9} {'us/cell/step':>13} "
                     f"{'us/cell/iter':>13} {'steady t [s]':>12} {'wall to steady [s]':>19} "
                     f"{'peak RSS [MB]':>14}")
        for row in sc:
            st = row.get("steady") or {}
            wall = st.get("wall")
            wall_s = ("-" if not st else _f(wall, ".1f") if st.get("status") == "steady"
                      else f"{st.get('status')} at t={_f(st.get('time_reached'), 'g')}")
            lines.append(f"   {row['mesh']:<9} {_f(row['cells'], 'd'):>7} "
                         f"{_f(row['seconds_per_step'], '.4g'):>9} "
                         f"{_f(row['microseconds_per_cell_step'], '.3g'):>13} "
                         f"{_f(row.get('microseconds_per_cell_iteration'), '.3g'):>13} "
                         f"{_f(st.get('steady_time'), 'g'):>12} {wall_s:>19} "
                         f"{_f(row.get('peak_rss_mb'), '.0f'):>14}")
    else:
        lines.append("   skipped")

    lines.append("")
    lines.append("5. steady mode (Allrun -steady) against the tutorial's method, from rest "
                 "to the same criterion, 1 rank")
    sm = result.get("steadymode")
    if sm:
        lines.append(f"   {'mesh':<9} {'tutorial wall [s]':>17} {'cpu [s]':>8} "
                     f"{'steady mode wall [s]':>20} {'cpu [s]':>8} {'iterations':>10} "
                     f"{'us/cell/iter':>13} {'speedup':>8} {'profiles differ':>15} "
                     f"{'peak RSS [MB] tutorial/steady':>30}")
        for mesh, row in sm.get("meshes", {}).items():
            t, st = row["tutorial"], row["steady"]
            d = row.get("profile_difference")
            rss = (f"{_f(t.get('peak_rss_mb'), '.0f')} / "
                   f"{_f(st.get('peak_rss_mb'), '.0f')}")
            lines.append(f"   {mesh:<9} {_f(t['wall'], '.1f'):>17} {_f(t['cpu'], '.1f'):>8} "
                         f"{_f(st['wall'], '.1f'):>20} {_f(st['cpu'], '.1f'):>8} "
                         f"{_f(st.get('iterations'), 'g'):>10} "
                         f"{_f(st.get('microseconds_per_cell_iteration'), '.3g'):>13} "
                         f"{_f(row['value'], '.3g'):>8} "
                         f"{('-' if d is None else f'{d:.2e}'):>15} {rss:>30}")
        _note_and_value(lines, "steady_mode_speedup_fine", sm)
    else:
        lines.append("   skipped")
    return "\n".join(lines)


# --------------------------------------------------------------------------- #
# Command line
# --------------------------------------------------------------------------- #

def _parts(text: str) -> set[str]:
    names = {p.strip() for p in text.split(",") if p.strip()}
    bad = names - set(PARTS)
    if bad:
        raise argparse.ArgumentTypeError(f"unknown part {sorted(bad)[0]!r} "
                                         f"(choose from {', '.join(PARTS)})")
    return names


def _budget(text: str) -> float | None:
    v = float(text)
    return None if v <= 0 else v


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="scripts/benchmark",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=__doc__.split("\n\n", 1)[0] + "\n\n" + __doc__.split("\n\n", 1)[1],
        epilog="The last line is 'overhead_ratio X speedup_to_steady Y "
               "parallel_speedup_2 Z steady_mode_speedup_fine W'; nan marks a number not measured (a part "
               "skipped, or the default method did not reach a steady state).  "
               "docs/performance.md explains each number.")
    p.add_argument("--mesh", choices=MESHES, default="standard",
                   help="mesh of parts 1-3 (default: %(default)s)")
    p.add_argument("--workdir", type=Path, default=Path("results") / "benchmark",
                   help="where the cases and benchmark.json go (default: %(default)s)")
    p.add_argument("--quick", action="store_true",
                   help="a smoke run: every run 'to steady' ends at t = --quick-time, "
                        "6 steps per short run, scaling on coarse and --mesh only")
    p.add_argument("--quick-time", type=float, default=None,
                   help="simulated end time [s] of the --quick runs (default: "
                        f"{QUICK_STEPS} steps of the tutorial's start-up dt)")
    p.add_argument("--skip", type=_parts, action="append", default=[],
                   metavar="PART[,PART]",
                   help=f"parts not to run ({', '.join(PARTS)}); repeatable")
    p.add_argument("--no-fine-steady", action="store_true",
                   help="scaling: do not run the fine mesh to steady (its per-step "
                        "cost is still measured)")
    p.add_argument("--steady-mode-mesh", choices=MESHES, default=STEADY_MODE_MESH,
                   help="steadymode: the mesh of W, the steady mode against the "
                        "tutorial's method (default: %(default)s; also run on --mesh)")
    p.add_argument("--steps", type=int, default=None,
                   help="steps of each per-step run (default: 30; --quick 6)")
    p.add_argument("--skip-steps", type=int, default=None,
                   help="first steps left out of the per-step cost (default: 5; --quick 2)")
    p.add_argument("--overhead-rounds", type=int, default=None,
                   help="overhead: rounds of the two solvers, alternating; the ratio "
                        f"is the median round's (default: {OVERHEAD_ROUNDS}; --quick 1)")
    p.add_argument("--parallel-rounds", type=int, default=None,
                   help="parallel: rounds of runs to steady on 1 and on 2 ranks, "
                        "alternating; the speedup is the median round's (default: "
                        f"{PARALLEL_ROUNDS}; --quick 1)")
    p.add_argument("--baseline-budget", type=_budget, default="600", metavar="SECONDS",
                   help="wall-time budget of the baseline run; 0: none (default: %(default)s)")
    p.add_argument("--steady-budget", type=_budget, default="0", metavar="SECONDS",
                   help="wall-time budget of each default-method run to steady; 0: none "
                        "(default)")
    p.add_argument("--baseline-dt", type=float, default=None, metavar="SECONDS",
                   help="the baseline's fixed dt (default: Courant number 0.5 at the "
                        "default run's last state)")
    p.add_argument("--instructions", action="store_true",
                   help="overhead: also count each solver's instructions per step "
                        "under valgrind's callgrind (steps --skip-steps+1 to --steps; "
                        "about 10 minutes on standard; the count does not depend on "
                        "the machine's load)")
    p.add_argument("--interval", type=float, default=30.0,
                   help="seconds between progress lines when not on a terminal "
                        "(default: %(default)s)")
    return p


def settings_from_args(args: argparse.Namespace) -> Settings:
    skip = frozenset().union(*args.skip) if args.skip else frozenset()
    steps = args.steps or (6 if args.quick else 30)
    skip_steps = args.skip_steps if args.skip_steps is not None else (2 if args.quick else 5)
    if skip_steps < 1 or steps <= skip_steps:
        raise ValueError(f"need 1 <= --skip-steps < --steps, got {skip_steps} and {steps}")
    if args.overhead_rounds is not None and args.overhead_rounds < 1:
        raise ValueError(f"--overhead-rounds must be >= 1, got {args.overhead_rounds}")
    rounds = args.overhead_rounds if args.overhead_rounds is not None else (
        1 if args.quick else OVERHEAD_ROUNDS)
    if args.parallel_rounds is not None and args.parallel_rounds < 1:
        raise ValueError(f"--parallel-rounds must be >= 1, got {args.parallel_rounds}")
    parallel_rounds = args.parallel_rounds if args.parallel_rounds is not None else (
        1 if args.quick else PARALLEL_ROUNDS)
    return Settings(mesh=args.mesh, workdir=args.workdir, quick=args.quick, skip=skip,
                    steps=steps, skip_steps=skip_steps, overhead_rounds=rounds,
                    parallel_rounds=parallel_rounds,
                    baseline_budget=args.baseline_budget,
                    steady_budget=args.steady_budget, baseline_dt=args.baseline_dt,
                    fine_steady=not args.no_fine_steady, interval=args.interval,
                    steady_mode_mesh=args.steady_mode_mesh,
                    quick_time=args.quick_time, instructions=args.instructions)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        settings = settings_from_args(args)
    except ValueError as e:
        parser.error(str(e))
    if "WM_PROJECT_DIR" not in os.environ:
        print("benchmark: source etc/bashrc first (scripts/benchmark does)", file=sys.stderr)
        return 2
    bench = Benchmark(settings)
    result = bench.run()
    print()
    print(format_table(json.loads(json.dumps(_clean(result), default=_json_default))))
    print(f"(written {settings.workdir / RESULT_FILE})")
    s = result["summary"]
    print(last_line(s["overhead_ratio"], s["speedup_to_steady"], s["parallel_speedup_2"],
                    s["steady_mode_speedup_fine"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
