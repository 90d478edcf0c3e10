# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The benchmark (benchmarks/benchmark.py, scripts/benchmark): log parsing, the
per-step cost, the ratios and projections, the table, the JSON, the last line,
the command line, and the Newtonian pimpleFoam case it builds from a
granularPimpleFoam state (a tiny run of a few steps on the coarse silo)."""

from __future__ import annotations

import io
import json
import math
import os
import re
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamCase, FoamFile

import benchmark as bm          # benchmarks/benchmark.py, next to this file
from granularfoam.case import read_case_parameters, setup_silo_case, template_dir

REPO = Path(__file__).resolve().parents[1]

LAST_LINE = re.compile(r"^overhead_ratio (\S+) speedup_to_steady (\S+) "
                       r"parallel_speedup_2 (\S+) steady_mode_speedup_fine (\S+)$")

HEAD = """\
Build  : OPENFOAM=1912 patch=200626
Exec   : granularPimpleFoam
trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).
Create time

Starting time loop

"""
STEP = """\
Courant Number mean: 0.01 max: {co}
Time = {t}

PIMPLE: iteration 1
DILUPBiCGStab:  Solving for Ux, Initial residual = 0.1, Final residual = 1e-3, No Iterations 2
DILUPBiCGStab:  Solving for Uy, Initial residual = 0.1, Final residual = 1e-3, No Iterations 1
GAMG:  Solving for p_rgh, Initial residual = 0.1, Final residual = 1e-3, No Iterations 5
DILUPBiCGStab:  Solving for theta, Initial residual = 0.1, Final residual = 1e-3, No Iterations 1
ExecutionTime = {et} s  ClockTime = {ct} s

"""


def _log(times, ets, cts, co=0.5, tail=""):
    return HEAD + "".join(STEP.format(co=co, t=t, et=e, ct=c)
                          for t, e, c in zip(times, ets, cts)) + tail


def test_parse_log_steps_courant_iterations_and_end():
    text = _log([0.1, 0.2, 0.3], [0.3, 0.5, 0.8], [0, 1, 1], co=0.25,
                tail="granularWallStress wallStress: steady state reached at t = 0.3; "
                     "writing and ending the run\nEnd\n")
    s = bm.parse_log(text)
    assert [st.time for st in s.steps] == [0.1, 0.2, 0.3]
    assert s.courant_max == 0.25 and s.steady_time == 0.3 and s.ended
    assert s.error is None                      # the trapFpe banner is not an error
    assert s.dt == 0.1                          # 0.3 - 0.2, to the printed precision
    assert s.wall == 1.0 and s.cpu == 0.8       # ClockTime, or ExecutionTime if larger
    assert bm.iterations_per_step(s, 1) == {"U": 3.0, "p_rgh": 5.0, "theta": 1.0}


def test_parse_log_incomplete_step_and_errors():
    text = _log([0.5, 1.0], [1.0, 2.5], [1, 3]) + "Time = 1.5\n\nPIMPLE: iteration 1\n"
    s = bm.parse_log(text + "\n--> FOAM FATAL ERROR: \ntheta = 198 exceeds thetaMax = 100 "
                     "at time 1.5\n    (runaway shear heating).\n\n    From function x\n")
    assert len(s.steps) == 2 and s.time == 1.0 and not s.ended
    assert s.wall == 3.0 and s.cpu == 2.5
    assert s.error.startswith("theta = 198 exceeds thetaMax = 100")
    fpe = "#0  Foam::error::printStack(Foam::Ostream&)\n#1  Foam::sigFpe::sigHandler(int)\n"
    assert bm.fatal_reason(HEAD + fpe) == "floating point exception (SIGFPE)"
    assert bm.fatal_reason(HEAD) is None
    assert bm.read_log("/nonexistent/log").steps == ()


def test_seconds_per_step_leaves_out_the_start():
    steps = [bm.Step(0.1 * (i + 1), e, 0) for i, e in enumerate([0.9, 1.1, 1.3, 1.6])]
    assert bm.seconds_per_step(steps, 1) == pytest.approx((1.6 - 0.9) / 3)
    assert bm.seconds_per_step(steps, 2) == pytest.approx((1.6 - 1.1) / 2)
    assert math.isnan(bm.seconds_per_step(steps, 4))
    with pytest.raises(ValueError):
        bm.seconds_per_step(steps, 0)


def _rec(status, t, wall, steady=None):
    return bm.RunRecord(name="r", mesh="coarse", method="m", ranks=1, status=status,
                        time_reached=t, steady_time=steady, wall=wall)


def test_ratio_and_wall_to_target():
    assert bm.ratio(3.0, 2.0) == 1.5
    for a, b in ((1.0, 0.0), (None, 1.0), (1.0, math.nan), (math.inf, 1.0)):
        assert math.isnan(bm.ratio(a, b))
    assert bm.wall_to(_rec("steady", 420.0, 50.0, 420.0), 440.5) == (50.0, "measured")
    assert bm.wall_to(_rec("ended", 1.0, 2.0), 1.0) == (2.0, "measured")
    # stopped at a quarter of the target: 4 times its wall time, projected
    assert bm.wall_to(_rec("budget", 110.0, 600.0), 440.0) == (2400.0, "projected")
    assert bm.wall_to(_rec("diverged", 4.4, 3.0), 440.0) == (pytest.approx(300.0),
                                                             "projected")
    assert bm.wall_to(_rec("ended", 1000.0, 100.0), 500.0) == (50.0, "projected")
    assert bm.wall_to(_rec("diverged", None, 0.0), 440.0)[1] == "none"
    assert bm.wall_to(_rec("budget", 10.0, 5.0), None)[1] == "none"
    rec = _rec("steady", 10.0, 1.0, 10.0)
    rec.dt, rec.courant_max = 0.5, 1.52
    assert bm.baseline_dt(rec) == pytest.approx(0.5 * 0.5 / 1.52, rel=1e-3)


def test_last_line_format():
    line = bm.last_line(1.234567, 12.5, math.nan, 10.04)
    assert line == ("overhead_ratio 1.23 speedup_to_steady 12.5 parallel_speedup_2 nan "
                    "steady_mode_speedup_fine 10")
    m = LAST_LINE.match(line)
    assert m and all(isinstance(float(v), float) for v in m.groups())
    assert LAST_LINE.match(bm.last_line(None, None, None))


def _result():
    runs = {
        "coarse/default-np1": {**bm.RunRecord("default", "coarse", "default", 1, "steady",
                                              440.5, 440.5, 120.0, dt=0.5).to_json()},
        "coarse/baseline-np1": {**bm.RunRecord("baseline", "coarse", "baseline", 1,
                                               "diverged", 4.4, None, 6.0, dt=0.165,
                                               reason="theta = 198 exceeds thetaMax")
                                .to_json()},
        "coarse/default-np2": {**bm.RunRecord("default", "coarse", "default", 2, "steady",
                                              440.5, 440.5, 70.0).to_json()},
    }
    cost = {"solver": "x", "seconds_per_step": 0.12, "steps": 30, "skip": 5,
            "iterations": {"U": 60.0, "p_rgh": 40.0}, "error": None, "case": "c"}
    return {
        "mesh": "coarse", "quick": False, "runs": runs,
        "machine": {"cpus": 2, "cpu_model": "cpu", "load_average": [0.1, 0.1, 0.1]},
        "overhead": {"value": 1.2, "state_time": 440.5, "dt": 0.5, "steps": 30, "skip": 5,
                     "outer_correctors": 20, "nu_mean": 95.0, "cells": 1200,
                     "granular": cost, "newtonian": {**cost, "seconds_per_step": 0.1}},
        "speedup": {"value": 500.0, "kind": "lower_bound_diverged", "target_time": 440.5,
                    "baseline_wall_to_target": 600.0, "profile_difference": None},
        "parallel": {"value": 120 / 70, "kind": "measured", "wall_1": 120.0,
                     "wall_2": 70.0, "profile_difference": 7e-9, "same_profile": True},
        "scaling": [{"mesh": "coarse", "cells": 1200, "seconds_per_step": 0.12,
                     "microseconds_per_cell_step": 100.0,
                     "steady": {"status": "steady", "steady_time": 440.5, "wall": 120.0}},
                    {"mesh": "fine", "cells": 24000, "seconds_per_step": 2.4,
                     "microseconds_per_cell_step": 100.0, "steady": None}],
    }


def test_table_and_summary():
    result = _result()
    s = bm.summary(result)
    assert (s["overhead_ratio"], s["speedup_to_steady"]) == (1.2, 500.0)
    assert s["speedup_kind"] == "lower_bound_diverged"
    table = bm.format_table(result)
    assert "overhead_ratio = 1.2" in table
    result["overhead"]["rounds"] = [{"granular": 0.12, "newtonian": 0.1, "ratio": 1.2},
                                    {"granular": 0.2, "newtonian": 0.1, "ratio": 2.0}]
    assert "0.12 / 0.1 = 1.2, 0.2 / 0.1 = 2" in bm.format_table(result)
    assert "speedup_to_steady = 500   [LOWER BOUND: the baseline diverged" in table
    assert "parallel_speedup_2 = 1.71   [measured]" in table
    assert "theta = 198 exceeds thetaMax" in table
    assert re.search(r"fine\s+24000\s+2\.4\s+100\s+-\s+-", table)
    # a result with every part skipped still formats
    empty = bm.format_table({"mesh": "standard", "machine": {}})
    assert empty.count("skipped") == 5
    assert "PROJECTED" in bm._kind_note("projected_budget")
    assert bm._kind_note("quick_measured").startswith("QUICK")


def test_json_is_written_atomically_and_strict(tmp_path):
    path = tmp_path / "out" / "benchmark.json"
    bm.write_json_atomic(path, bm._clean({"a": math.nan, "b": [1.0, math.inf],
                                         "p": tmp_path, "s": frozenset({"x"})}))
    data = json.loads(path.read_text())     # strict JSON: no NaN
    assert data == {"a": None, "b": [1.0, None], "p": str(tmp_path), "s": ["x"]}
    assert [p.name for p in path.parent.iterdir()] == ["benchmark.json"]


def _cost(seconds: float) -> bm.StepCost:
    return bm.StepCost(solver="x", seconds_per_step=seconds, steps=30, skip=5,
                       iterations={}, error=None, case="c")


def test_overhead_is_the_median_round():
    """The rounds alternate the two solvers; the ratio reported is the median
    round's (a nan ratio, e.g. a failed run, counts as the largest)."""
    rounds = [(_cost(1.5), _cost(1.0), 1.5), (_cost(1.2), _cost(1.0), 1.2),
              (_cost(2.8), _cost(2.0), 1.4)]
    g, n, r = bm.median_round(rounds)
    assert r == 1.4 and g.seconds_per_step == 2.8 and n.seconds_per_step == 2.0
    assert bm.median_round(rounds[:2])[2] == 1.2                  # lower middle of two
    assert bm.median_round([rounds[0], (_cost(1.0), _cost(math.nan), math.nan),
                            rounds[1]])[2] == 1.5
    with pytest.raises(ValueError):
        bm.median_round([])


def test_command_line_options():
    p = bm.build_parser()
    s = bm.settings_from_args(p.parse_args([]))
    assert (s.mesh, str(s.workdir), s.quick) == ("standard", "results/benchmark", False)
    assert (s.steps, s.skip_steps, s.baseline_budget, s.steady_budget) == (30, 5, 600.0,
                                                                          None)
    assert s.scaling_meshes == ("coarse", "standard", "fine") and s.fine_steady
    s = bm.settings_from_args(p.parse_args(
        ["--mesh", "coarse", "--quick", "--skip", "parallel,scaling", "--skip", "overhead",
         "--baseline-budget", "0", "--no-fine-steady"]))
    assert s.skip == {"parallel", "scaling", "overhead"} and s.baseline_budget is None
    assert (s.steps, s.skip_steps, s.scaling_meshes) == (6, 2, ("coarse",))
    assert s.overhead_rounds == 1
    assert bm.settings_from_args(p.parse_args([])).overhead_rounds == 5
    assert bm.settings_from_args(p.parse_args([])).parallel_rounds == 3
    assert bm.settings_from_args(p.parse_args(["--overhead-rounds", "5"])).overhead_rounds == 5
    with pytest.raises(ValueError, match="--overhead-rounds"):
        bm.settings_from_args(p.parse_args(["--overhead-rounds", "0"]))
    with pytest.raises(SystemExit):
        p.parse_args(["--skip", "everything"])
    with pytest.raises(ValueError):
        bm.settings_from_args(p.parse_args(["--steps", "3", "--skip-steps", "3"]))
    out = subprocess.run([str(REPO / "scripts" / "benchmark"), "--help"],
                         capture_output=True, text=True, check=True).stdout
    assert "--quick" in out and "overhead_ratio X speedup_to_steady Y" in out


@pytest.mark.filterwarnings("ignore:mesh resolution")
def test_newtonian_case_from_a_granular_state(tmp_path):
    """A granular state after 2 steps; the restart and the pimpleFoam case made
    from it run 3 steps each, without writing; nu is the state's mean."""
    src = setup_silo_case(tmp_path / "silo", "coarse",
                          control={"endTime": 0.2, "deltaT": 0.1, "writeInterval": 0.2,
                                   "adjustTimeStep": False})      # every step 0.1 s
    subprocess.run(["granularPimpleFoam"], cwd=src, capture_output=True, check=True)
    assert (src / "0.2" / "nu").is_file()
    reporter = bm.Reporter(io.StringIO())
    g = bm.restart_case(src, "0.2", tmp_path / "g", dt=0.1, steps=3)
    assert bm.fixed_outer_correctors(g) == int(
        FoamFile(src / "system" / "fvSolution")["PIMPLE"]["nOuterCorrectors"])
    nu = bm.mean_viscosity(g, "0.2")
    # independently: the formula from theta, volume-weighted
    theta = np.asarray(FoamCase(g)["0.2"]["theta"].internal_field, dtype=float)
    vol = np.asarray(FoamCase(g)["0.2"]["V"].internal_field, dtype=float)
    theta, vol = np.broadcast_arrays(theta, vol)
    assert nu == pytest.approx(np.sum(0.003**2 * np.exp(10 / theta) * vol) / vol.sum(),
                               rel=1e-6)
    n = bm.newtonian_case(g, "0.2", tmp_path / "n", nu)
    assert b"object      p;" in (n / "0.2" / "p").read_bytes()[:2000]
    assert "p_rgh" not in (n / "system" / "fvSolution").read_text()
    assert FoamFile(n / "system" / "controlDict")["application"] == "pimpleFoam"
    assert "functions" not in FoamFile(n / "system" / "controlDict")
    for case, solver in ((g, "granularPimpleFoam"), (n, "pimpleFoam")):
        code, log = bm.run_solver_case(case, solver, reporter)
        s = bm.read_log(log)
        assert code == 0 and s.ended and s.error is None, log.read_text()[-2000:]
        assert [st.time for st in s.steps] == pytest.approx([0.3, 0.4, 0.5])
        assert not (case / "0.5").exists()                  # nothing written
        assert bm.seconds_per_step(s.steps, 1) > 0
    text = (n / "log.pimpleFoam").read_text()
    assert "Selecting incompressible transport model Newtonian" in text
    assert "Solving for p," in text          # the walls' navierSlip loaded (via libs)
    assert bm.cell_count(n) == 1200


def test_the_baseline_runs_on_the_tutorials_mesh(tmp_path):
    """The baseline case made from a meshed tutorial (its mesh, geometry and
    free-surface height copied) runs: two steps at its fixed dt, one outer
    corrector, no error."""
    src = setup_silo_case(tmp_path / "silo", "coarse")
    assert (src / "constant" / "hRef").is_file()
    rec = bm.run_baseline(tmp_path / "work", "coarse", src, 0.05,
                          bm.Reporter(io.StringIO()), None, end_time=0.1)
    case = tmp_path / "work" / "coarse" / "baseline-np1"
    assert (case / "constant" / "hRef").read_bytes() == \
        (src / "constant" / "hRef").read_bytes()
    assert rec.status == "ended" and rec.reason is None, rec
    assert rec.steps == 2 and rec.time_reached == pytest.approx(0.1)
    assert bm.fixed_outer_correctors(case) == 1


def test_parts_give_nan_when_the_default_method_is_not_steady(tmp_path, monkeypatch):
    """A tutorial run that diverged: no baseline and no 2-rank run are started,
    the numbers are nan with the reason, and the last line still parses."""
    bench = bm.Benchmark(bm.Settings(mesh="coarse", workdir=tmp_path),
                         bm.Reporter(io.StringIO()))
    calls = []

    def diverged(mesh, ranks=1):
        calls.append(ranks)
        return bm.RunRecord("default", mesh, "default", ranks, "diverged", 194.0, None,
                            300.0, dt=0.5, courant_max=2.0,
                            reason="theta = 198 exceeds thetaMax = 100")

    monkeypatch.setattr(bench, "tutorial_run", diverged)
    monkeypatch.setattr(bm, "run_baseline", lambda *a, **k: pytest.fail("baseline run"))
    sp, pa = bench.speedup(), bench.parallel()
    assert calls == [1, 1]
    assert math.isnan(sp["value"]) and "theta = 198" in sp["note"]
    assert math.isnan(pa["value"]) and "no 2-rank run" in pa["note"]
    s = bm.summary(bench.result)
    line = bm.last_line(s["overhead_ratio"], s["speedup_to_steady"], s["parallel_speedup_2"],
                        s["steady_mode_speedup_fine"])
    assert line == ("overhead_ratio nan speedup_to_steady nan parallel_speedup_2 nan "
                    "steady_mode_speedup_fine nan")
    assert json.loads((tmp_path / "benchmark.json").read_text())["speedup"]["value"] is None


def _mock_speedup_runs(monkeypatch, bench, ref, small, base, difference):
    """The speedup part's runs replaced by records: the default ``ref``, the
    start-up-dt run ``small`` (None: not run), the baseline ``base``, and
    every profile difference ``difference``."""
    monkeypatch.setattr(bench, "tutorial_run", lambda mesh, ranks=1: ref)
    monkeypatch.setattr(bench, "small_step_run", lambda mesh: small)
    monkeypatch.setattr(bm, "run_baseline", lambda *a, **k: base)
    monkeypatch.setattr(bm, "_profile_difference", lambda case, reference: difference)


def test_a_baseline_steady_at_another_profile_is_a_lower_bound(tmp_path, monkeypatch):
    """The baseline's criterion met with a profile 50% off: not the steady
    state; its time is projected and the kind says it is a lower bound."""
    bench = bm.Benchmark(bm.Settings(mesh="coarse", workdir=tmp_path),
                         bm.Reporter(io.StringIO()))
    ref = bm.RunRecord("default", "coarse", "default", 1, "steady", 440.5, 440.5, 300.0,
                       dt=0.5, courant_max=1.5, case="coarse/default-np1")
    base = bm.RunRecord("baseline", "coarse", "baseline", 1, "steady", 40.0, 40.0, 4.0,
                        case="coarse/baseline-np1")
    _mock_speedup_runs(monkeypatch, bench, ref, None, base, 0.5)
    sp = bench.speedup()
    assert sp["baseline_dt"] == pytest.approx(0.1667)
    assert sp["kind"] == "lower_bound_wrong_profile" and sp["same_profile"] is False
    assert sp["baseline_wall_to_target"] == pytest.approx(4.0 * 440.5 / 40.0)
    assert sp["value"] == pytest.approx(4.0 * 440.5 / 40.0 / 300.0)
    monkeypatch.setattr(bm, "_profile_difference", lambda case, reference: 0.002)
    sp = bench.speedup()
    assert sp["kind"] == "measured" and sp["value"] == pytest.approx(4.0 / 300.0)


def test_the_baseline_is_projected_to_the_earlier_steady_time(tmp_path, monkeypatch):
    """A default with a larger dt after the start-up reaches its steady state
    later in simulated time (t = 685 s) than the run at the start-up dt
    throughout (542 s): the baseline that stopped short is projected to 542 s,
    not to 685 s, and the small-dt run's own speedup is reported."""
    bench = bm.Benchmark(bm.Settings(mesh="coarse", workdir=tmp_path),
                         bm.Reporter(io.StringIO()))
    ref = bm.RunRecord("default", "coarse", "default", 1, "steady", 685.0, 685.0, 100.0,
                       dt=5.0, courant_max=50.0, case="coarse/default-np1")
    small = bm.RunRecord("startupdt", "coarse", "startupdt", 1, "steady", 542.0, 542.0,
                         190.0, dt=2.0, case="coarse/startupdt-np1")
    base = bm.RunRecord("baseline", "coarse", "baseline", 1, "budget", 60.0, None, 120.0,
                        case="coarse/baseline-np1")
    _mock_speedup_runs(monkeypatch, bench, ref, small, base, 0.001)
    sp = bench.speedup()
    assert sp["projection_time"] == 542.0 and sp["target_time"] == 685.0
    assert sp["kind"] == "projected_budget"
    assert sp["baseline_wall_to_target"] == pytest.approx(120.0 * 542.0 / 60.0)
    assert sp["value"] == pytest.approx(120.0 * 542.0 / 60.0 / 100.0)
    assert sp["small_step"]["speedup"] == pytest.approx(1.9)
    table = bm.format_table(bench.result)
    assert "baseline wall to t = 542 s: 1084.0 s (projected)" in table
    assert "start-up dt 2 s: 1.9 times faster" in table
    # a small-dt run that is not steady leaves the projection at the default's
    monkeypatch.setattr(bench, "small_step_run",
                        lambda mesh: replace(small, status="budget", steady_time=None))
    assert bench.speedup()["projection_time"] == 685.0


def test_startup_delta_t_only_when_the_tutorial_steps_on_larger(tmp_path, monkeypatch):
    """startup_delta_t: caseParameters' startupDeltaT if controlDict's deltaT
    is larger, else None."""
    case = tmp_path / "silo"
    shutil.copytree(template_dir(), case)
    monkeypatch.setattr(bm, "template_dir", lambda: case)
    startup = float(read_case_parameters(case)["startupDeltaT"])
    for dt, expected in ((startup, None), (2.5 * startup, startup)):
        with FoamFile(case / "system" / "controlDict") as f:
            f["deltaT"] = dt
        assert bm.startup_delta_t() == expected


def test_parallel_rounds_take_the_median_round(tmp_path, monkeypatch):
    """Three rounds of 1 and 2 ranks: each round's ratio is reported, the
    speedup is the median round's, the first 1-rank run is the one the other
    parts use, and the profiles of every 2-rank run are compared with it."""
    bench = bm.Benchmark(bm.Settings(mesh="coarse", workdir=tmp_path, parallel_rounds=3),
                         bm.Reporter(io.StringIO()))
    walls = {(1, 0): 100.0, (2, 0): 50.0, (1, 1): 120.0, (2, 1): 80.0,
             (1, 2): 90.0, (2, 2): 60.0}
    calls = []

    def run(mesh, ranks=1, round_=0):
        calls.append((ranks, round_))
        return bm.RunRecord("default", mesh, "default", ranks, "steady", 480.0, 480.0,
                            walls[ranks, round_], case=f"coarse/np{ranks}-{round_}")

    compared = []
    monkeypatch.setattr(bench, "tutorial_run", run)
    monkeypatch.setattr(bm, "_profile_difference",
                        lambda case, reference: compared.append((case.name, reference.name))
                        or 1e-6)
    pa = bench.parallel()
    assert [r["value"] for r in pa["rounds"]] == pytest.approx([2.0, 1.5, 1.5])
    assert pa["value"] == pytest.approx(1.5) and pa["kind"] == "measured"
    assert (pa["wall_1"], pa["wall_2"]) in ((120.0, 80.0), (90.0, 60.0))
    assert sorted(calls) == [(1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (2, 2)]
    assert compared == [("np2-0", "np1-0"), ("np2-1", "np1-0"), ("np2-2", "np1-0")]
    assert pa["same_profile"] is True
    table = bm.format_table(bench.result)
    assert "rounds (1 rank / 2 ranks wall = ratio): 100.0 / 50.0 = 2, " in table


def test_the_quick_runs_end_after_five_start_up_steps():
    """--quick without --quick-time ends its runs after QUICK_STEPS steps of
    the tutorial's start-up dt (a fixed 1 s, shorter than the 2 s step, ran
    no step at all); --quick-time overrides it."""
    startup = float(read_case_parameters(template_dir())["startupDeltaT"])
    bench = bm.Benchmark(bm.Settings(mesh="coarse", quick=True), bm.Reporter(io.StringIO()))
    assert bench._end_time() == pytest.approx(bm.QUICK_STEPS * startup)
    assert bench._end_time() >= startup
    quick = bm.Benchmark(bm.Settings(mesh="coarse", quick=True, quick_time=3.0),
                         bm.Reporter(io.StringIO()))
    assert quick._end_time() == 3.0
    assert bm.Benchmark(bm.Settings(mesh="coarse"), bm.Reporter(io.StringIO()))._end_time() is None


def test_overhead_runs_both_solvers_with_the_solvers_allocator(tmp_path, monkeypatch):
    """The overhead part gives pimpleFoam the allocator settings that
    granularPimpleFoam sets for itself (granularMalloc.H), in every round."""
    header = (REPO / "applications" / "solvers" / "granularPimpleFoam"
              / "granularMalloc.H").read_text()
    for value, name in ((32 * 1024**2, "M_MMAP_THRESHOLD, 32*1024*1024"),
                        (1024**3, "M_TRIM_THRESHOLD, 1024*1024*1024"),
                        (64 * 1024**2, "M_TOP_PAD, 64*1024*1024")):
        assert name in header and str(value) in bm.SAME_ALLOCATOR.values()
    bench = bm.Benchmark(bm.Settings(mesh="coarse", workdir=tmp_path, overhead_rounds=2),
                         bm.Reporter(io.StringIO()))
    state = tmp_path / "state"
    (state / "system").mkdir(parents=True)
    (state / "system" / "controlDict").write_text(
        "FoamFile { format ascii; class dictionary; object controlDict; }\n"
        "deltaT 5;\n")
    monkeypatch.setattr(bench, "_state", lambda: (state, "480"))
    bench.runs["coarse/default-np1"] = bm.RunRecord(
        "default", "coarse", "default", 1, "steady", 480.0, 480.0, 10.0, dt=5.0,
        stages=[], case="coarse/default-np1")
    monkeypatch.setattr(bm, "restart_case", lambda *a, **k: tmp_path / "g")
    monkeypatch.setattr(bm, "newtonian_case", lambda *a, **k: tmp_path / "n")
    monkeypatch.setattr(bm, "fixed_outer_correctors", lambda case: 20)
    stock = []
    monkeypatch.setattr(bm, "stock_pressure_solves", lambda case: stock.append(case) or True)
    monkeypatch.setattr(bm, "mean_viscosity", lambda case, t: 100.0)
    monkeypatch.setattr(bm, "cell_count", lambda case: 1200)
    envs = []

    def measured(case, skip, label, reporter, workdir, extra_env=None):
        envs.append((case.name, extra_env))
        return bm.StepCost(solver=case.name, seconds_per_step=1.0, steps=30, skip=skip,
                           iterations={}, error=None, case=case.name)

    monkeypatch.setattr(bm, "measure_steps", measured)
    monkeypatch.setattr(bm, "build_same_rules_newtonian",
                        lambda workdir: (None, "wmake failed (see log.wmake)"))
    out = bench.overhead()
    assert out["value"] == 1.0 and out["allocator_env"] == bm.SAME_ALLOCATOR
    assert stock == [tmp_path / "g"] and out["tutorial_finalSolverOnLastOuter"] is True
    assert envs == [("g", bm.SAME_ALLOCATOR), ("n", bm.SAME_ALLOCATOR)] * 2
    assert math.isnan(out["same_build"]["value"])
    assert "not measured (wmake failed" in bm.format_table({"mesh": "coarse",
                                                            "overhead": out})

    # with pimpleFoam built by the project's rules: a third run in every
    # round, with its bin folder first on PATH and the same allocator
    bindir = tmp_path / "bin"
    monkeypatch.setattr(bm, "build_same_rules_newtonian", lambda workdir: (bindir, "built"))
    monkeypatch.setattr(bm, "same_build_case", lambda n, dest: tmp_path / "s")
    envs.clear()
    out = bench.overhead()
    assert [name for name, _ in envs] == ["g", "n", "s"] * 2
    env = envs[2][1]
    assert env["PATH"].split(os.pathsep)[0] == str(bindir)
    assert {k: env[k] for k in bm.SAME_ALLOCATOR} == bm.SAME_ALLOCATOR
    assert out["same_build"]["value"] == 1.0 and len(out["same_build"]["rounds"]) == 2
    assert "against pimpleFoamSameBuild (pimpleFoam built with the project's rules), " \
        "rounds: 1, 1; median 1" in bm.format_table({"mesh": "coarse", "overhead": out})


def test_same_build_case_runs_the_same_build_solver(tmp_path, monkeypatch):
    """A copy of the pimpleFoam case, without its logs, whose application is
    the pimpleFoam built with the project's rules; without the OpenFOAM
    source the build says why it cannot be made."""
    n = tmp_path / "n"
    (n / "system").mkdir(parents=True)
    (n / "system" / "controlDict").write_text(
        "FoamFile { format ascii; class dictionary; object controlDict; }\n"
        "application pimpleFoam;\n")
    (n / "log.pimpleFoam").write_text("old\n")
    s = bm.same_build_case(n, tmp_path / "s")
    assert FoamFile(s / "system" / "controlDict")["application"] == bm.SAME_BUILD_SOLVER
    assert not (s / "log.pimpleFoam").exists()
    assert FoamFile(n / "system" / "controlDict")["application"] == "pimpleFoam"
    monkeypatch.setenv("WM_PROJECT_DIR", str(tmp_path / "nowhere"))
    bindir, why = bm.build_same_rules_newtonian(tmp_path / "work")
    assert bindir is None and why.startswith("no pimpleFoam source in ")


def test_stock_pressure_solves_removes_the_tutorials_switch(tmp_path):
    """The overhead part's granular case solves p_rgh as pimpleFoam solves p:
    PIMPLE finalSolverOnLastOuter (on in the tutorial) is removed, nothing
    else."""
    case = tmp_path / "case"
    shutil.copytree(template_dir() / "system", case / "system")
    assert FoamFile(case / "system" / "fvSolution")["PIMPLE"]["finalSolverOnLastOuter"] is True
    before = FoamFile(case / "system" / "fvSolution")["PIMPLE"].as_dict()
    assert bm.stock_pressure_solves(case) is True
    after = FoamFile(case / "system" / "fvSolution")["PIMPLE"].as_dict()
    assert "finalSolverOnLastOuter" not in after
    assert after == {k: v for k, v in before.items() if k != "finalSolverOnLastOuter"}
    assert bm.stock_pressure_solves(case) is False


def test_table_reports_cost_per_cell_iteration_and_memory_on_every_mesh():
    """The scaling part runs coarse, standard and fine (not --quick); the table
    gives each mesh's cost per cell and outer iteration and its peak resident
    memory, and the steady-mode rows their cost per cell and iteration and
    the peak memory of both runs."""
    assert bm.Settings(mesh="standard").scaling_meshes == ("coarse", "standard", "fine")
    assert bm.Settings(mesh="standard", quick=True).scaling_meshes == ("coarse", "standard")
    assert bm.steady_cost_per_cell(6.0, 1000, 6000) == pytest.approx(1.0)
    assert math.isnan(bm.steady_cost_per_cell(6.0, 0, 6000))
    assert math.isnan(bm.steady_cost_per_cell(6.0, 1000, None))
    result = _result()
    result["scaling"] = [
        {"mesh": m, "cells": n, "seconds_per_step": s, "microseconds_per_cell_step": u,
         "microseconds_per_cell_iteration": u / 20, "peak_rss_mb": rss, "steady": None}
        for m, n, s, u, rss in (("coarse", 1200, 0.09, 75.0, 94.0),
                                ("standard", 6000, 0.42, 70.0, 106.0),
                                ("fine", 24000, 1.97, 82.0, 148.0))]
    run = {"status": "steady", "steady_time": 485.0, "steps": 109, "wall": 42.0,
           "cpu": 9.5, "peak_rss_mb": 110.0}
    steady = {"status": "steady", "iterations": 540.0, "steps": 540, "wall": 23.0,
              "cpu": 3.3, "reason": None, "peak_rss_mb": 101.0,
              "microseconds_per_cell_iteration": bm.steady_cost_per_cell(3.3, 540, 1200)}
    result["steadymode"] = {"value": 1.8, "kind": "measured", "mesh": "coarse",
                            "meshes": {"coarse": {"cells": 1200, "value": 1.8,
                                                  "cpu_ratio": 2.9, "kind": "measured",
                                                  "tutorial": run, "steady": steady,
                                                  "profile_difference": 7.7e-4}}}
    table = bm.format_table(result)
    assert re.search(r"coarse\s+1200\s+0\.09\s+75\s+3\.75\s+-\s+-\s+94\b", table)
    assert re.search(r"standard\s+6000\s+0\.42\s+70\s+3\.5\s+-\s+-\s+106\b", table)
    assert re.search(r"fine\s+24000\s+1\.97\s+82\s+4\.1\s+-\s+-\s+148\b", table)
    assert "us/cell/iter" in table and "peak RSS [MB]" in table
    assert re.search(r"coarse\s+42\.0\s+9\.5\s+23\.0\s+3\.3\s+540\s+5\.09\s+1\.8\s+"
                     r"7\.70e-04\s+110 / 101", table)


def test_instructions_per_step_counts_each_case_twice_under_callgrind(tmp_path, monkeypatch):
    """--instructions: each overhead case is copied and run for --skip-steps
    and for --steps steps under callgrind (with its environment); the count
    per step is the difference over the steps between, and the ratios are the
    first solver's over the others'.  A case whose run fails says why; no
    valgrind, no counts."""
    cases = {}
    for name, app in (("g", "granularPimpleFoam"), ("n", "pimpleFoam")):
        (tmp_path / name / "system").mkdir(parents=True)
        (tmp_path / name / "system" / "controlDict").write_text(
            "FoamFile { format ascii; class dictionary; object controlDict; }\n"
            f"application {app};\nstartTime 685;\ndeltaT 5;\nendTime 835;\n")
        cases[app] = (tmp_path / name, {"X": name})
    per_instruction = {"granularPimpleFoam": 12, "pimpleFoam": 10}
    calls = []

    def run(cmd, case, out_log, solver_logs, label, reporter, budget, extra_env=None):
        cd = FoamFile(case / "system" / "controlDict")
        steps = round((float(cd["endTime"]) - float(cd["startTime"])) / float(cd["deltaT"]))
        calls.append((cmd, case.name, steps, extra_env))
        count = 1000 + per_instruction[cmd[-1]] * steps
        out_log.write_text(f"End\n==4242== \n==4242== I   refs:      {count:,}\n")
        return 0, 1.0, None

    monkeypatch.setattr(bm, "_run_watched", run)
    monkeypatch.setattr(bm.shutil, "which", lambda name: "/usr/bin/" + name)
    reporter = bm.Reporter(io.StringIO())
    out = bm.instructions_per_step(cases, 5, 30, reporter)
    assert out["per_step"] == {"granularPimpleFoam": 12.0, "pimpleFoam": 10.0}
    assert out["ratios"] == {"pimpleFoam": 1.2} and not out["errors"]
    assert [(c[1], c[2], c[3]) for c in calls] == [
        ("g-callgrind-5", 5, {"X": "g"}), ("g-callgrind-30", 30, {"X": "g"}),
        ("n-callgrind-5", 5, {"X": "n"}), ("n-callgrind-30", 30, {"X": "n"})]
    assert all(tuple(c[0][:len(bm.CALLGRIND)]) == bm.CALLGRIND for c in calls)
    # the cases themselves are left as they were
    assert FoamFile(tmp_path / "g" / "system" / "controlDict")["endTime"] == 835
    table = bm.format_table({"mesh": "standard", "overhead": {"instructions": out}})
    assert ("instructions per step (callgrind, steps 6-30): granularPimpleFoam 0.0 M, "
            "pimpleFoam 0.0 M; granularPimpleFoam over pimpleFoam 1.2") in table

    def fails(cmd, case, out_log, *args, **kwargs):
        out_log.write_text("--> FOAM FATAL ERROR: something\n")
        return 1, 1.0, None

    monkeypatch.setattr(bm, "_run_watched", fails)
    out = bm.instructions_per_step(cases, 5, 30, reporter)
    assert out["per_step"] == {} and set(out["errors"]) == {"granularPimpleFoam", "pimpleFoam"}
    monkeypatch.setattr(bm.shutil, "which", lambda name: None)
    assert "valgrind not found" in bm.instructions_per_step(cases, 5, 30, reporter)["note"]
