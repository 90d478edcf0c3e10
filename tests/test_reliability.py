# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Reliability: bad input stops before the first time step with an
error naming the keyword and the file and a non-zero exit; a non-finite field
stops the run without writing that time; a run stopped at a write time, or
killed with SIGKILL, restarts with ``startFrom latestTime`` and ends as the
uninterrupted run.  docs/reliability.md has the table of what the user sees.

Zero and negative model parameters are tested in
test_solver.py::test_non_positive_parameter_is_fatal, a negative slip length in
test_navier_slip.py, bad function-object patches (simpleFoam) in
test_wall_stress.py, a missing cellZone (scalarTransportFoam) in
test_zone_average.py, impossible silo geometries in test_py_mesh.py and theta
above thetaMax in test_solver.py::test_theta_runaway_stops_the_run.
"""

from __future__ import annotations

import gzip
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile, FoamFile

from conftest import copy_case, foam, mpirun
from granularfoam.geometry import MeshResolution
from granularfoam.runs import END_DIVIDER, last_complete_time, main as runs_main

PARAMETERS = [
    ("rho", ()), ("dp", ()), ("mu", ()), ("kPrime", ()),
    ("eta0", ("exponentialCoeffs",)),
    ("thetaStar", ("exponentialCoeffs",)),
    ("nuMax", ("exponentialCoeffs",)),
]
FIELDS = ("U", "p_rgh", "p", "theta", "phi", "nu", "gammaDot")


# --- helpers ----------------------------------------------------------------

def _shear(tmp_path: Path, **control) -> Path:
    """tests/cases/shear1d, meshed, with controlDict entries changed."""
    case = copy_case("shear1d", tmp_path)
    foam("blockMesh", case)
    if control:
        with FoamFile(case / "system" / "controlDict") as cd:
            for key, value in control.items():
                cd[key] = value
    return case


def _stops_before_first_step(proc: subprocess.CompletedProcess, *phrases: str) -> str:
    """Non-zero exit, a FOAM FATAL error containing ``phrases``, no time step."""
    out = proc.stdout
    assert proc.returncode != 0, out[-2000:]
    assert "FOAM FATAL" in out, out[-2000:]
    assert not re.search(r"^Time = ", out, re.M), "a time step was run"
    for phrase in phrases:
        assert phrase in out, f"{phrase!r} not in:\n{out[-2000:]}"
    return out


def _replace(path: Path, pattern: str, repl: str) -> None:
    text = path.read_text()
    new, n = re.subn(pattern, repl, text, flags=re.M)
    assert n == 1, (pattern, path)
    path.write_text(new)


def _times(case: Path) -> list[str]:
    return sorted((d.name for d in case.iterdir() if d.is_dir() and
                   re.fullmatch(r"[0-9.eE+-]+", d.name)), key=float)


def _fields(time_dir: Path) -> dict[str, np.ndarray]:
    return {name: np.asarray(FoamFieldFile(time_dir / name).internal_field, dtype=float)
            for name in FIELDS}


def _assert_same_fields(a: Path, b: Path, rtol: float = 1e-10) -> float:
    """The fields of two time directories agree to ``rtol`` (relative to the
    field's largest magnitude); return the worst difference."""
    fa, fb = _fields(a), _fields(b)
    worst = 0.0
    for name in FIELDS:
        scale = max(np.abs(fa[name]).max(), 1e-300)
        diff = float(np.abs(fa[name] - fb[name]).max() / scale)
        assert diff <= rtol, f"{name}: relative difference {diff:.3e}"
        worst = max(worst, diff)
    return worst


# --- bad model parameters ------------------------------------------------------

@pytest.mark.parametrize("keyword,dictpath", PARAMETERS)
def test_missing_parameter_is_fatal(tmp_path, keyword, dictpath):
    case = _shear(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        d = tp
        for k in dictpath:
            d = d[k]
        del d[keyword]
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "FOAM FATAL IO ERROR", f"Missing keyword {keyword} ",
                             "constant/transportProperties")


@pytest.mark.parametrize("keyword,dictpath", PARAMETERS)
def test_non_numeric_parameter_is_fatal(tmp_path, keyword, dictpath):
    case = _shear(tmp_path)
    _replace(case / "constant" / "transportProperties",
             rf"^(\s*{keyword}\s+\[[^\]]*\]\s*)\S+;", r"\1large;")
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "FOAM FATAL IO ERROR",
                             f"Keyword {keyword} must be a number > 0",
                             "word 'large'", "constant/transportProperties")


def test_parameter_with_wrong_dimensions_is_fatal(tmp_path):
    case = _shear(tmp_path)
    _replace(case / "constant" / "transportProperties",
             r"^rho\s+\[1 -3 0", "rho [0 -3 0")
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "Keyword rho must be a number > 0",
                             "do not match the expected dimensions",
                             "constant/transportProperties")


def test_parameter_overflowing_a_double_traps_in_the_parser(tmp_path):
    """1e999 is not a double: OpenFOAM's parser traps (SIGFPE) while reading
    the dictionary, before the first step (a limitation: no keyword named)."""
    case = _shear(tmp_path)
    _replace(case / "constant" / "transportProperties",
             r"^(rho\s+\[[^\]]*\]\s*)\S+;", r"\g<1>1e999;")
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "Foam::readDouble" in proc.stdout and "IOdictionary" in proc.stdout
    assert not re.search(r"^Time = ", proc.stdout, re.M)


@pytest.mark.parametrize("entry, message", [
    (None, "No PatchFunction1 dictionary entry: slipLength"),
    ("abc", "Unknown PatchFunction1 type abc for slipLength"),
])
def test_slip_length_missing_or_not_a_number_is_fatal(tmp_path, entry, message):
    case = copy_case("bc_channel", tmp_path)
    _replace(case / "0" / "U", r"^\s*slipLength\s+0.05;\n",
             "" if entry is None else f"        slipLength {entry};\n")
    foam("blockMesh", case)
    proc = foam("simpleFoam", case, check=False)
    _stops_before_first_step(proc, "FOAM FATAL IO ERROR", message,
                             "0/U.boundaryField.walls")


def test_slip_length_turning_negative_stops_the_run(tmp_path):
    """A slip length given as a table that goes negative at t = 6 stops there."""
    case = copy_case("bc_channel", tmp_path)
    _replace(case / "0" / "U", r"slipLength\s+0.05;",
             "slipLength table ((0 0.05) (10 -0.05));")
    foam("blockMesh", case)
    proc = foam("simpleFoam", case, check=False)
    assert proc.returncode != 0
    assert re.search(r"slipLength must be >= 0 \[m\]; found -\S+ at time 6 on patch "
                     r"walls of field U", proc.stdout), proc.stdout[-2000:]


# --- bad theta ---------------------------------------------------------------------

def test_missing_theta_is_fatal(tmp_path):
    case = _shear(tmp_path)
    (case / "0" / "theta").unlink()
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "cannot find file", "0/theta")


def test_theta_nan_in_an_ascii_file_is_a_parse_error(tmp_path):
    case = _shear(tmp_path)
    _replace(case / "0" / "theta", r"^internalField.*$", "internalField   uniform nan;")
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "Wrong token type - expected scalar value",
                             "word 'nan'", "0/theta.internalField")


@pytest.mark.parametrize("where, value", [("cell", 0.0), ("cell", -0.2), ("wall", -0.1)])
def test_initial_theta_not_positive_is_fatal(tmp_path, where, value):
    case = _shear(tmp_path)
    theta = FoamFieldFile(case / "0" / "theta")
    if where == "cell":
        values = np.full(40, 0.5)
        values[7] = value
        theta.internal_field = values
        place = "in cell 7 at"
    else:
        theta.boundary_field["bottom"]["value"] = value
        place = "on face 0 of patch bottom"
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, f"Field theta must be > 0 everywhere, but is {value:g} "
                             f"{place}", "in the initial field, file", "0/theta")


# --- the function object and the zone-average condition in a solver run -------------

@pytest.mark.parametrize("patches, message", [
    (["left", "sideWall"], "patches: sideWall matches no patch or patch group"),
    (["left", "top"], "patch top (selected by top) is of type patch, not a wall patch"),
])
def test_wall_stress_bad_patch_stops_the_solver(tmp_path, patches, message):
    case = copy_case("ws_gpf_column", tmp_path)
    foam("blockMesh", case)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions"]["wallStress"]["patches"] = patches
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "FOAM FATAL IO ERROR", message,
                             "system/controlDict.functions.wallStress")


def test_zone_average_missing_cell_zone_stops_the_solver(tmp_path):
    case = _shear(tmp_path)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["libs"] = ['"libgranularBoundaryConditions.so"']
    theta = FoamFieldFile(case / "0" / "theta")
    theta.boundary_field["top"] = {"type": "zoneAverage", "cellZone": "bin"}
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "FOAM FATAL IO ERROR",
                             "cellZone bin not found for patch top of field theta",
                             "Available cellZones", "0/theta")


# --- the mesh tool -----------------------------------------------------------------

@pytest.mark.parametrize("args, message", [
    (["--outlet-diameter", "0.4"], "must be smaller than the bin diameter"),
    (["--bin-diameter", "-0.4"], "bin_diameter must be positive"),
    (["--hopper-half-angle", "90"], "hopper_half_angle must be in (0, 90) deg"),
    (["--hopper-half-angle", "10", "--outlet-diameter", "0.5"],
     "must be positive and smaller than the bin diameter"),
    (["--hopper-half-angle", "10", "--hopper-height", "1"],
     "argument --hopper-height: not allowed with argument --hopper-half-angle"),
    (["--hopper-height", "0"], "hopper_height must be positive"),
    (["--wedge-angle", "12"], "wedge_angle must be in (0, 10] deg"),
    (["--bin-height", "abc"], "argument --bin-height: invalid float value: 'abc'"),
    (["--dp", "-0.003"], "--dp must be a positive number"),
    (["--dp", "nan"], "--dp must be a positive number"),
])
def test_mesh_tool_bad_input_is_an_error_not_a_traceback(tmp_path, args, message):
    proc = subprocess.run(["granularfoam-mesh", str(tmp_path / "silo"), *args],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=60)
    assert proc.returncode == 2, proc.stdout
    assert message in proc.stdout
    assert "Traceback" not in proc.stdout
    assert not (tmp_path / "silo").exists()


@pytest.mark.parametrize("kwargs, name", [
    (dict(n_radial=0, n_bin=10, n_hopper=10), "n_radial"),
    (dict(n_radial=10, n_bin=2.5, n_hopper=10), "n_bin"),
    (dict(n_radial=10, n_bin=10, n_hopper=10, wall_grading=float("nan")), "wall_grading"),
])
def test_bad_mesh_resolution_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        MeshResolution(**kwargs)


# --- non-finite fields at run time ---------------------------------------------------

def _blow_up_case(tmp_path: Path, solve_theta: bool = False,
                  one_pressure_solve: bool = True) -> Path:
    """shear1d whose moving wall speed becomes infinite at t = 1.5 (x^2000):
    writes at 0.5 and 1 are good, the step to 1.5 turns U into NaN.  With one
    pressure solve per step the NaN residual is not read back by the solver's
    performance dictionary (which stops with a parse error otherwise)."""
    case = _shear(tmp_path, endTime=5, writeInterval=0.5)
    _replace(case / "0" / "U", r"^\s*top\s.*$",
             "    top { type uniformFixedValue; value uniform (0.5 0 0);\n"
             "          uniformValue polynomial (((0.5 0 0) (0 0 0)) ((1 0 0) (2000 0 0))); }")
    if one_pressure_solve:
        with FoamFile(case / "system" / "fvSolution") as fv:
            fv["PIMPLE"]["nCorrectors"] = 1
            fv["PIMPLE"]["nNonOrthogonalCorrectors"] = 0
    if not solve_theta:
        with FoamFile(case / "constant" / "transportProperties") as tp:
            tp["solveTheta"] = False
    return case


def _last_good_write_intact(case: Path, t_bad: str = "1.5", t_good: str = "1") -> None:
    assert t_bad not in _times(case)
    assert _times(case)[-1] == t_good
    for name in ("U", "p_rgh", "p", "theta"):
        assert np.all(np.isfinite(np.asarray(
            FoamFieldFile(case / t_good / name).internal_field, dtype=float)))
    assert last_complete_time(case) == t_good


@pytest.mark.parametrize("solve_theta, message", [
    (False, "Field U.x is not finite (nan) in cell"),
    (True, "is not finite (nan) in cell"),    # the theta equation's own check may come first
])
def test_non_finite_field_stops_before_writing(tmp_path, monkeypatch, solve_theta, message):
    monkeypatch.setenv("FOAM_SIGFPE", "false")     # let the NaN through
    case = _blow_up_case(tmp_path, solve_theta)
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert message in proc.stdout, proc.stdout[-2000:]
    assert "at time 1.5" in proc.stdout
    if not solve_theta:
        assert "This time is not written" in proc.stdout
    _last_good_write_intact(case)


def test_nan_residual_read_back_stops_before_writing(tmp_path, monkeypatch):
    """FOAM_SIGFPE=false with several pressure solves per step: OpenFOAM stops
    reading back the NaN residual of the first one (its message, not ours)."""
    monkeypatch.setenv("FOAM_SIGFPE", "false")
    case = _blow_up_case(tmp_path, one_pressure_solve=False)
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "word 'nan'" in proc.stdout and "data.solverPerformance.p_rgh" in proc.stdout
    _last_good_write_intact(case)


def test_non_finite_field_with_fpe_trapping(tmp_path, monkeypatch):
    """The default (FOAM_SIGFPE on): the overflow traps with SIGFPE at once."""
    monkeypatch.delenv("FOAM_SIGFPE", raising=False)
    case = _blow_up_case(tmp_path)
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "sigFpe" in proc.stdout
    _last_good_write_intact(case)


def test_non_finite_field_in_parallel_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("FOAM_SIGFPE", "false")
    case = _blow_up_case(tmp_path)
    foam("decomposePar", case)
    proc = mpirun(2, "granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "Field U.x is not finite (nan)" in proc.stdout
    for proc_dir in ("processor0", "processor1"):
        assert _times(case / proc_dir)[-1] == "1"
    assert last_complete_time(case) == "1"


def test_non_finite_initial_field_is_fatal(tmp_path):
    """A binary field file can hold a NaN: a restart from it stops before the
    first step."""
    case = _shear(tmp_path, endTime=0.5, writeInterval=0.5, writeFormat="binary")
    foam("granularPimpleFoam", case)
    path = case / "0.5" / "U"
    data = path.read_bytes()
    marker = b"internalField   nonuniform List<vector> \n40\n("
    start = data.index(marker) + len(marker)
    U = np.frombuffer(data[start:start + 40 * 24], dtype="<f8").reshape(40, 3).copy()
    assert np.abs(U[:, 0]).max() > 0.1
    U[5, 1] = np.nan
    path.write_bytes(data[:start] + U.tobytes() + data[start + U.nbytes:])
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
        cd["endTime"] = 1
    proc = foam("granularPimpleFoam", case, check=False)
    _stops_before_first_step(proc, "Field U.y is not finite (nan) in cell 5",
                             "at time 0.5", "in the fields read at the start")


# --- restarts ----------------------------------------------------------------------

@pytest.mark.parametrize("fmt", ["ascii", "binary"])
def test_restart_at_write_time_matches_uninterrupted(tmp_path, fmt):
    """Stopped at t = 10, restarted with startFrom latestTime to t = 20: the
    fields at 20 equal those of an uninterrupted run to 1e-10 (in fact to the
    bit with writePrecision 17 or binary)."""
    control = dict(writeInterval=10, writeFormat=fmt, writePrecision=17)
    full = _shear(tmp_path / "full", endTime=20, **control)
    foam("granularPimpleFoam", full)
    split = _shear(tmp_path / "split", endTime=10, **control)
    foam("granularPimpleFoam", split)
    with FoamFile(split / "system" / "controlDict") as cd:
        cd["endTime"] = 20
        cd["startFrom"] = "latestTime"
    foam("granularPimpleFoam", split, log="log.restart")
    assert "Starting time loop" in (split / "log.restart").read_text()
    assert _times(split) == ["0", "10", "20"]
    assert last_complete_time(split) == "20"
    worst = _assert_same_fields(full / "20", split / "20")
    print(f"{fmt}: worst relative difference {worst:.1e}")


def _kill_after_writes(case: Path, n_writes: int) -> None:
    """Start granularPimpleFoam, SIGKILL it once ``n_writes`` times are on disk."""
    with open(case / "log.killed", "w") as log:
        proc = subprocess.Popen(["granularPimpleFoam"], cwd=case, stdout=log,
                                stderr=subprocess.STDOUT)
        try:
            deadline = time.monotonic() + 120
            while len(_times(case)) < 1 + n_writes:
                assert proc.poll() is None, "the run ended before it was killed"
                assert time.monotonic() < deadline
                time.sleep(0.01)
            assert proc.poll() is None, "the run ended before it was killed"
            os.kill(proc.pid, signal.SIGKILL)
        finally:
            if proc.poll() is None:
                proc.kill()
            proc.wait()
    assert proc.returncode == -signal.SIGKILL


def test_sigkill_restart_matches_uninterrupted(tmp_path):
    """Killed with SIGKILL mid-run (writes every 10 steps, possibly mid-write),
    the incomplete times set aside, restarted from the last complete write:
    the end is the uninterrupted run's to 1e-10."""
    control = dict(endTime=800, writeInterval=5, writePrecision=17)
    full = _shear(tmp_path / "full", **control)
    foam("granularPimpleFoam", full)
    killed = _shear(tmp_path / "killed", **control)
    _kill_after_writes(killed, 5)
    last = last_complete_time(killed, set_aside=True)
    assert last is not None and 0 < float(last) < 800
    assert _times(killed)[-1] == last
    with FoamFile(killed / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
    foam("granularPimpleFoam", killed, log="log.restart")
    assert re.search(rf"^Time = {float(last) + 0.5:g}$",
                     (killed / "log.restart").read_text(), re.M)
    worst = _assert_same_fields(full / "800", killed / "800")
    aside = sorted(d.name for d in killed.glob("*.incomplete"))
    print(f"killed after t = {last}, set aside {aside}; "
          f"worst relative difference {worst:.1e}")


DAMAGE = {
    "missing field": lambda d: (d / "theta").unlink(),
    "truncated field": lambda d: (d / "U").write_bytes((d / "U").read_bytes()[:300]),
    "missing uniform/time": lambda d: (d / "uniform" / "time").unlink(),
    "truncated uniform/time": lambda d: (d / "uniform" / "time").write_text("FoamFile\n{"),
    "only uniform/time": lambda d: [p.unlink() for p in d.iterdir() if p.is_file()],
    "empty": lambda d: shutil.rmtree(d) or d.mkdir(),
}


@pytest.mark.parametrize("damage", DAMAGE)
def test_incomplete_time_is_set_aside_and_restart_is_exact(tmp_path, damage):
    """A write cut short (as SIGKILL during a write leaves it) is found, set
    aside (renamed 20.incomplete, OpenFOAM ignores it), and the restart from
    the write before it gives the original fields back."""
    case = _shear(tmp_path, endTime=20, writeInterval=5, writePrecision=17)
    foam("granularPimpleFoam", case)
    assert last_complete_time(case) == "20"
    shutil.copytree(case / "20", tmp_path / "reference")
    DAMAGE[damage](case / "20")
    assert last_complete_time(case) == "15"
    assert runs_main([str(case), "--set-aside"]) == 0
    assert _times(case) == ["0", "5", "10", "15"]
    assert (case / "20.incomplete").is_dir()
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
    foam("granularPimpleFoam", case, log="log.restart")
    _assert_same_fields(tmp_path / "reference", case / "20", rtol=0)


def _fake_write(d: Path, fields=("U", "p_rgh", "p", "theta", "phi"), gz=False) -> None:
    body = b"FoamFile\n{\n    format ascii;\n}\n\ninternalField uniform 0;\n\n\n" \
        + END_DIVIDER + b"\n"
    (d / "uniform").mkdir(parents=True)
    (d / "uniform" / "time").write_bytes(body)
    for name in fields:
        if gz:
            with gzip.open(d / f"{name}.gz", "wb") as f:
                f.write(body)
        else:
            (d / name).write_bytes(body)


def test_last_complete_time_decomposed_and_compressed(tmp_path):
    """processor* folders: a time counts only if complete on every rank;
    .gz files are read to their end."""
    for rank in (0, 1):
        root = tmp_path / f"processor{rank}"
        (root / "0").mkdir(parents=True)
        for t in ("0.5", "1", "1.5"):
            _fake_write(root / t, gz=True)
    assert last_complete_time(tmp_path) == "1.5"
    # rank 1's last write cut short in the middle of a compressed file
    f = tmp_path / "processor1" / "1.5" / "theta.gz"
    f.write_bytes(f.read_bytes()[:-12])
    assert last_complete_time(tmp_path) == "1"
    assert last_complete_time(tmp_path, set_aside=True) == "1"
    for rank in (0, 1):
        assert _times(tmp_path / f"processor{rank}") == ["0", "0.5", "1"]
        assert (tmp_path / f"processor{rank}" / "1.5.incomplete").is_dir()
    # the latest write must hold the fields of the one before it (nu here)
    for rank in (0, 1):
        _fake_write(tmp_path / f"processor{rank}" / "2",
                    fields=("U", "p_rgh", "p", "theta", "phi", "nu"))
    _fake_write(tmp_path / "processor1" / "2.5")
    _fake_write(tmp_path / "processor0" / "2.5",
                fields=("U", "p_rgh", "p", "theta", "phi", "nu"))
    assert last_complete_time(tmp_path) == "2"
    # ... but an earlier write is not judged by a later one
    _fake_write(tmp_path / "processor1" / "3",
                fields=("U", "p_rgh", "p", "theta", "phi"))
    _fake_write(tmp_path / "processor0" / "3",
                fields=("U", "p_rgh", "p", "theta", "phi", "nu"))
    assert last_complete_time(tmp_path) == "3"


def test_last_complete_time_without_any_write(tmp_path):
    (tmp_path / "0").mkdir()
    (tmp_path / "constant").mkdir()
    assert last_complete_time(tmp_path) == "0"
    (tmp_path / "0.5").mkdir()
    assert last_complete_time(tmp_path, set_aside=True) == "0"
    assert (tmp_path / "0.5.incomplete").is_dir()
    assert last_complete_time(tmp_path / "constant") is None
