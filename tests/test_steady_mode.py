# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The steady mode (./Allrun -steady, granularfoam-run --steady): from rest on
the coarse silo it reaches the transient's steady state, serially and on 2
ranks, and its bad settings are named in the error.

The transient's steady profile and the steady mode's are compared with a
tight steady criterion (granularSteadyState tolerance 1e-5) for both: with the default
1e-3 each stops about 1e-3 of the peak short of the converged state (a
different way), which would hide what is compared here, the fixed point.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import REPO, foam
from granularfoam import checks
from granularfoam.run import RunError, check_steady_mode
from granularfoam.study import make_plan, parse_studies
from granularfoam.sweep import Variant
from granularfoam.verify import profile_difference

TUTORIAL = REPO / "tutorials" / "granularPimpleFoam" / "silo"
TIGHT = "1e-5"
DICTS = ("controlDict", "fvSchemes", "fvSolution")


def _tutorial(dest: Path, name: str) -> Path:
    case = dest / name
    shutil.copytree(TUTORIAL, case)
    foam(["./Allclean"], case, log="log.Allclean")
    foam(["foamDictionary", "-entry",
          "functions/steadyState/conditions/steadyDischarge/tolerance", "-set",
          TIGHT, "system/controlDict"], case, log="log.foamDictionary")
    return case


def _run(dest: Path, name: str, *args: str) -> Path:
    case = _tutorial(dest, name)
    before = {d: (case / "system" / d).read_bytes() for d in DICTS}
    foam(["./Allrun", "-mesh", "coarse", *args], case, log="log.Allrun", timeout=1200)
    # the transient's dictionaries are back after a steady run
    assert {d: (case / "system" / d).read_bytes() for d in DICTS} == before
    assert not list((case / "system").glob("*.transient"))
    return case


@pytest.fixture(scope="module")
def transient(tmp_path_factory) -> Path:
    return _run(tmp_path_factory.mktemp("steady"), "transient")


@pytest.fixture(scope="module")
def steady(tmp_path_factory) -> Path:
    return _run(tmp_path_factory.mktemp("steady"), "steady", "-steady")


def test_steady_mode_reaches_the_transients_steady_state(transient, steady):
    ts = checks.steady_time(steady)
    assert ts is not None, "the steady mode never met the steady criterion"
    assert checks.steady_time(transient) is not None
    diff = profile_difference(steady, transient)
    assert diff < 1e-4, diff
    # the tutorial's steady mode extrapolates (PIMPLE extrapolation): the
    # comparison above is of an iteration that jumped at least once
    log = (steady / "log.granularPimpleFoam").read_text()
    assert "times the last change" in log, "the steady mode never extrapolated"
    fb = checks.force_balance(steady)
    assert abs(fb["residual"]) < 0.01, fb


def test_steady_mode_writes_the_age_of_the_final_flow(steady):
    """The age is solved every 5 iterations in the steady mode
    (controlDict.steady), on the iteration that meets the steady criterion
    too, before steadyState writes the fields: solved once more after the
    write (runTimeControl's last pass), it starts from a residual at its
    solver's tolerance."""
    log = (steady / "log.granularPimpleFoam").read_text()
    assert log.count("Solving for age") < 0.3 * log.count("\nTime = ")
    after = log.split("steady state reached", 1)[1]
    line = next(l for l in after.splitlines() if "Solving for age" in l)
    initial = float(re.search(r"Initial residual = ([^,]+),", line).group(1))
    assert initial < 1e-9, line


def test_steady_mode_on_two_ranks(transient, tmp_path):
    case = _run(tmp_path, "steady-np2", "-steady", "-np", "2")
    assert checks.steady_time(case) is not None
    assert profile_difference(case, transient) < 1e-4


def _steady_files(tmp_path: Path) -> Path:
    case = tmp_path / "case"
    (case / "system").mkdir(parents=True)
    for f in TUTORIAL.glob("system/*"):
        shutil.copy2(f, case / "system" / f.name)
    return case


def test_check_steady_mode_accepts_the_tutorial(tmp_path):
    check_steady_mode(_steady_files(tmp_path))


def test_steady_dictionaries_whatever_the_callers_directory(tmp_path, monkeypatch):
    """The expanded steady dictionaries are pure dictionaries: OpenFOAM's
    warnings (e.g. 'PWD is not the cwd()' when the caller's PWD is elsewhere)
    go to stderr, not into controlDict."""
    from foamlib import FoamFile
    from granularfoam.run import steady_dictionaries
    case = _steady_files(tmp_path)
    monkeypatch.setenv("PWD", "/")
    before = {d: (case / "system" / d).read_bytes() for d in DICTS}
    with steady_dictionaries(case):
        ctrl = FoamFile(case / "system" / "controlDict")
        assert ctrl["application"] == "granularPimpleFoam" and ctrl["deltaT"] == 1
        text = (case / "system" / "controlDict").read_text()
        assert "FOAM Warning" not in text
    assert {d: (case / "system" / d).read_bytes() for d in DICTS} == before


@pytest.mark.parametrize("edit, words", [
    (("fvSchemes.steady", None), ["fvSchemes.steady", "missing"]),
    (("fvSchemes.steady", "ddtSchemes      { default steadyState; }",
      "ddtSchemes      { default Euler; }"), ["fvSchemes.steady", "steadyState"]),
    (("controlDict.steady", "purgeWrite      2;",
      "purgeWrite      2;\nfunctions { steadyState { conditions { steadyDischarge "
      "{ tolerance 0; } } } }"),
     ["controlDict.steady", "granularSteadyState tolerance 0", "> 0"]),
    (("controlDict.steady", "purgeWrite      2;",
      "purgeWrite      2;\nfunctions { steadyState { conditions { steadyDischarge "
      "{ active false; } } } }"),
     ["controlDict.steady", "active false"]),
])
def test_bad_steady_settings_are_named(tmp_path, edit, words):
    case = _steady_files(tmp_path)
    path = case / "system" / edit[0]
    if edit[1] is None:
        path.unlink()
    else:
        text = path.read_text()
        assert edit[1] in text
        path.write_text(text.replace(edit[1], edit[2]))
    with pytest.raises(RunError) as e:
        check_steady_mode(case)
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    # granularfoam-run --steady says the same and exits non-zero, the
    # transient's dictionaries untouched
    before = {d: (case / "system" / d).read_bytes() for d in DICTS}
    proc = subprocess.run(["granularfoam-run", "--steady", "--quiet", str(case)],
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert all(w in proc.stderr for w in words), proc.stderr
    assert {d: (case / "system" / d).read_bytes() for d in DICTS} == before


def test_allrun_steady_without_its_dictionaries(tmp_path):
    case = _tutorial(tmp_path, "silo")
    (case / "system" / "fvSolution.steady").unlink()
    proc = foam(["./Allrun", "-mesh", "coarse", "-steady"], case, log="log.Allrun",
                check=False)
    assert proc.returncode != 0
    assert "system/fvSolution.steady" in proc.stdout
    assert not (case / "log.granularPimpleFoam.run").exists()


def test_study_plan_steady_but_the_transient():
    """granularfoam-study --steady: every steady result by the steady mode;
    the transient's snapshots from a transient case of their own, run only
    to the last snapshot; a transient case's record (variant.json) is as
    before the steady mode."""
    plan = make_plan(parse_studies(["all"]), "standard", steady=True)
    transient = {it.case for it in plan.items if it.study == "transient"}
    assert len(transient) == 1
    name = transient.pop()
    assert name.endswith("-transient")
    times = [it.time for it in plan.items if it.case == name]
    for v in plan.variants:
        assert v.steady == (v.name != name), v.name
        if v.name == name:
            assert float(v.control["endTime"]) == max(times)
    steady_cases = {it.case for it in plan.items if it.study != "transient"}
    assert name not in steady_cases and name.removesuffix("-transient") in steady_cases
    assert "steady" not in Variant("x").spec()
    assert Variant("x", steady=True).spec()["steady"] is True
    assert not any(v.steady for v in make_plan(parse_studies(["all"]), "standard").variants)
