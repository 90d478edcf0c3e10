# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Run variants of the silo tutorial: set up, run its Allrun, resume, show progress.

Shared by granularfoam-verify and granularfoam-study.  A :class:`Variant` is
the tutorial with caseParameters, transportProperties and controlDict
overrides; :func:`run_variant` runs it in ``workdir/<name>`` with the
tutorial's own ``./Allrun -mesh M -np N`` (mesh, then one solver run from
the latest write, rest at first, to the steady state; its log is
``log.granularPimpleFoam.run``); :func:`run_variants` runs several at once
with a progress line.

State of a case folder, and what a (re)run does with it:

- finished: ``log.granularPimpleFoam`` exists (Allrun copies the solver's
  log to it as its last step, after the run and the reconstruction
  succeeded): kept as it is;
- half-finished (killed or failed after the mesh): resumed from its last
  complete write.  Incomplete time folders are set aside
  (:func:`granularfoam.runs.last_complete_time`) and the interrupted run's
  log is renamed ``log.granularPimpleFoam.run.<k>`` (kept), so that Allrun
  runs the solver again from ``latestTime``;
- stopped before the solver started (while meshing): set up again.

A case folder records its variant in ``variant.json``; a folder set up for
other settings is an error, not reused.  While a case runs, its
``sweep.lock`` is locked (flock) by the runner and by Allrun and its
children, which inherit it: a second runner waits for the first (also for a
solver left running by a runner that was killed with SIGKILL) instead of
running two solvers in one case.
"""

from __future__ import annotations

import argparse
import fcntl
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from fnmatch import fnmatch
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence, TextIO

from foamlib import FoamFile

from . import checks
from .case import (GENERATED, case_resolution, copy_template, read_case_parameters,
                   template_dir, write_case_parameters, write_control, write_top_inflow)
from .geometry import SiloGeometry
from .foam import STEADY_CHECK, case_env, duration
from .run import LogMonitor, Progress
from .runs import last_complete_time

SOLVER = "granularPimpleFoam"
#: Allrun's solver runs, in order, by the suffix of their log (one run: the
#: time step of the start-up is set by the controlDict's timeStep function object)
STAGES = ("run",)
FINAL_LOG = f"log.{SOLVER}"
SPEC_FILE = "variant.json"
LOCK_FILE = "sweep.lock"


@dataclass(frozen=True)
class Variant:
    """One run of the silo tutorial.

    name: its folder; mesh: preset (coarse, standard, fine); parameters:
    caseParameters overrides ({name: value}, names of
    :data:`granularfoam.case.PARAMETERS`); transport: transportProperties
    overrides ({keyword: value}, nested keys with '/'); control: controlDict
    entries (endTime, writeInterval, ...); boundary: patch conditions of
    the initial fields ({field: {patch: entries}}, into 0.orig/<field>);
    steady: run with ``./Allrun -steady`` (the steady mode) instead of the
    transient.
    """

    name: str
    mesh: str = "coarse"
    parameters: dict[str, Any] = field(default_factory=dict)
    transport: dict[str, float] = field(default_factory=dict)
    control: dict[str, Any] = field(default_factory=dict)
    boundary: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    steady: bool = False

    def spec(self) -> dict[str, Any]:
        """What the case folder records (variant.json): the variant and the
        tutorial it was set up from (:func:`template_fingerprint`); no
        boundary entry when there are no boundary overrides (as recorded
        before they existed)."""
        spec = json.loads(json.dumps(asdict(self)))
        for key in ("boundary", "steady"):
            if not spec[key]:
                del spec[key]
        return {**spec, "template": template_fingerprint()}


def template_fingerprint(template: str | Path | None = None) -> str:
    """sha256 of the silo tutorial's case files, those a set-up copies (not
    its README, not what a run of it in place generates): a case set up from
    another version of the tutorial is another case."""
    template = Path(template) if template is not None else template_dir()
    h = hashlib.sha256()
    for path in sorted(p for p in template.rglob("*") if p.is_file()):
        rel = path.relative_to(template)
        top = rel.parts[0]
        if (top.startswith("README") or any(fnmatch(top, g) for g in GENERATED)
                or rel.parts[:2] == ("constant", "polyMesh") or "__pycache__" in rel.parts):
            continue
        h.update(rel.as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def write_atomic(path: str | Path, text: str | bytes) -> Path:
    """Write a file through a temporary file in the same folder and a rename.

    A reader (or a run killed half-way) sees the old file or the new one,
    never a part of it.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}.{threading.get_ident()}")
    data = text.encode() if isinstance(text, str) else text
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def set_transport(case: str | Path, values: Mapping[str, float]) -> None:
    """Set transportProperties entries ({keyword: value}, nested keys with '/'),
    keeping an entry's dimensions."""
    with FoamFile(Path(case) / "constant" / "transportProperties") as tp:
        for key, value in values.items():
            *path, last = key.split("/")
            d = tp
            for k in path:
                d = d[k]
            old = d[last]
            dims = getattr(old, "dimensions", None)
            d[last] = type(old)(value, dims) if dims is not None else value


def set_boundary(case: str | Path, values: Mapping[str, Mapping[str, Mapping[str, Any]]]
                 ) -> None:
    """Replace patch conditions of 0.orig/<field> ({field: {patch: entries}});
    a patch matched only by a regular expression such as "(binWall|hopperWall)"
    gets its own entry, which OpenFOAM prefers to the expression."""
    for name, patches in values.items():
        with FoamFile(Path(case) / "0.orig" / name) as f:
            for patch, entries in patches.items():
                f["boundaryField"][patch] = dict(entries)


def prepare_case(v: Variant, case: Path) -> Path:
    """A fresh case folder: the tutorial (without its generated files), the
    overrides written (the top's plug inflow follows vout), variant.json."""
    if case.exists():
        shutil.rmtree(case)
    copy_template(template_dir(), case)
    params = (write_case_parameters(case, v.parameters) if v.parameters
              else read_case_parameters(case))
    # the top's plug inflow carries the outlet's flux (default geometry)
    write_top_inflow(case, SiloGeometry(), float(params["vout"]))
    if v.transport:
        set_transport(case, v.transport)
    if v.control:
        write_control(case, v.control)
    if v.boundary:
        set_boundary(case, v.boundary)
    write_atomic(case / SPEC_FILE, json.dumps(v.spec(), indent=2) + "\n")
    return case


def is_finished(case: str | Path) -> bool:
    """Allrun ran to its end: the solver succeeded (log.granularPimpleFoam)."""
    return (Path(case) / FINAL_LOG).is_file()


def _log_ended(log: Path) -> bool:
    """The solver log ends with OpenFOAM's 'End' (the solver finished)."""
    if not log.is_file():
        return False
    with open(log, "rb") as f:
        f.seek(0, 2)
        f.seek(max(0, f.tell() - 4096))
        lines = f.read().decode(errors="replace").split("\n")
    return any(line.strip() == "End" for line in lines[-12:])


def case_state(case: str | Path) -> str:
    """'new' (no folder), 'finished', 'partial' (the solver has started) or
    'unstarted' (set up, maybe meshed, but no solver log)."""
    case = Path(case)
    if not case.is_dir():
        return "new"
    if is_finished(case):
        return "finished"
    if any((case / f"{FINAL_LOG}.{s}").is_file() for s in STAGES):
        return "partial"
    return "unstarted"


def _keep_log(log: Path) -> Path:
    k = 1
    while (target := log.with_name(f"{log.name}.{k}")).exists():
        k += 1
    log.rename(target)
    return target


def resume_case(case: str | Path) -> str:
    """Make a half-finished case ready for Allrun to continue it; say what was done.

    Sets the incomplete time folders aside (the restart is from the last
    complete write) and renames the log of the interrupted run, so that
    Allrun runs the solver again.
    """
    case = Path(case)
    done = []
    last = last_complete_time(case, set_aside=True)
    done.append(f"restart from t = {last}")
    for stage in STAGES:
        log = case / f"{FINAL_LOG}.{stage}"
        if log.is_file() and not _log_ended(log):
            done.append(f"{log.name} kept as {_keep_log(log).name}")
            break
    return "; ".join(done)


def before_allrun(case: str | Path, mesh: str | None = None) -> str | None:
    """What a tutorial's Allrun does with a case that has run before (it
    calls this first, through ``python -m granularfoam.sweep --before-allrun``):
    a finished case is refused (ValueError: OpenFOAM's runApplication would
    skip every step of it and exit 0); a half-finished one is resumed from
    its last complete write (:func:`resume_case`; the message says from
    where); a new one is left as it is (None).  Refused too: a case
    interrupted in a later stage than the solver run (a log other than the
    run's), one whose solver run ended but whose Allrun failed after
    it (reconstructPar): the Allrun would skip their steps again; and a
    half-finished one given a ``mesh`` (the Allrun's -mesh) other than the
    one it was meshed at, which a resume would ignore."""
    case = Path(case).resolve()
    if is_finished(case):
        raise ValueError(f"{case} has run to its end before ({FINAL_LOG}): ./Allclean "
                         "it first to run it again from the start (its results are kept "
                         "until then)")
    if case_state(case) != "partial":
        return None
    kept = re.compile(rf"^{re.escape(FINAL_LOG)}\.(?:{'|'.join(STAGES)})(?:\.\d+)?$")
    other = sorted(p.name for p in case.glob(f"{FINAL_LOG}.*")
                   if not kept.match(p.name) and not p.name.endswith(".peakRSS"))
    if other:
        raise ValueError(f"{case} was interrupted after its solver run ({', '.join(other)}): "
                         "./Allclean it first to run it again from the start")
    ended = [f"{FINAL_LOG}.{s}" for s in STAGES if _log_ended(case / f"{FINAL_LOG}.{s}")]
    if ended:
        # the solver finished, a later step (reconstructPar) did not: the
        # Allrun would skip them all again
        raise ValueError(f"{case}: its solver run ended ({ended[0]}) but the Allrun "
                         "failed after it (see its other logs): ./Allclean it first to "
                         "run it again from the start")
    meshed = case_resolution(case)
    if mesh is not None and meshed is not None and mesh != meshed:
        raise ValueError(f"{case} was interrupted on its {meshed} mesh (geometry.json), "
                         f"which a resume keeps: -mesh {mesh} would be ignored.  Run "
                         f"./Allrun without -mesh to resume it, or ./Allclean it first "
                         f"to run it on the {mesh} mesh")
    return f"resuming {case} ({resume_case(case)}); its mesh is kept"


@dataclass(frozen=True)
class CaseProgress:
    """Where a running case is: its stage ('mesh', 'run', 'finished'), the
    simulated time [s] and the end time [s], the
    last steady check (the relative change of sigma_n), wall time [s]."""

    name: str
    stage: str
    time: float | None = None
    end_time: float | None = None
    steady_change: float | None = None
    wall_time: float = 0.0

    def line(self) -> str:
        if self.stage in ("mesh", "finished"):
            return f"{self.name} ({self.stage})"
        t = "-" if self.time is None else f"{self.time:.5g}"
        text = f"{self.name} ({self.stage}, t = {t}"
        text += " s"
        if self.steady_change is not None:
            text += f", change {100 * self.steady_change:.3g}%"
        return text + ")"


class _StageMonitor(LogMonitor):
    """LogMonitor that also keeps the last steady check of granularSteadyState."""

    steady_change: float | None = None

    def feed(self, text: str) -> Progress:
        for m in STEADY_CHECK.finditer(self._partial + text):
            self.steady_change = float(m.group(1))
        return super().feed(text)


class _CaseWatcher:
    """Follows a running Allrun through its stage logs."""

    def __init__(self, name: str, case: Path) -> None:
        self.name, self.case = name, case
        self.monitors: dict[str, _StageMonitor] = {}
        self.t0 = time.monotonic()

    def _end_time(self) -> float | None:
        try:
            return float(FoamFile(self.case / "system" / "controlDict")["endTime"])
        except (KeyError, OSError, ValueError, TypeError):
            return None

    def update(self) -> CaseProgress:
        wall = time.monotonic() - self.t0
        stage = next((s for s in reversed(STAGES)
                      if (self.case / f"{FINAL_LOG}.{s}").is_file()), None)
        if stage is None:
            return CaseProgress(self.name, "mesh", wall_time=wall)
        mon = self.monitors.get(stage)
        log = self.case / f"{FINAL_LOG}.{stage}"
        if mon is None or (mon._pos and log.stat().st_size < mon._pos):
            mon = _StageMonitor(log, Progress(start_time=0.0,
                                              end_time=self._end_time() or 0.0))
            self.monitors[stage] = mon
        p = mon.update(wall)
        return CaseProgress(self.name, stage, p.time, p.end_time or None,
                            mon.steady_change, wall)


class CaseLock:
    """An exclusive flock on ``case/sweep.lock``, handed down to Allrun."""

    def __init__(self, case: Path) -> None:
        case.mkdir(parents=True, exist_ok=True)
        self.path = case / LOCK_FILE
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)

    def acquire(self, name: str, say: Callable[[str], None]) -> None:
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(self.fd, 200, 0).decode(errors="replace").strip()
            say(f"{name}: still being run by another process ({holder or 'unknown'});"
                " waiting for it to end")
            fcntl.flock(self.fd, fcntl.LOCK_EX)

    def note(self, text: str) -> None:
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, text.encode(), 0)

    def release(self) -> None:
        os.close(self.fd)


def _check_spec(v: Variant, case: Path) -> None:
    spec = case / SPEC_FILE
    if spec.is_file():
        old, new = json.loads(spec.read_text()), v.spec()
        if "template" not in old:             # recorded before the fingerprint was
            new.pop("template")
        if old != new:
            what = ("another version of the tutorial" if
                    {**old, "template": None} == {**new, "template": None}
                    else "other settings")
            raise ValueError(
                f"{case} was set up for {what} ({json.dumps(old)}), not "
                f"{json.dumps(new)}: use another work folder or remove it")


def run_variant(v: Variant, workdir: str | Path, np_ranks: int = 1,
                progress: Callable[[CaseProgress], None] | None = None,
                say: Callable[[str], None] | None = None,
                poll: float = 2.0) -> Path:
    """Set up and run one variant in workdir/<name>: skip it if finished,
    resume it if half-finished.  progress gets a :class:`CaseProgress` every
    ``poll`` s; say gets one-line messages (default: print).  Raises
    RuntimeError if Allrun fails (the case keeps its logs)."""
    say = say or (lambda text: print(text, flush=True))
    case = Path(workdir) / v.name
    case.mkdir(parents=True, exist_ok=True)
    lock = CaseLock(case)
    try:
        lock.acquire(v.name, say)
        state = case_state(case)
        if state != "unstarted" or (case / SPEC_FILE).is_file():
            _check_spec(v, case)
        if state == "finished":
            say(f"  {v.name}: finished before, kept")
            return case
        if state == "partial" and (case / SPEC_FILE).is_file():
            say(f"  {v.name}: resuming ({resume_case(case)})")
        else:                                 # new, or stopped while meshing
            for p in case.iterdir():
                if p.name != LOCK_FILE:
                    shutil.rmtree(p) if p.is_dir() else p.unlink()
            _prepare_in_place(v, case)
        say(f"  {v.name}: running ({v.mesh} mesh)")
        t0 = time.time()
        watcher = _CaseWatcher(v.name, case)
        cmd = ["./Allrun", "-mesh", v.mesh, "-np", str(np_ranks)] + (
            ["-steady"] if v.steady else [])
        with open(case / "log.Allrun", "a") as log:
            log.write(f"# {time.strftime('%Y-%m-%d %H:%M:%S')}: {' '.join(cmd)}\n")
            log.flush()
            proc = subprocess.Popen(cmd,
                                    cwd=case, stdout=log, stderr=subprocess.STDOUT,
                                    pass_fds=(lock.fd,), env=case_env(case))
            lock.note(f"pid {proc.pid}, Allrun in {case}\n")
            while True:
                try:
                    proc.wait(timeout=poll)
                    break
                except subprocess.TimeoutExpired:
                    if progress:
                        progress(watcher.update())
        if proc.returncode < 0:                 # killed by a signal (Ctrl-C, kill)
            raise CaseInterrupted(f"{v.name}: interrupted (signal {-proc.returncode}); "
                                  "the same command resumes it")
        if proc.returncode != 0 or not is_finished(case):
            raise RuntimeError(f"{v.name}: ./Allrun failed (exit {proc.returncode}); "
                               f"see {case}/log.*")
        steady = checks.steady_time(case)
        say(f"  {v.name}: " + (f"steady at t = {steady} s" if steady is not None
                               else "ended without the steady state")
            + f", {time.time() - t0:.0f} s wall")
        if progress:
            progress(CaseProgress(v.name, "finished"))
        return case
    finally:
        lock.release()


def _prepare_in_place(v: Variant, case: Path) -> None:
    """prepare_case into a folder that holds only the lock file."""
    tmp = case.with_name(f".{case.name}.setup")
    prepare_case(v, tmp)
    for p in tmp.iterdir():
        p.rename(case / p.name)
    tmp.rmdir()


class SweepProgress:
    """The sweep's progress line: cases done/total and each running case."""

    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None,
                 interval: float = 30.0, prefix: str = "") -> None:
        self.total, self.done = total, done
        self.stream = sys.stdout if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval, self.prefix = interval, prefix
        self.running: dict[str, CaseProgress] = {}
        self.failed = 0
        self._lock = threading.Lock()
        self._last = -float("inf")
        self.t0 = time.monotonic()

    def line(self) -> str:
        parts = [f"{self.prefix}{self.done}/{self.total} cases done"]
        if self.failed:
            parts[0] += f", {self.failed} failed"
        parts[0] += f", {duration(time.monotonic() - self.t0)}"
        if self.running:
            parts.append("running: " + ", ".join(p.line() for p in self.running.values()))
        return "; ".join(parts)

    def update(self, p: CaseProgress) -> None:
        with self._lock:
            if p.stage == "finished":
                self.running.pop(p.name, None)
            else:
                self.running[p.name] = p
            self._show()

    def finish(self, name: str, ok: bool = True) -> None:
        with self._lock:
            self.running.pop(name, None)
            self.done += ok
            self.failed += not ok
            self._show(force=True)

    def say(self, text: str) -> None:
        with self._lock:
            if self.tty:
                self.stream.write("\r\033[K")
            self.stream.write(text + "\n")
            if self.tty:
                self._show()

    def _show(self, force: bool = False) -> None:
        now = time.monotonic()
        if self.tty:
            self.stream.write("\r\033[K" + self.line())
        elif force or now - self._last >= self.interval:
            self._last = now
            self.stream.write(self.line() + "\n")
        self.stream.flush()


class CaseInterrupted(RuntimeError):
    """A case's Allrun killed by a signal (Ctrl-C, kill): its finished writes
    are kept, and running the sweep or study again resumes it."""


def run_variants(variants: Sequence[Variant], workdir: str | Path, jobs: int = 2,
                 np_ranks: int = 1, interval: float = 30.0,
                 stream: TextIO | None = None) -> dict[str, Path | BaseException]:
    """Run variants, ``jobs`` at a time, with a progress line (see
    :class:`SweepProgress`).  Returns {name: case folder, or the exception
    of a variant that failed}; one failure does not stop the others."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    done = sum(case_state(workdir / v.name) == "finished" for v in variants)
    show = SweepProgress(len(variants), 0, stream=stream, interval=interval)
    results: dict[str, Path | BaseException] = {}

    def one(v: Variant) -> None:
        try:
            results[v.name] = run_variant(v, workdir, np_ranks, show.update, show.say)
            show.finish(v.name, True)
        except CaseInterrupted as e:          # not a failure: resumable
            results[v.name] = e
            show.say(f"  {e}")
            show.finish(v.name, False)
        except Exception as e:                # reported, the others go on
            results[v.name] = e
            show.say(f"  {v.name}: FAILED: {e}")
            show.finish(v.name, False)

    show.say(f"{len(variants)} cases in {workdir} ({done} finished before), "
             f"{jobs} at a time")
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        list(pool.map(one, variants))
    if show.tty:
        show.stream.write("\n")
    return {v.name: results[v.name] for v in variants}


def main(argv: Sequence[str] | None = None) -> int:
    """python -m granularfoam.sweep --before-allrun CASE (what :func:`before_allrun` does)."""
    p = argparse.ArgumentParser(prog="python -m granularfoam.sweep",
                                description="Prepare a tutorial case for its Allrun: refuse "
                                            "a finished case, resume a half-finished one "
                                            "from its last complete write.")
    p.add_argument("--before-allrun", type=Path, metavar="CASE", required=True)
    p.add_argument("--mesh", default=None,
                   help="the Allrun's -mesh, if given: a half-finished case meshed "
                        "at another resolution is refused")
    args = p.parse_args(argv)
    try:
        what = before_allrun(args.before_allrun, args.mesh)
    except ValueError as e:
        print(f"Allrun: {e}", file=sys.stderr)
        return 1
    if what:
        print(f"Allrun: {what}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
