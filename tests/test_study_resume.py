# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The sweep runner killed mid-sweep: granularfoam-study on a tiny
study (2 cases of the coarse silo cut to 3 s) is SIGKILLed, with its solver,
while the second case runs.  The rerun keeps the finished case as it is,
resumes the other from its last complete write, and ends with the results of
an uninterrupted run.  About a minute."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time

import numpy as np
from foamlib import FoamCase

from granularfoam.runs import last_complete_time
from granularfoam.study import make_plan, parse_studies
from granularfoam.sweep import case_state, run_variant

#: 2 cases, the start-up to 1 s, the run to 3 s, all at dt = 0.1 s
ARGS = ["mu", "--values", "mu=0.25,0.35", "--set", "startupEndTime=1",
        "--set", "startupDeltaT=0.1", "--control", "endTime=3",
        "--control", "deltaT=0.1", "--control", "writeInterval=0.5",
        "-j", "1", "--interval", "1"]
PLAN = make_plan(parse_studies(["mu"], ["mu=0.25,0.35"]),
                 base={"startupEndTime": 1.0, "startupDeltaT": 0.1},
                 control={"endTime": 3, "deltaT": 0.1, "writeInterval": 0.5})
FIRST, SECOND = (v.name for v in PLAN.variants)


def _study(work, out, **kw):
    cmd = [sys.executable, "-m", "granularfoam.study", *ARGS,
           "--workdir", str(work), "--output", str(out)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, **kw)


def _files(case):
    return {p.relative_to(case): (p.stat().st_ino, p.stat().st_mtime_ns)
            for p in case.rglob("*") if p.is_file()}


def test_killed_sweep_resumes_without_redoing_finished_cases(tmp_path):
    work, out = tmp_path / "work", tmp_path / "out"
    cases = work / "coarse"
    proc = _study(work, out, start_new_session=True)
    # kill the sweep and everything it started once the second case has
    # written t = 1.5 (past its start-up)
    t0 = time.monotonic()
    try:
        while True:
            assert proc.poll() is None, proc.stdout.read()
            assert time.monotonic() - t0 < 600, "the sweep did not get there"
            if (case_state(cases / FIRST) == "finished"
                    and (cases / SECOND / "log.granularPimpleFoam.run").is_file()
                    and (cases / SECOND / "1.5").is_dir()):
                break
            time.sleep(0.2)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    time.sleep(0.5)
    assert case_state(cases / SECOND) == "partial"
    first = _files(cases / FIRST)
    assert not (out / "results.csv").exists()

    rerun = _study(work, out)
    text, _ = rerun.communicate(timeout=600)
    assert rerun.returncode == 0, text
    assert f"  {FIRST}: finished before, kept" in text
    assert f"  {SECOND}: resuming (restart from t = " in text
    # the finished case: not one of its files rewritten (the analysis adds some)
    now = _files(cases / FIRST)
    assert [k for k, v in first.items() if now.get(k) != v] == []
    # the resumed case: its interrupted run's log is kept, it ends at 3 s
    second = cases / SECOND
    assert (second / "log.granularPimpleFoam.run.1").is_file()
    assert last_complete_time(second) == "3"
    rows = list(csv.DictReader((out / "results.csv").read_text().splitlines()))
    assert [(r["value"], r["case"], r["time"]) for r in rows] == \
        [("0.25", FIRST, "3"), ("0.35", SECOND, "3")]
    assert all(r["phi"] and r["sigma_n_peak"] for r in rows), rows
    assert (out / "profiles" / "insulated" / "mu-0.35.dat").is_file()
    assert all(r["variant"] == "insulated" for r in rows)

    # the resumed case ends as an uninterrupted run of it
    ref = run_variant(PLAN.variant(SECOND), tmp_path / "uninterrupted",
                      say=lambda t: None)
    for field in ("U", "p", "theta"):
        a = np.asarray(FoamCase(second)["3"][field].internal_field, dtype=float)
        b = np.asarray(FoamCase(ref)["3"][field].internal_field, dtype=float)
        assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max(), field


def test_ctrl_c_says_interrupted_not_failed(tmp_path):
    """Ctrl-C (SIGINT to the study's process group) while the first case
    runs: exit 130 and "interrupted ... resumes", not "FAILED" and a
    Python traceback."""
    work, out = tmp_path / "work", tmp_path / "out"
    cases = work / "coarse"
    proc = _study(work, out, start_new_session=True)
    t0 = time.monotonic()
    try:
        while not (cases / FIRST / "0.5").is_dir():
            assert proc.poll() is None, proc.stdout.read()
            assert time.monotonic() - t0 < 600, "the first case did not get there"
            time.sleep(0.2)
    finally:
        os.killpg(proc.pid, signal.SIGINT)
    text, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, text
    assert f"  {FIRST}: interrupted (signal 2); the same command resumes it" in text
    assert "granularfoam-study: interrupted; the finished cases are kept" in text
    assert "FAILED" not in text and "Traceback" not in text, text
