# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The granularSteadyState runTimeCondition (of OpenFOAM's runTimeControl)
on a column at rest whose top pressure approaches a value geometrically, so
that its wall stress settles at a known rate (granularPimpleFoam, 2-D, about
1 s a run): the extrapolated change still to come, the force balance from
OpenFOAM's forces function objects, negative wall stresses, the end time
reached without the steady state, and bad settings named with keyword and
file."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFile

from conftest import copy_case, foam, logged_force_balances, mpirun

pytestmark = pytest.mark.skipif(shutil.which("granularPimpleFoam") is None,
                                reason="granularPimpleFoam not built (./Allwmake)")

CONDITION = ("functions", "steadyState", "conditions", "steady")


def _column(case_dir: Path, name: str, ratio: float = 0.8, top: float = 10.0,
            end_time: float = 120, **condition) -> Path:
    """The column at rest with its top p_rgh approaching ``top``
    geometrically, top (1 - ratio^t), so that the wall stress changes by a
    factor ``ratio`` less each second; forces on all four patches
    (forcesWalls, forcesTop), the steady condition checked every 1 s from
    t = 1 s with the settings ``condition``; 1 s steps to ``end_time``."""
    case = copy_case("ws_gpf_column", case_dir / name)
    foam("blockMesh", case)
    table = " ".join(f"({t} {top * (1 - ratio**t):.15g})" for t in range(0, 121))
    p_rgh = case / "0" / "p_rgh"
    text = p_rgh.read_text()
    fixed = "top             { type fixedValue; value uniform 0; }"
    assert fixed in text
    p_rgh.write_text(text.replace(fixed, "top { type uniformFixedValue; "
                                  f"uniformValue table ({table}); value uniform 0; }}"))
    forces = {"type": "forces", "libs": ["libforces.so"], "patches": ["left", "right",
              "bottom"], "rho": "rhoInf", "rhoInf": 1, "CofR": [0, 0, 0], "log": False}
    settings = {"type": "granularSteadyState", "wallStress": "wallStress",
                "forces": ["forcesWalls", "forcesTop"], "tolerance": 1e-3,
                "interval": 1, "after": 1, **condition}
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["deltaT"] = 1
        cd["endTime"] = end_time
        cd["writeInterval"] = 1000
        ws = dict(cd["functions"]["wallStress"].as_dict())
        del cd["functions"]
        cd["functions"] = {
            "forcesWalls": forces,
            "forcesTop": {**forces, "patches": ["top"]},
            "wallStress": ws,
            "steadyState": {"type": "runTimeControl",
                            "libs": ["libutilityFunctionObjects.so",
                                     "libgranularFunctionObjects.so"],
                            "conditions": {"steady": settings}},
        }
    return case


def _run(case: Path, check: bool = True) -> str:
    return foam("granularPimpleFoam", case, check=check).stdout


def _check_lines(out: str) -> str:
    """The lines of the steady checks in a solver log."""
    return "\n".join(line for line in out.splitlines() if " steady check: " in line)


def _checks_and_end(out: str) -> tuple[list[float], float]:
    """The logged change of every steady check, and the time the run ended
    by the criterion (asserted)."""
    checks = [float(m) for m in re.findall(r"steady check: sigma_n changed by (\S+)", out)]
    end = re.search(r"steady state reached at t = (\S+);", out)
    assert end, out[-2000:]
    return checks, float(end.group(1))


def test_extrapolate_waits_for_the_change_still_to_come(case_dir):
    """With changes decaying by 0.8 per interval, the change still to come is
    4 times the last one.  The plain criterion ends the run at the first
    change below the tolerance; with extrapolate it waits until the
    extrapolated remainder c r/(1 - r), recomputed here from the logged
    changes, is below it too: 6-7 intervals later.  Both end at a written
    time, with the exit status 0."""
    tol = 1e-3
    plain, t_plain = _checks_and_end(_run(_column(case_dir, "plain")))
    out = _run(_column(case_dir, "extrapolated", extrapolate=True))
    extra, t_extra = _checks_and_end(out)
    # reference at t = 1, checks at t = 2, 3, ...: the k-th (from 0) at t = k + 2
    assert plain == pytest.approx(extra[:len(plain)], rel=1e-9)
    c = np.array(extra)
    r = c[1:] / c[:-1]
    assert np.all((r > 0.7) & (r < 0.81)), r           # geometric, as built
    first_plain = int(np.argmax(c < tol))
    remaining = c[1:] * r / (1 - r)
    first_extra = 1 + int(np.argmax((c[1:] < tol) & (remaining < tol)))
    assert t_plain == first_plain + 2
    assert t_extra == first_extra + 2
    assert 5 <= first_extra - first_plain <= 8
    assert (case_dir / "extrapolated" / "ws_gpf_column" / f"{t_extra:g}" / "U").is_file()


def test_a_balanced_column_passes_the_force_balance(case_dir):
    """The column's forces (OpenFOAM's forces objects) carry its weight
    exactly: with forceBalance the run ends where it ends without it, every
    check logs b = 0 and no negative stress."""
    _, t_plain = _checks_and_end(_run(_column(case_dir, "plain")))
    out = _run(_column(case_dir, "balanced", forceBalance=1e-3))
    _, t_checked = _checks_and_end(out)
    assert t_checked == t_plain
    b = np.array(logged_force_balances(out))
    assert len(b) == t_plain - 1                          # checks at t = 2 .. t_plain
    assert np.all(np.abs(b) < 1e-10), b
    smallest = [float(m) for m in re.findall(r"smallest sigma_n (\S+) of the largest", out)]
    assert len(smallest) == len(b) and min(smallest) > 0


def test_unbalanced_forces_never_pass_and_fail_at_the_end_time(case_dir):
    """Forces from p_rgh instead of p (the modified pressure, uniform at
    rest: its forces on top and bottom cancel): the wall stress settles just
    the same, but nothing carries the weight, b = -1.  No check passes; the
    run reaches endTime and stops with an error (exit status not 0) naming
    the last check; with failAtEnd no it ends normally, still not steady."""
    tol = 1e-3
    case = _column(case_dir, "p_rgh", forceBalance=1e-3, end_time=40)
    with FoamFile(case / "system" / "controlDict") as cd:
        for name in ("forcesWalls", "forcesTop", "wallStress"):
            cd["functions"][name]["p"] = "p_rgh"
    proc = foam("granularPimpleFoam", case, check=False)
    out = proc.stdout
    assert proc.returncode != 0
    assert "steady state reached" not in out
    checks = _check_lines(out)
    b = np.array(logged_force_balances(checks))
    assert len(b) == 39                                   # every check to t = 40 s
    np.testing.assert_allclose(b, -1, atol=1e-10)
    changes = [float(m) for m in re.findall(r"sigma_n changed by (\S+)", checks)]
    assert min(changes) < tol                             # it did settle
    assert checks.count("(force balance above forceBalance 0.001: not steady)") == \
        sum(c < tol for c in changes)
    fatal = out[out.index("FOAM FATAL IO ERROR"):]
    assert "the run ended at t = 40 without the steady state (last check: " \
        "sigma_n changed by" in fatal
    assert "failAtEnd no" in fatal
    assert "Raise endTime in system/controlDict" in fatal
    assert "system/controlDict.functions.steadyState.conditions.steady" in fatal

    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions", "steadyState", "conditions", "steady", "failAtEnd"] = False
    out = _run(case)
    assert "steady state reached" not in out
    assert "the run ended at t = 40 without the steady state" in out


def test_end_before_the_first_check_says_when_the_checks_begin(case_dir):
    """endTime before ``after`` (a run shorter than the outlet's ramp): no
    check is ever made.  The error says when the checks begin and that the
    run has to go on, not only how to silence it."""
    case = _column(case_dir, "short", end_time=5, after=8)
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    fatal = proc.stdout[proc.stdout.index("FOAM FATAL IO ERROR"):]
    assert "the run ended at t = 5 without the steady state (no check: the " \
        "checks begin at t = 8 (after) and come every 1 (interval))" in fatal
    assert "Raise endTime in system/controlDict" in fatal
    assert "startFrom latestTime" in fatal


def test_negative_wall_stress_never_passes(case_dir):
    """The top pressure approaching -20 m2/s2 (g H = 9.81 m2/s2): the wall
    normal stress settles, negative on every wall, and the forces still
    balance.  Not steady with the default negativeStressTolerance (1e-3):
    once it has converged in every other respect the state is written and
    the run stops with an error naming the keyword, the face and the file
    (with failAtEnd no: it ends there, not steady, exit status 0), instead
    of iterating to the end time.  With a tolerance above the stress ratio
    the same run ends steady."""
    case = _column(case_dir, "pulled", top=-20.0, end_time=60, forceBalance=1e-3)
    proc = foam("granularPimpleFoam", case, check=False)
    out = proc.stdout
    assert proc.returncode != 0 and "steady state reached" not in out
    smallest = [float(m) for m in re.findall(r"smallest sigma_n (\S+) of the largest", out)]
    assert smallest and max(smallest) < -0.1
    assert "(sigma_n below -negativeStressTolerance 0.001 of the largest: " \
        "not steady)" in out
    assert np.all(np.abs(logged_force_balances(out)) < 1e-9)
    fatal = out[out.index("FOAM FATAL IO ERROR"):]
    m = re.search(r"converged at t = (\S+) to a state with the wall in tension, "
                  r"sigma_n = (\S+) \((\S+) of the largest \|sigma_n\|\) at \(", fatal)
    assert m, fatal[:1500]
    t_stop = float(m.group(1))
    assert t_stop < 60 and float(m.group(3)) == pytest.approx(smallest[-1], rel=1e-6)
    assert "below -negativeStressTolerance 0.001" in fatal
    assert "system/controlDict.functions.steadyState.conditions.steady" in fatal
    assert (case / m.group(1) / "U").is_file()            # written for inspection

    out = _run(_column(case_dir, "pulled-allowed-to-end", top=-20.0, end_time=60,
                       forceBalance=1e-3, failAtEnd=False))
    assert "steady state reached" not in out
    assert f"converged at t = {m.group(1)} with the wall in tension at (" in out

    _, t_end = _checks_and_end(_run(_column(case_dir, "allowed", top=-20.0,
                                            forceBalance=1e-3,
                                            negativeStressTolerance=10)))
    assert t_end < 60


def _refused_before_the_first_step(case: Path, message: str) -> None:
    """The solver stops with a FatalIOError holding message, naming the
    condition's dictionary, before its first time step."""
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "FOAM FATAL IO ERROR" in proc.stdout and message in proc.stdout, \
        proc.stdout[-1500:]
    assert "system/controlDict.functions.steadyState.conditions.steady" in proc.stdout
    assert "Time = 1\n" not in proc.stdout


@pytest.mark.parametrize("change, message", [
    ({"tolerance": -1}, "tolerance -1: must be > 0"),
    ({"interval": 0}, "interval 0: must be > 0 [s]"),
    ({"forceBalance": -0.01}, "forceBalance -0.01: must be >= 0"),
    ({"negativeStressTolerance": -1}, "negativeStressTolerance -1: must be >= 0"),
    ({"wallStress": "nothing"}, "wallStress: no function object nothing"),
    ({"wallStress": "forcesTop"},
     "wallStress: function object forcesTop is of type forces, not granularWallStress"),
    ({"forceBalance": 0.01, "forces": ["forcesWalls"]},
     "forces: the function objects 1(forcesWalls) take patch top 0 times"),
    ({"forceBalance": 0.01, "forces": ["forcesWalls", "forcesTop", "forcesWalls"]},
     "take patch left 2 times"),
    ({"extrapolte": True}, "Unknown keyword extrapolte (did you mean extrapolate?)"),
])
def test_bad_settings_name_the_keyword_and_the_file(case_dir, change, message):
    _refused_before_the_first_step(_column(case_dir, "bad", **change), message)


def test_function_objects_read_must_come_first(case_dir):
    """The condition reads the results of this time step: a forces or
    granularWallStress object listed after the runTimeControl is an error."""
    case = _column(case_dir, "order", forceBalance=0.01)
    with FoamFile(case / "system" / "controlDict") as cd:
        top = cd["functions"]["forcesTop"].as_dict()
        del cd["functions", "forcesTop"]
        cd["functions", "forcesTop"] = top
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "forces: function object forcesTop comes after steadyState" in proc.stdout


def test_force_balance_needs_rho_inf_forces(case_dir):
    case = _column(case_dir, "rho", forceBalance=0.01)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions"]["forcesTop"]["rhoInf"] = 1000
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "forces: function object forcesTop has rhoInf 1000, the others 1" in proc.stdout


def _force_rows(case: Path, name: str) -> np.ndarray:
    """The rows (time, total force x y z, ...) of a forces object's force.dat."""
    (path,) = (case / "postProcessing" / name).glob("*/force.dat")
    rows = [[float(v) for v in re.sub(r"[()]", " ", line).split()]
            for line in path.read_text().splitlines() if line.strip() and line[0] != "#"]
    return np.array(rows)


def test_forces_with_execute_control_none_run_at_the_checks(case_dir):
    """forcesTop with executeControl none: the condition executes it at each
    check, so that its force is that of the check's time step (the top
    pressure, and so the top force, changes at every step) and force.dat has
    a line per check (and none between: its writeControl is writeTime).
    The run ends where the one with forcesTop executed every time step
    ends, with the same balances."""
    on_check = _column(case_dir, "onCheck", forceBalance=1e-3, interval=3, after=2)
    out_check = _run(on_check)
    _, t_check_ref = _checks_and_end(out_check)
    ref = _force_rows(on_check, "forcesTop")          # a line per time step
    with FoamFile(on_check / "system" / "controlDict") as cd:
        cd["functions", "forcesTop", "executeControl"] = "none"
        # (its write, by default every time step, executes it too)
        cd["functions", "forcesTop", "writeControl"] = "writeTime"
    shutil.rmtree(on_check / "postProcessing")
    out = _run(on_check)
    _, t_check = _checks_and_end(out)
    assert t_check == t_check_ref
    assert logged_force_balances(out) == logged_force_balances(out_check)
    top = _force_rows(on_check, "forcesTop")
    checks = [float(m) for m in re.findall(r"^Time = (\S+)$(?:(?!^Time = ).)*? steady check: ",
                                           out, flags=re.S | re.M)]
    # one line per check, at its time (the stock forces object writes the
    # last time twice, at the write and at the end of the run)
    assert len(checks) >= 3
    np.testing.assert_allclose(np.unique(top[:, 0]), checks)
    at = {row[0]: row for row in ref}
    for row in top:
        np.testing.assert_allclose(row[1:4], at[row[0]][1:4], rtol=1e-12, atol=1e-12)
    assert abs(top[0, 3] - top[-1, 3]) > 1e-3 * abs(top[-1, 3])   # it did change


@pytest.mark.parametrize("name, control, message", [
    ("forcesTop", {"executeControl": "writeTime"},
     "forces: function object forcesTop has executeControl writeTime (executeInterval 1)"),
    ("forcesWalls", {"executeInterval": 5},
     "forces: function object forcesWalls has executeControl timeStep (executeInterval 5)"),
    ("wallStress", {"executeControl": "none"},
     "wallStress: function object wallStress has executeControl none"),
])
def test_function_objects_not_executed_every_step_are_refused(case_dir, name, control,
                                                              message):
    """A forces or granularWallStress object executed less often than every
    time step would give the checks stale results: refused before the first
    step, naming the object and the file."""
    case = _column(case_dir, "stale", forceBalance=0.01)
    with FoamFile(case / "system" / "controlDict") as cd:
        for key, value in control.items():
            cd["functions", name, key] = value
    _refused_before_the_first_step(case, message)


def test_forces_patch_matching_no_patch_is_named(case_dir):
    """A misspelt patch in a forces object's patches would leave that patch
    out of the balance; the error names the name and the forces object's
    dictionary (it said only that a patch was taken 0 times)."""
    case = _column(case_dir, "typo", forceBalance=0.01)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions", "forcesWalls", "patches"] = ["left", "rigth", "bottom"]
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "patches: rigth matches no boundary patch of the mesh" in proc.stdout, \
        proc.stdout[-1500:]
    assert "system/controlDict.functions.forcesWalls" in proc.stdout


def test_a_restart_continues_the_checks_of_the_write(case_dir):
    """Stopped at a write (t = 10) and restarted with startFrom latestTime,
    the run checks on the same times against the same reference as the
    uninterrupted run (the reference is kept with the write, in
    uniform/functionObjects/functionObjectProperties) and ends at the same
    time; without that state the checks start again one interval after the
    restart, on other times."""
    def column(name: str, end_time: float) -> Path:
        case = _column(case_dir, name, end_time=end_time, interval=3)
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["writeInterval"] = 10
        return case

    full = _run(column("full", 120))
    checks_full, end_full = _checks_and_end(full)
    times_full = [float(t) for t in re.findall(r"^Time = (\S+)\n(?:(?!^Time =).*\n)*?"
                                               r".*steady check:", full, re.M)]
    for name, keep in (("restarted", True), ("lost", False)):
        case = column(name, 10)
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["functions"]["steadyState"]["conditions"]["steady"]["failAtEnd"] = False
        _run(case)
        state = case / "10" / "uniform" / "functionObjects" / "functionObjectProperties"
        assert "refTime" in state.read_text()
        if not keep:
            state.unlink()
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["startFrom"] = "latestTime"
            cd["endTime"] = 120
            cd["functions"]["steadyState"]["conditions"]["steady"]["failAtEnd"] = True
        out = _run(case)
        checks, end = _checks_and_end(out)
        if keep:
            assert "the reference of t = 10 from the write; the next check at t = 13" in out
            assert end == end_full
            after = [c for c, t in zip(checks_full, times_full) if t > 10]
            assert checks == pytest.approx(after, rel=1e-9)
        else:
            assert "from the write" not in out
            assert end != end_full


def test_a_parallel_restart_continues_the_checks_of_its_write(case_dir):
    """On 2 ranks, stopped at t = 10 and restarted: every rank's reference
    comes back (the properties file is read as the master's, so it holds
    all ranks' references), and the run ends where the serial uninterrupted
    one does."""
    def column(name: str, end_time: float) -> Path:
        case = _column(case_dir, name, end_time=end_time, interval=3)
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["writeInterval"] = 10
        return case

    _, end_full = _checks_and_end(_run(column("full", 120)))
    case = column("parallel", 10)
    (case / "system" / "decomposeParDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
        "numberOfSubdomains 2;\nmethod simple;\n"
        "coeffs { n (2 1 1); }\nsimpleCoeffs { n (2 1 1); delta 0.001; }\n")
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions"]["steadyState"]["conditions"]["steady"]["failAtEnd"] = False
    foam("decomposePar", case)
    mpirun(2, "granularPimpleFoam", case)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
        cd["endTime"] = 120
        cd["functions"]["steadyState"]["conditions"]["steady"]["failAtEnd"] = True
    out = mpirun(2, "granularPimpleFoam", case, log="log.restart").stdout
    assert "the reference of t = 10 from the write; the next check at t = 13" in out
    assert _checks_and_end(out)[1] == end_full
