# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The theta equation's transport terms assembled in one pass
(src/granularTransportModels/granularModel/granularModelThetaTransport.C) when
fvSchemes selects the silo's schemes: the same matrix as fvSchemes' operators,
on the coarse silo (wedge, zoneAverage top, slip-work walls), serially, on 2
ranks (processor patches) and in the steady mode; other schemes take the
operators.  The tests of the physics (plane shear, the developed flow, the
steady mode) run through whichever path their fvSchemes select: the
tutorials' the assembled one, tests/cases' the operators."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamCase, FoamFile

from conftest import REPO, foam, mpirun
from granularfoam.run import STEADY_DICTS, _expand

TUTORIAL = REPO / "tutorials" / "granularPimpleFoam" / "silo"
ASSEMBLED = "theta equation: assembled in one pass"
OPERATORS = "theta equation: the fvSchemes operators"
COMPARED = re.compile(r"theta equation: assembled against the fvSchemes operators:"
                      r" coefficients (\S+) sources (\S+)")
LAPLACIAN = "laplacian(thetaDiffusivity,theta)"


def _silo(dest: Path, steady: bool = False, debug: bool = True) -> Path:
    """The coarse silo tutorial from rest, 10 steps (dt 2 s) or 10 steady
    iterations, no function objects; with the granularModel debug switch."""
    case = dest / "silo"
    shutil.copytree(TUTORIAL, case)
    foam(["./Allclean"], case, log="log.Allclean")
    foam(["granularfoam-mesh", ".", "--resolution", "coarse"], case, log="log.mesh")
    shutil.copytree(case / "0.orig", case / "0")
    if steady:
        # the expanded steady dictionaries in place, as the Allrun's -steady
        for name in STEADY_DICTS:
            (case / "system" / name).write_text(_expand(case / "system" / f"{name}.steady"))
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["startFrom"] = "startTime"
        cd["startTime"] = 0
        cd["endTime"] = 10 if steady else 20
        cd["deltaT"] = 1 if steady else 2
        cd["adjustTimeStep"] = False
        cd["writeControl"] = "timeStep"
        cd["writeInterval"] = 10
        if "functions" in cd:
            del cd["functions"]
        if debug:
            cd["DebugSwitches"] = {"granularModel": 1}
    return case


def _set_scheme(case: Path, entry: str, scheme: str) -> None:
    """Set the fvSchemes entry (a line of its own in the tutorial's fvSchemes)."""
    path = case / "system" / "fvSchemes"
    text, n = re.subn(rf"^(\s*){re.escape(entry)}\s+[^;]*;", rf"\g<1>{entry} {scheme};",
                      path.read_text(), flags=re.M)
    assert n == 1, entry
    path.write_text(text)


def _compared(log: str) -> list[tuple[float, float]]:
    return [(float(a), float(b)) for a, b in COMPARED.findall(log)]


def _assert_same_matrix(log: str, solves: int) -> None:
    assert ASSEMBLED in log and OPERATORS not in log
    diffs = _compared(log)
    assert len(diffs) == solves, len(diffs)
    worst = max(max(d) for d in diffs)
    assert worst <= 1e-14, worst


def test_assembled_equals_the_operators_serial(tmp_path):
    case = _silo(tmp_path)
    proc = foam("granularPimpleFoam", case)
    _assert_same_matrix(proc.stdout, 10*20)      # 10 steps of 20 outer correctors


def test_assembled_equals_the_operators_on_2_ranks(tmp_path):
    case = _silo(tmp_path)
    foam(["foamDictionary", "-entry", "numberOfSubdomains", "-set", "2",
          "system/decomposeParDict"], case, log="log.foamDictionary")
    foam(["decomposePar", "-force"], case)
    proc = mpirun(2, "granularPimpleFoam", case)
    _assert_same_matrix(proc.stdout, 10*20)
    # processor patches are among the boundaries compared
    assert "procBoundary0to1" in (case / "processor0" / "constant" / "polyMesh"
                                  / "boundary").read_text()


def test_assembled_equals_the_operators_in_the_steady_mode(tmp_path):
    case = _silo(tmp_path, steady=True)
    assert FoamFile(case / "system" / "fvSchemes")["ddtSchemes"]["default"] == "steadyState"
    proc = foam("granularPimpleFoam", case)
    _assert_same_matrix(proc.stdout, 10)


def test_the_operators_give_the_same_fields(tmp_path):
    """`Gauss linear limited corrected 0` is the uncorrected Laplacian by
    fvSchemes' operators (its correction is multiplied by 0): the run takes
    the operators and ends with the fields of the assembled run, bit for
    bit."""
    fields = {}
    for name, scheme in (("assembled", "Gauss linear uncorrected"),
                         ("operators", "Gauss linear limited corrected 0")):
        case = _silo(tmp_path / name, debug=False)
        _set_scheme(case, LAPLACIAN, scheme)
        log = foam("granularPimpleFoam", case).stdout
        assert (ASSEMBLED if name == "assembled" else OPERATORS) in log
        fields[name] = {f: np.asarray(FoamCase(case)["20"][f].internal_field, dtype=float)
                        for f in ("U", "p_rgh", "theta")}
    assert np.abs(fields["assembled"]["theta"] - 1.5).max() > 1e-3   # theta evolved
    for f in ("U", "p_rgh", "theta"):
        assert np.array_equal(fields["assembled"][f], fields["operators"][f]), f


@pytest.mark.parametrize("entry, scheme", [
    ("div(phi,theta)", "bounded Gauss upwind"),
    ("div(phi,theta)", "Gauss linearUpwind grad(theta)"),
    (LAPLACIAN, "Gauss linear corrected"),
])
def test_other_schemes_take_the_operators(tmp_path, entry, scheme):
    case = _silo(tmp_path, debug=False)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["endTime"] = 2
    _set_scheme(case, entry, scheme)
    log = foam("granularPimpleFoam", case).stdout
    assert OPERATORS in log and ASSEMBLED not in log


def test_an_fvoption_on_theta_still_applies(tmp_path):
    """A source on theta (constant/fvOptions) enters the equation on either
    path; without one, none is assembled."""
    theta = {}
    for name in ("plain", "heated"):
        case = _silo(tmp_path / name, debug=False)
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["endTime"] = 2
            cd["writeInterval"] = 1
        if name == "heated":
            (case / "constant" / "fvOptions").write_text(
                "FoamFile { version 2.0; format ascii; class dictionary; object fvOptions; }\n"
                "heating { type scalarSemiImplicitSource; selectionMode all;"
                " volumeMode specific; injectionRateSuSp { theta (1 0); } }\n")
        log = foam("granularPimpleFoam", case).stdout
        assert ASSEMBLED in log
        theta[name] = np.asarray(FoamCase(case)["2"]["theta"].internal_field, dtype=float)
    assert (theta["heated"] - theta["plain"]).mean() > 0.1
