# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The study runner (granularfoam.study, granularfoam.sweep) without the solver:
bad sweep input, the plan, resuming fake finished and half-finished case
folders, atomic writes of results.csv, the shear band width on analytic
profiles."""

from __future__ import annotations

import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
from foamlib import FoamFile
from scipy.optimize import brentq

from conftest import REPO
from granularfoam import study, sweep
from granularfoam.analysis import shear_band_width
from granularfoam.case import read_case_parameters, template_dir
from granularfoam.fits import at_bound
from granularfoam.results import read_table
from granularfoam.runs import END_DIVIDER
from granularfoam.study import (PlanItem, StudyInputError, make_plan, parse_studies,
                                parse_values, result_rows, write_profile_table,
                                write_results_csv)
from granularfoam.sweep import (Variant, case_state, prepare_case, resume_case,
                                run_variant, write_atomic)


# --- bad input: an error naming the item, before anything runs ---------------------

@pytest.mark.parametrize("kwargs, message", [
    ({"values": ["mu="]}, "--values mu: empty value list"),
    ({"values": ["mu=,"]}, "--values mu: empty value list"),
    ({"values": ["mu=0.1,,0.2"]}, "--values mu: empty value in '0.1,,0.2'"),
    ({"values": ["mu=0.1,abc"]}, "--values mu: 'abc' is not a number"),
    ({"values": ["slip=nan"]}, "--values slip: 'nan' is not a finite number"),
    ({"values": ["mu=-0.1"]}, "--values mu: parameter 'mu' must be > 0"),
    ({"values": ["vout=-1"]}, "--values vout: parameter 'vout' must be >= 0"),
    ({"values": ["transient=10,-5"]}, "--values transient: time -5 s must be > 0"),
    ({"values": ["friction=0.1"]}, "unknown study 'friction'"),
    ({"values": ["mu"]}, "--values 'mu': expected NAME=V1,V2,..."),
    ({"names": ["friction"]}, "unknown study 'friction'; studies: mu, slip, vout, "
                              "transient, shearband, all"),
    ({"sweeps": ["thetaStr=5,10"]}, "--sweep 'thetaStr=5,10': unknown parameter "
                                    "'thetaStr'"),
    ({"sweeps": ["thetaStar="]}, "--sweep thetaStar: empty value list"),
    ({"sweeps": ["thetaStar=5,ten"]}, "--sweep thetaStar: 'ten' is not a number"),
    ({"sweeps": ["solveTheta=1"]}, "unknown parameter 'solveTheta'"),
])
def test_bad_study_input_names_the_item(kwargs, message):
    with pytest.raises(StudyInputError) as e:
        parse_studies(**kwargs)
    assert message in str(e.value)


@pytest.mark.parametrize("args, message", [
    (["--values", "mu="], "--values mu: empty value list"),
    (["mu", "--values", "mu=0.1,x"], "--values mu: 'x' is not a number"),
    (["--sweep", "nosuch=1"], "unknown parameter 'nosuch'"),
    (["--set", "mu=abc"], "--set: parameter 'mu' must be a number"),
    (["--set", "nosuch=1"], "--set: unknown parameter 'nosuch'"),
    (["--control", "nosuchEntry=1"], "--control nosuchEntry: the tutorial's "
                                     "controlDict has no entry"),
    (["--mesh", "huge"], "--mesh 'huge'"),
    (["-j", "0"], "-j 0: must be >= 1"),
])
def test_bad_command_line_stops_before_anything_runs(tmp_path, capsys, args, message):
    work = tmp_path / "work"
    with pytest.raises(SystemExit) as e:
        study.main([*args, "--workdir", str(work)])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "granularfoam-study: error:" in err and message in err
    assert not work.exists()                  # nothing set up, nothing run


def test_values_are_parsed_deduplicated_and_scaled():
    assert parse_values("x", " 1, 2,1 ,5") == (1.0, 2.0, 5.0)
    s = parse_studies(["vout"], ["vout=1,10"])["vout"]
    assert s.overrides(10) == {"vout": pytest.approx(0.1)}
    assert list(parse_studies()) == list(study.STUDIES)       # default: all
    only = parse_studies(sweeps=["thetaStar=5,20"])
    assert list(only) == ["thetaStar"] and only["thetaStar"].values == (5.0, 20.0)


def test_plan_runs_each_distinct_case_once():
    plan = make_plan(parse_studies())
    names = [v.name for v in plan.variants]
    assert len(names) == len(set(names)) == 21
    assert len(plan.items) == 6 + 7 + 4 + 5 + 7
    by = {(it.study, it.value): it.case for it in plan.items}
    # Table 1 is one case: mu = 0.3, lambda/dp = 1, vout = 5 cm/s
    assert by["mu", 0.3] == by["slip", 1] == by["vout", 5] == "reference"
    assert plan.variant("reference").parameters == {}
    # the transient is the vout = 1 cm/s run (the tutorial ramps over 20 s)
    assert {by["transient", t] for t in (10, 20, 40, 80, 400)} == {by["vout", 1]}
    assert by["shearband", 10] == by["slip", 0.1] == "slipRatio-0.1"
    assert plan.variant("thetaStar-20_slipRatio-0.1").parameters == \
        {"thetaStar": 20.0, "slipRatio": 0.1}
    # 10 s writes hit them all; the transient steps at the start-up dt throughout
    startup_dt = float(read_case_parameters(template_dir())["startupDeltaT"])
    assert plan.variant("vout-0.01").control == {"deltaT": startup_dt}
    assert plan.variant("reference").control == {}
    assert names[0] == "vout-0.01"                           # the slowest first


def test_plan_of_both_wall_variants():
    """--variant insulated slipWork: every case twice, slipWork's with
    slipWorkFlux (alpha) on both walls in its own folder; the insulated cases
    are those of a plan without variants (the same variant.json)."""
    plan = make_plan(parse_studies(), walls=("insulated", "slipWork"), alpha=0.2)
    alone = make_plan(parse_studies())
    assert len(plan.variants) == 42 and len(plan.items) == 2 * len(alone.items)
    assert plan.walls == ("insulated", "slipWork")
    ins = {v.name: v for v in plan.variants if not v.boundary}
    assert {n: v.spec() for n, v in ins.items()} == \
        {v.name: v.spec() for v in alone.variants}
    sw = plan.variant("slipWork-0.2_reference")
    assert sw.parameters == {} and sw.boundary == {"theta": {
        p: {"type": "slipWorkFlux", "alpha": 0.2} for p in ("binWall", "hopperWall")}}
    assert "boundary" in sw.spec() and "boundary" not in plan.variant("reference").spec()
    by = {(it.variant, it.study, it.value): it.case for it in plan.items}
    assert by["slipWork", "mu", 0.3] == by["slipWork", "vout", 5] == "slipWork-0.2_reference"
    assert by["insulated", "mu", 0.3] == "reference"


@pytest.mark.parametrize("mesh, alpha", [("coarse", 0.14), ("standard", 0.28), ("fine", 0.28)])
def test_slip_work_alpha_defaults_to_the_mesh_calibration(tmp_path, capsys, mesh, alpha):
    """Without --alpha the slipWork cases take the alpha calibrated on their
    mesh (fine: the standard mesh's); --alpha overrides it."""
    assert study.calibrated_alpha(mesh) == alpha
    assert study.main(["mu", "--values", "mu=0.3", "--variant", "slipWork", "--mesh", mesh,
                       "--list", "--workdir", str(tmp_path)]) == 0
    assert f"slipWork-{alpha:g}_reference" in capsys.readouterr().out
    assert study.main(["mu", "--values", "mu=0.3", "--variant", "slipWork", "--mesh", mesh,
                       "--alpha", "0.05", "--list", "--workdir", str(tmp_path)]) == 0
    assert "slipWork-0.05_reference" in capsys.readouterr().out


def test_steady_mode_for_the_steady_cases_only():
    """--steady: every case runs ./Allrun -steady except the transient's, which
    is a case of its own (<name>-transient) run to its last snapshot; the
    flag is recorded in variant.json only when set."""
    plan = make_plan(parse_studies(), steady=True)
    by = {v.name: v for v in plan.variants}
    transient = by["vout-0.01-transient"]
    assert not transient.steady
    assert float(transient.control["endTime"]) == max(parse_studies()["transient"].values)
    assert all(v.steady for n, v in by.items() if n != "vout-0.01-transient")
    assert by["reference"].spec()["steady"] is True
    assert "steady" not in make_plan(parse_studies()).variant("reference").spec()


@pytest.mark.parametrize("walls,alpha,message", [
    (("adiabatic",), 0.1, "--variant 'adiabatic'"),
    (("slipWork",), 1.5, "--alpha 1.5"),
    ((), 0.1, "--variant: no variant"),
])
def test_bad_wall_variant_is_named(walls, alpha, message):
    with pytest.raises(StudyInputError, match=re.escape(message)):
        make_plan(parse_studies(), walls=walls, alpha=alpha)


def test_slip_work_case_gets_the_wall_condition(tmp_path):
    """prepare_case writes slipWorkFlux into 0.orig/theta for both walls; the
    other patches keep the tutorial's conditions."""
    plan = make_plan(parse_studies(["mu"], ["mu=0.3"]), walls=("slipWork",), alpha=0.07)
    case = prepare_case(plan.variants[0], tmp_path / "c")
    bf = FoamFile(case / "0.orig" / "theta")["boundaryField"]
    for p in ("binWall", "hopperWall"):
        assert bf[p]["type"] == "slipWorkFlux" and bf[p]["alpha"] == 0.07
    assert bf["top"]["type"] == "zoneAverage"


def test_plan_writes_the_snapshot_times_and_keeps_the_base_overrides():
    base = {"theta0": 2.0, "startupEndTime": 30.0, "startupDeltaT": 0.05}
    plan = make_plan(parse_studies(["transient"], ["transient=15.3,40,45"]),
                     mesh="standard", base=base, control={"endTime": 100, "deltaT": 5})
    (v,) = plan.variants
    assert v.mesh == "standard"
    assert v.parameters == {"vout": 0.01, **base}
    assert v.control == {"endTime": 100, "deltaT": 5, "writeInterval": pytest.approx(0.1)}
    # a snapshot that is not a time step of the run
    with pytest.raises(StudyInputError, match=r"--values transient: time 42 s is not "
                       r"a time step of the run \(steps of 0.05 s to t = 30 s, then "
                       r"of 5 s\)"):
        make_plan(parse_studies(["transient"], ["transient=42"]), base=base,
                  control={"deltaT": 5})


# --- resuming: fake finished and half-finished case folders -----------------------

def _write_foam(path, body="x 1;\n"):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"FoamFile {}\n" + body.encode() + END_DIVIDER + b"\n")


def _time(case, t, fields=("U", "p_rgh", "p", "theta", "phi")):
    for f in fields:
        _write_foam(case / t / f)
    _write_foam(case / t / "uniform" / "time")


def _fake_case(tmp_path, variant, state):
    """A case folder as the runner leaves it: set up, and run to a state."""
    case = tmp_path / variant.name
    (case / "system").mkdir(parents=True)
    _write_foam(case / "system" / "controlDict", "endTime 1000;\n")
    (case / sweep.SPEC_FILE).write_text(json.dumps(variant.spec()))
    _time(case, "0")
    if state == "unstarted":
        return case
    _time(case, "10")
    _time(case, "20")
    (case / "log.granularPimpleFoam.run").write_text("Time = 20.5\nTime = 21\n")
    if state == "killed":
        _write_foam(case / "30" / "U")                  # killed while writing 30
        (case / "30" / "p").write_bytes(b"FoamFile {}\n(1 2")
    if state == "finished":
        (case / "log.granularPimpleFoam.run").write_text(
            "steady state reached at t = 21; writing\nEnd\n")
        (case / "log.granularPimpleFoam").write_text(
            (case / "log.granularPimpleFoam.run").read_text())
    return case


def test_case_state(tmp_path):
    v = Variant("c")
    assert case_state(tmp_path / "none") == "new"
    for state, expected in [("unstarted", "unstarted"), ("killed", "partial"),
                            ("finished", "finished")]:
        case = _fake_case(tmp_path / state, v, state)
        assert case_state(case) == expected, state


def test_resume_after_a_kill(tmp_path):
    case = _fake_case(tmp_path, Variant("c"), "killed")
    (case / "log.granularPimpleFoam.run.1").write_text("an earlier resume\n")
    what = resume_case(case)
    # the half-written time 30 is set aside, the restart is from 20
    assert (case / "30.incomplete").is_dir() and not (case / "30").exists()
    assert "restart from t = 20" in what
    # the interrupted run's log is kept under another name: Allrun reruns it
    assert not (case / "log.granularPimpleFoam.run").exists()
    assert (case / "log.granularPimpleFoam.run.1").read_text() == "an earlier resume\n"
    assert (case / "log.granularPimpleFoam.run.2").read_text() == "Time = 20.5\nTime = 21\n"


def test_before_allrun_refuses_a_finished_case_and_resumes_a_killed_one(tmp_path):
    """What a tutorial's Allrun does first with a case that has run before:
    OpenFOAM's runApplication would skip the mesher and the solver (their
    logs exist) and the Allrun would exit 0, the interrupted log copied to
    log.granularPimpleFoam as if it had finished."""
    from granularfoam.sweep import before_allrun, main
    v = Variant("c")
    done = _fake_case(tmp_path / "done", v, "finished")
    with pytest.raises(ValueError, match=r"has run to its end before "
                                         r"\(log\.granularPimpleFoam\): \./Allclean it first"):
        before_allrun(done)
    assert main(["--before-allrun", str(done)]) == 1
    killed = _fake_case(tmp_path / "killed", v, "killed")
    what = before_allrun(killed)
    assert what.startswith(f"resuming {killed.resolve()} (restart from t = 20; "
                           "log.granularPimpleFoam.run kept as log.granularPimpleFoam.run.1)")
    assert not (killed / "log.granularPimpleFoam.run").exists()
    assert (killed / "30.incomplete").is_dir()
    # interrupted in a later stage (flatSilo's age stage): refused, not resumed
    later = _fake_case(tmp_path / "later", v, "killed")
    (later / "log.granularPimpleFoam.age").write_text("Time = 1\n")
    with pytest.raises(ValueError, match=r"interrupted after its solver run "
                                         r"\(log\.granularPimpleFoam\.age\)"):
        before_allrun(later)
    assert (later / "log.granularPimpleFoam.run").exists()      # left as it was
    assert before_allrun(_fake_case(tmp_path / "new", v, "unstarted")) is None
    # the solver ended but a later step (reconstructPar) failed: refused, as
    # the Allrun would skip every step again
    ended = _fake_case(tmp_path / "ended", v, "killed")
    (ended / "log.granularPimpleFoam.run").write_text("Time = 30\nEnd\n")
    with pytest.raises(ValueError, match=r"its solver run ended \(log\.granularPimpleFoam"
                                         r"\.run\) but the Allrun failed after it"):
        before_allrun(ended)



def test_before_allrun_refuses_another_mesh_for_a_resume(tmp_path):
    """./Allrun -mesh standard in a case interrupted on its coarse mesh would
    resume on the coarse mesh (the resume keeps it): refused, with nothing
    changed; the same -mesh, or none, resumes."""
    from granularfoam.sweep import before_allrun, main
    v = Variant("c")
    for name, mesh in (("other", "standard"), ("same", "coarse"), ("none", None)):
        case = _fake_case(tmp_path / name, v, "killed")
        (case / "geometry.json").write_text(json.dumps(
            {"resolution": {"n_radial": 15, "name": "coarse"}}))
        if name == "other":
            with pytest.raises(ValueError, match=r"interrupted on its coarse mesh "
                                                 r"\(geometry\.json\), which a resume keeps: "
                                                 r"-mesh standard would be ignored"):
                before_allrun(case, mesh)
            assert main(["--before-allrun", str(case), "--mesh", mesh]) == 1
            assert (case / "log.granularPimpleFoam.run").exists()    # left as it was
        else:
            assert before_allrun(case, mesh).startswith(f"resuming {case.resolve()}")


def test_tutorial_allrun_refuses_a_finished_case_and_a_misspelt_mesh(tmp_path):
    """The silo tutorial's Allrun, run again in a case that ran to its end,
    stops with the reason (it had exited 0, doing nothing); a misspelt -mesh
    is named at once (it had been only in log.granularfoam-mesh)."""
    case = tmp_path / "silo"
    shutil.copytree(REPO / "tutorials" / "granularPimpleFoam" / "silo", case)
    proc = subprocess.run(["./Allrun", "-mesh", "standrd"], cwd=case,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "Allrun: -mesh standrd: not one of coarse, standard, fine" in proc.stderr
    assert not list(case.glob("log.*"))
    (case / "log.granularPimpleFoam").write_text("End\n")
    proc = subprocess.run(["./Allrun"], cwd=case, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1
    assert "has run to its end before (log.granularPimpleFoam): ./Allclean it " \
        "first" in proc.stderr
    assert sorted(p.name for p in case.glob("log.*")) == ["log.granularPimpleFoam"]


def _fake_allrun(case, text="Time = 30\nEnd\n"):
    """An Allrun that records its call and finishes the case as Allrun does."""
    allrun = case / "Allrun"
    allrun.write_text("#!/bin/sh\necho \"$@\" >> calls\n"
                      f"printf '{text}' > log.granularPimpleFoam.run\n"
                      "cp log.granularPimpleFoam.run log.granularPimpleFoam\n")
    allrun.chmod(0o755)


def test_finished_case_is_kept_and_half_finished_one_resumed(tmp_path):
    v = Variant("c", parameters={"mu": 0.2})
    done = _fake_case(tmp_path / "a", v, "finished")
    before = {p: p.stat().st_mtime_ns for p in done.rglob("*") if p.is_file()}
    said = []
    assert run_variant(v, tmp_path / "a", say=said.append) == done
    assert said == ["  c: finished before, kept"]
    after = {p: p.stat().st_mtime_ns for p in done.rglob("*") if p.is_file()
             if p.name != sweep.LOCK_FILE}
    assert after == before                       # nothing rewritten, nothing rerun
    half = _fake_case(tmp_path / "b", v, "killed")
    _fake_allrun(half)
    said = []
    run_variant(v, tmp_path / "b", say=said.append, poll=0.05)
    assert said[0].startswith("  c: resuming (restart from t = 20; "
                              "log.granularPimpleFoam.run kept as "
                              "log.granularPimpleFoam.run.1)")
    assert (half / "calls").read_text() == "-mesh coarse -np 1\n"
    assert case_state(half) == "finished"
    assert (half / "20").is_dir()                # the writes are kept


def test_a_case_set_up_for_other_settings_is_not_reused(tmp_path):
    v = Variant("c", parameters={"mu": 0.2})
    case = _fake_case(tmp_path, v, "finished")
    with pytest.raises(ValueError, match="was set up for other settings"):
        run_variant(Variant("c", parameters={"mu": 0.25}), tmp_path, say=lambda t: None)
    # the same variant, set up from another version of the tutorial
    spec = json.loads((case / sweep.SPEC_FILE).read_text())
    (case / sweep.SPEC_FILE).write_text(json.dumps({**spec, "template": "0123"}))
    with pytest.raises(ValueError, match="was set up for another version of the tutorial"):
        run_variant(v, tmp_path, say=lambda t: None)
    # a folder recorded before the fingerprint was (no "template") is accepted
    spec.pop("template")
    (case / sweep.SPEC_FILE).write_text(json.dumps(spec))
    assert run_variant(v, tmp_path, say=lambda t: None) == case


def test_failed_allrun_is_an_error_and_the_case_stays_resumable(tmp_path):
    v = Variant("c")
    case = _fake_case(tmp_path, v, "killed")
    (case / "Allrun").write_text("#!/bin/sh\necho 'Time = 22' > log.granularPimpleFoam.run\n"
                                 "exit 1\n")
    (case / "Allrun").chmod(0o755)
    with pytest.raises(RuntimeError, match=r"c: ./Allrun failed \(exit 1\)"):
        run_variant(v, tmp_path, say=lambda t: None, poll=0.05)
    assert case_state(case) == "partial"


def test_a_case_locked_by_another_process_is_waited_for(tmp_path):
    """A solver left running by a killed sweep holds the case's lock: the next
    sweep waits for it instead of running a second solver in the case."""
    v = Variant("c")
    case = _fake_case(tmp_path, v, "finished")
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import fcntl, os, sys, time\n"
         f"fd = os.open({str(case / sweep.LOCK_FILE)!r}, os.O_RDWR | os.O_CREAT)\n"
         "fcntl.flock(fd, fcntl.LOCK_EX)\n"
         "os.write(fd, b'pid %d, Allrun' % os.getpid())\n"
         "print('locked', flush=True)\ntime.sleep(1.5)\n"],
        stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "locked"
    said = []
    t0 = time.monotonic()
    run_variant(v, tmp_path, say=said.append)
    assert time.monotonic() - t0 > 0.5
    assert said[0] == f"c: still being run by another process (pid {holder.pid}, " \
                      "Allrun); waiting for it to end"
    assert said[1] == "  c: finished before, kept"
    holder.wait()


# --- atomic writes ---------------------------------------------------------------

def _rows():
    plan = study.Plan([PlanItem("mu", 0.1, "mu-0.1"), PlanItem("mu", 0.2, "mu-0.2"),
                       PlanItem("mu", 0.6, "mu-0.6"),
                       PlanItem("transient", 10, "vout-0.01", 10.0)], [], "coarse",
                      dict(study.STUDIES))
    analyses = {
        "mu-0.1": {"time": "420.5", "steady_time": 420.5, "phi": 30.123456,
                   "phi_err": 0.3, "phi_w_bin": 10.0, "phi_w_hopper": 12.0, "K": 0.98,
                   "sigma_n_bin_max": 7357.04, "sigma_n_peak": 8000.0, "z_peak": 0.94,
                   "shear_band": {"width_dp": 12.5}, "snapshots": {}},
        "mu-0.2": RuntimeError("./Allrun failed"),
        "mu-0.6": {"time": "380.5", "steady_time": 380.5, "phi": 89.0, "phi_err": 99.8,
                   "phi_w_bin": 33.6, "phi_w_hopper": 34.3, "at_bound": ["phi"],
                   "snapshots": {}},
        "vout-0.01": {"time": "920.5", "snapshots": {"10": {"error": "no table"}}},
    }
    return result_rows(plan, analyses)


def test_result_rows():
    rows = _rows()
    assert [r["study"] for r in rows] == ["mu", "mu", "mu", "transient"]
    assert rows[0]["phi"] == "30.12" and rows[0]["shear_band_width_dp"] == "12.5"
    assert rows[0]["sigma_n_bin_max"] == "7357" and rows[0]["mesh"] == "coarse"
    assert rows[0]["note"] == ""
    assert rows[1]["note"] == "failed: ./Allrun failed" and rows[1]["phi"] == ""
    assert rows[2]["phi"] == "89" and rows[2]["note"] == "phi at the fit's bound"
    assert rows[3]["note"] == "no table"


def test_fitted_angles_on_the_search_box_are_flagged():
    ok = {"phi": 28.6, "phi_w_bin": 18.2, "phi_w_hopper": 19.2}
    assert at_bound(ok) == []
    assert at_bound({**ok, "phi": 89.0}) == ["phi"]
    assert at_bound({**ok, "phi_w_bin": 1e-3}) == ["phi_w_bin"]
    assert at_bound({**ok, "phi_w_hopper": 0.9999 * 28.6}) == ["phi_w_hopper"]


def test_results_csv_is_written_atomically(tmp_path, monkeypatch):
    path = tmp_path / "results.csv"
    write_results_csv(_rows(), path)
    text = path.read_text()
    got = list(csv.DictReader(text.splitlines()))
    assert [r["value"] for r in got] == ["0.1", "0.2", "0.6", "10"]
    assert tuple(got[0]) == study.COLUMNS
    # a write that dies before the rename (a kill, a full disk) leaves the old file

    def die(src, dst):
        raise OSError("killed")

    monkeypatch.setattr(sweep.os, "replace", die)
    with pytest.raises(OSError):
        write_results_csv(_rows()[:1], path)
    assert path.read_text() == text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv"]


def test_write_atomic_never_shows_a_partial_file(tmp_path):
    path = write_atomic(tmp_path / "a" / "b.json", "1" * 100000)
    assert path.read_text() == "1" * 100000
    write_atomic(path, b"2")
    assert path.read_bytes() == b"2" and len(list(path.parent.iterdir())) == 1


def test_profile_table_in_the_function_object_format(tmp_path):
    base = tmp_path / "postProcessing" / "wallStress" / "440.5"
    base.mkdir(parents=True)
    head = "# x y z sigma_n tau_w mu_w area\n"
    (base / "hopperWall.dat").write_text(head + "0.05 0 0.01 500 100 0.2 1e-5\n"
                                         "0.1 0 0.5 2000 400 0.2 1e-5\n")
    (base / "binWall.dat").write_text(head + "0.2 0 1.01 3000 900 0.3 4e-4\n")
    out = write_profile_table(tmp_path, "440.5", tmp_path / "p" / "mu-0.1.dat",
                              "study mu, value 0.1")
    lines = out.read_text().splitlines()
    assert lines[0] == "# study mu, value 0.1" and lines[2] == head.strip()
    t = read_table(out)
    assert list(t["z"]) == [0.01, 0.5, 1.01] and list(t["sigma_n"]) == [500, 2000, 3000]


# --- the shear band width ----------------------------------------------------------

R = 0.2
#: the radii of the coarse mesh's cell centres at mid-bin [m]
COARSE_R = np.array([0.01813, 0.04078, 0.06360, 0.08456, 0.10362, 0.12091, 0.13658,
                     0.15077, 0.16362, 0.17525, 0.18578, 0.19531])


def _expected_width(w, fraction=0.1):
    """The definition, solved on the continuous profile w(r)."""
    r0 = COARSE_R[0]

    def d(r):
        return 1 - w(r) / w(r0)

    return R - brentq(lambda r: d(r) - fraction * d(R), r0, R, xtol=1e-14)


@pytest.mark.parametrize("ell", [0.003, 0.006, 0.01])
@pytest.mark.parametrize("slip", [0.0, 0.5])
def test_shear_band_width_of_an_exponential_band(ell, slip):
    """w = W (1 - a exp(-(R - r)/ell)): the width is ell ln 10 for the 10%
    edge, on the coarse mesh's points as on a fine sampling."""
    a = 1 - slip

    def w(r):
        return 0.004 * (1 - a * np.exp(-(R - r) / ell))

    expected = _expected_width(w)
    assert expected == pytest.approx(ell * math.log(10), rel=1e-6)
    fine = np.linspace(0.0, R, 2001)[:-1]
    for r in (COARSE_R, fine):
        assert shear_band_width(r, w(r), R, w_wall=float(w(R))) == \
            pytest.approx(expected, rel=1e-6)
    # the wall value extrapolated when not given: close, on a fine sampling
    assert shear_band_width(fine, w(fine), R) == pytest.approx(expected, rel=0.01)


def test_shear_band_width_of_a_parabolic_band():
    """Another shape: log-linear interpolation between the coarse points
    (10-12 mm apart there) is within 2 mm of the definition."""
    delta = 0.04

    def w(r):
        x = np.clip((R - r) / delta, 0, 1)
        return 0.004 * (1 - 0.8 * (1 - x) ** 2)

    expected = _expected_width(w)
    assert expected == pytest.approx(delta * (1 - math.sqrt(0.1)), rel=1e-9)
    got = shear_band_width(COARSE_R, w(COARSE_R), R, w_wall=float(w(R)))
    assert abs(got - expected) < 0.002
    fine = np.linspace(0, R, 4001)[:-1]
    assert shear_band_width(fine, w(fine), R, w_wall=float(w(R))) == \
        pytest.approx(expected, rel=1e-3)


def test_shear_band_width_edge_cases():
    r = COARSE_R
    assert math.isnan(shear_band_width(r, np.full(r.size, 0.004), R, w_wall=0.004))
    # the deficit never falls to 10%: the band fills the bin, no plug
    assert math.isnan(shear_band_width(r, 0.004 * (1 - r / R * 0.5), R, w_wall=0.002))
    with pytest.raises(ValueError):
        shear_band_width([0.1], [0.004], R)


def test_figures_of_both_wall_variants():
    """A sweep figure shows each variant: one stress panel per variant with
    the same limits, and the angles of both variants in one plot."""
    from granularfoam.study_plots import plot_angles_by_variant, plot_profiles_by_variant
    z = np.linspace(0, 2.5, 20)
    fig = plot_profiles_by_variant({"insulated": [("0.3", z, 3000 + 0 * z)],
                                    "slipWork (alpha 0.1)": [("0.3", z, 6000 + 0 * z)]},
                                   parameter="mu", hopper_height=1.0)
    a, b = fig.axes[:2]
    assert a.get_xlim() == b.get_xlim() and a.get_xlim()[1] >= 6.0
    rows = [{"phi": 28.0, "phi_w_bin": 18.0, "phi_w_hopper": 19.0},
            {"phi": 25.0, "phi_w_bin": 11.0, "phi_w_hopper": 8.0, "at_bound": ["phi"]}]
    fig = plot_angles_by_variant({"insulated": ([0.3], rows[:1]),
                                  "slipWork": ([0.3], rows[1:])}, "mu", "t", tan_vs_mu=True)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert r"$\phi_w$ bin, slipWork" in labels and r"$\phi$, insulated" in labels
    # slipWork's phi is on the fit's bound: left out
    ydata = {l.get_label(): list(l.get_ydata()) for l in fig.axes[0].get_lines()
             if not l.get_label().startswith("_")}
    assert ydata.get(r"$\phi$, slipWork", []) == []


def test_tables_give_the_results_csv_numbers(tmp_path):
    """tables.md: every sweep row of results.csv, rounded, with the fits that
    ended on their bound and the runs that failed marked."""
    from granularfoam import study_tables
    plan = make_plan(parse_studies(["mu", "transient"], ["mu=0.3,0.6"]),
                     walls=("insulated", "slipWork"), alpha=0.2)
    rows = study.result_rows(plan, {})
    ref = next(r for r in rows if r["case"] == "reference")
    ref.update(phi="28.32", phi_w_bin="17.84", phi_w_hopper="19.51", sigma_n_bin_max="3349.3",
               sigma_n_peak="3818.2", steady_time="540", note="phi at the fit's bound")
    text = study_tables.tables(rows)
    assert "| 0.3 | insulated | 28.3 (bound) | 17.8 | 19.5 | 3349 | 3818 | steady |" in text
    assert "| 0.6 | slipWork | - | - | - | - | - | not run |" in text
    assert "## Fig. 12" in text and "## Figs. 8-9" not in text
    path = tmp_path / "results.csv"
    study.write_results_csv(rows, path)
    assert study_tables.tables(study_tables.read_rows(path)) == text
