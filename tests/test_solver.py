# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""granularPimpleFoam: hydrostatics, the theta equation, the viscosity law,
plane shear against an independent 1-D solution, operator exactness
(applications/test/checkOperators, built with the solver's rules), serial = parallel.  (Issue: foundation.)"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamCase, FoamFile

from conftest import copy_case, foam, mpirun
from granular_bvp import ShearLayer, solve_shear_layer, theta_diffusion_amplitude

MESHES = ["box", "hopper", "wedge"]


def _field(case: Path, time: str | float, name: str) -> np.ndarray:
    f = FoamCase(case)[time][name].internal_field
    return np.asarray(f, dtype=float)


def _cell_centres(case: Path, time: str) -> np.ndarray:
    foam(["postProcess", "-func", "writeCellCentres", "-time", time], case)
    return _field(case, time, "C")


def _column(tmp_path: Path, mesh: str) -> Path:
    case = copy_case("column", tmp_path)
    shutil.copy(case / "system" / f"blockMeshDict.{mesh}", case / "system" / "blockMeshDict")
    foam("blockMesh", case)
    return case


@pytest.mark.parametrize("mesh", MESHES)
def test_operator_exactness(tmp_path, mesh):
    """checkOperators (the platform test application) on box/hopper/wedge meshes."""
    case = _column(tmp_path, mesh)
    out = foam("checkOperators", case).stdout
    rows = re.findall(r"^\s+(\S.*?)\s+(required|info)\s*([-+0-9.eE]+)\s+(ok|FAILED)$",
                      out, re.M)
    required = [r for r in rows if r[1] == "required"]
    assert len(required) == 6, out
    for name, _, err, status in required:
        assert float(err) < 1e-9 and status == "ok", f"{mesh}: {name} error {err}"
    assert "all required checks exact" in out


@pytest.mark.parametrize("mesh", MESHES)
def test_hydrostatic_rest(tmp_path, mesh):
    """A closed column at rest stays at rest (|U| < 1e-10 after 100 steps),
    and p = g*depth to 1e-8 relative (p = 0 at the top, hRef = 1 m)."""
    case = _column(tmp_path, mesh)
    foam("granularPimpleFoam", case)
    t = "10"
    U = np.atleast_2d(_field(case, t, "U"))
    assert np.abs(U).max() < 1e-10
    C = _cell_centres(case, t)
    p = _field(case, t, "p")
    p_exact = 9.81 * (1.0 - C[:, 2])
    assert np.abs(p - p_exact).max() / p_exact.max() < 1e-8
    assert np.abs(p / p_exact - 1).max() < 1e-8


def _shear_case(tmp_path: Path) -> Path:
    case = copy_case("shear1d", tmp_path)
    foam("blockMesh", case)
    return case


def test_viscosity_law_cell_by_cell(tmp_path):
    """The written nu equals min(dp^2 eta0 exp(thetaStar/theta), nuMax) cell by
    cell to 1e-10, with the cap active in part of the domain."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp["exponentialCoeffs"]["nuMax"] = 1.5e-4   # dp^2 eta0 = 1e-4
    y = np.linspace(0.05 / 80, 0.05 - 0.05 / 80, 40)
    with FoamFile(case / "0" / "theta") as th:
        th["internalField"] = 1.0 + 2.0 * np.sin(np.pi * y / 0.05)
        th["boundaryField"]["bottom"]["value"] = 1.0
        th["boundaryField"]["top"]["value"] = 1.0
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["endTime"] = 1.0
        cd["writeInterval"] = 1.0
    foam("granularPimpleFoam", case)
    theta = _field(case, "1", "theta")
    nu = _field(case, "1", "nu")
    expected = np.minimum(0.01**2 * 1.0 * np.exp(1.0 / theta), 1.5e-4)
    capped = expected >= 1.5e-4
    assert 0 < capped.sum() < capped.size, "the cap must be active in part of the layer"
    assert np.abs(nu / expected - 1).max() < 1e-10


def test_theta_diffusion_analytic(tmp_path):
    """No shear: (3/2) dtheta/dt = dp^2 k' laplacian(theta).  A sine mode
    decays at rate dp^2 k' pi^2/(1.5 H^2); checks the 3/2 and the diffusivity."""
    case = _shear_case(tmp_path)
    H, N, A0, T = 0.05, 40, 0.5, 2.0
    y = (np.arange(N) + 0.5) * H / N
    with FoamFile(case / "0" / "theta") as th:
        th["internalField"] = 1.0 + A0 * np.sin(np.pi * y / H)
        th["boundaryField"]["bottom"]["value"] = 1.0
        th["boundaryField"]["top"]["value"] = 1.0
    with FoamFile(case / "0" / "U") as U:
        U["boundaryField"]["top"] = {"type": "noSlip"}
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["endTime"] = T
        cd["deltaT"] = 0.002
        cd["writeInterval"] = T
    with FoamFile(case / "system" / "fvSchemes") as fs:
        fs["ddtSchemes"]["default"] = ("CrankNicolson", 0.9)
    foam("granularPimpleFoam", case)
    theta = _field(case, "2", "theta")
    A = np.sum((theta - 1.0) * np.sin(np.pi * y / H)) * 2 / N
    A_exact = theta_diffusion_amplitude(A0, T, H, 0.01, 1.0)
    # the decay itself is 41% over the run; the discrete error is ~1e-3
    assert A_exact / A0 < 0.7
    assert abs(A / A_exact - 1) < 3e-3, (A, A_exact)


SHEAR = ShearLayer(H=0.05, V=0.5, p0=0.005, theta_w=0.5, dp=0.01, kPrime=1.0,
                   mu=0.3, eta0=1.0, thetaStar=1.0, nuMax=1e4)


@pytest.mark.parametrize("linearised", [False, True],
                         ids=["explicit-heating", "linearised-heating"])
def test_plane_shear_against_bvp(tmp_path, linearised):
    """Steady plane shear: U and theta within 1% of scipy's solve_bvp of the
    same 1-D equations, with the shear heating explicit or Newton-linearised
    in theta (the linearisation changes the iteration, not the solution)."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["endTime"] = 400
        cd["writeInterval"] = 400
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp["linearisedHeating"] = linearised
    foam("granularPimpleFoam", case)
    U = _field(case, "400", "U")
    theta = _field(case, "400", "theta")
    N = theta.size
    y = (np.arange(N) + 0.5) * SHEAR.H / N
    sol = solve_shear_layer(SHEAR)
    u_ref, th_ref = sol.sol(y)[0], sol.sol(y)[1]
    # the layer is really heated: theta rises 20% above the walls
    assert th_ref.max() > 1.2 * SHEAR.theta_w
    assert np.abs(U[:, 0] - u_ref).max() / SHEAR.V < 0.01
    assert np.abs(theta / th_ref - 1).max() < 0.01
    assert np.abs(U[:, 1]).max() < 1e-10 * SHEAR.V


def test_linearised_heating_keeps_the_steady_state_where_nu_is_capped(tmp_path):
    """With nuMax low enough that the cold layers next to the walls sit at the
    cap, the Newton-linearised heating (which uses the exponential's
    derivative there too) reaches the same steady state as the explicit
    heating: its two terms cancel at convergence."""
    nu_max = 6e-4                      # dp^2 eta0 exp(thetaStar/theta): theta < 0.56 capped
    results = {}
    for linearised in (False, True):
        case = _shear_case(tmp_path / str(linearised))
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["endTime"] = 400
            cd["writeInterval"] = 400
        with FoamFile(case / "constant" / "transportProperties") as tp:
            tp["linearisedHeating"] = linearised
            tp["exponentialCoeffs"]["nuMax"] = nu_max
        foam("granularPimpleFoam", case)
        results[linearised] = (_field(case, "400", "U")[:, 0],
                               _field(case, "400", "theta"), _field(case, "400", "nu"))
    (u0, th0, nu0), (u1, th1, nu1) = results[False], results[True]
    capped = nu1 >= nu_max * (1 - 1e-12)
    assert 0 < capped.sum() < capped.size, "the cap must be active in part of the layer"
    assert np.abs(u1 - u0).max() / SHEAR.V < 1e-6
    assert np.abs(th1 / th0 - 1).max() < 1e-6


def test_theta_source_relaxation_keeps_the_steady_state(tmp_path):
    """fvSolution's thetaSource relaxation factor (the heating and cooling
    under-relaxed on their own) changes the path, not the steady state: the
    plane shear layer with thetaSource 0.3 against none, 1e-6 apart at
    steady state, and visibly apart on the way there."""
    results = {}
    for factor in (None, 0.3):
        case = _shear_case(tmp_path / str(factor))
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["endTime"] = 400
            cd["writeInterval"] = 5
        if factor is not None:
            with FoamFile(case / "system" / "fvSolution") as fv:
                fv["relaxationFactors"] = {"equations": {
                    "thetaSource": factor, "thetaSourceFinal": factor}}
        foam("granularPimpleFoam", case)
        results[factor] = {t: (_field(case, t, "U")[:, 0], _field(case, t, "theta"))
                           for t in ("5", "400")}
    (u0, th0), (u1, th1) = results[None]["400"], results[0.3]["400"]
    assert np.abs(u1 - u0).max() / SHEAR.V < 1e-6
    assert np.abs(th1 / th0 - 1).max() < 1e-6
    early0, early1 = results[None]["5"][1], results[0.3]["5"][1]
    assert np.abs(early1 / early0 - 1).max() > 1e-4      # the relaxation acts


@pytest.mark.parametrize("factor", [0, 1.5])
def test_bad_theta_source_relaxation_is_fatal(tmp_path, factor):
    case = _shear_case(tmp_path)
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["relaxationFactors"] = {"equations": {"thetaSource": factor}}
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(
        proc, f"Keyword thetaSource must be in (0, 1], not {factor}",
        "system/fvSolution")


def test_serial_equals_parallel(tmp_path):
    """The shear layer on 1 and on 2 MPI ranks agrees to 1e-8."""
    serial = _shear_case(tmp_path / "serial")
    parallel = _shear_case(tmp_path / "parallel")
    for case in (serial, parallel):
        with FoamFile(case / "system" / "controlDict") as cd:
            cd["endTime"] = 50
            cd["writeInterval"] = 50
    foam("granularPimpleFoam", serial)
    foam("decomposePar", parallel)
    mpirun(2, "granularPimpleFoam", parallel)
    foam(["reconstructPar", "-latestTime"], parallel)
    for name, scale in (("U", SHEAR.V), ("theta", 1.0), ("p", SHEAR.p0)):
        a = _field(serial, "50", name)
        b = _field(parallel, "50", name)
        assert np.abs(a - b).max() / scale < 1e-8, name


@pytest.mark.parametrize("keyword,dictpath", [
    ("rho", ()), ("dp", ()), ("mu", ()), ("kPrime", ()),
    ("eta0", ("exponentialCoeffs",)),
    ("thetaStar", ("exponentialCoeffs",)),
    ("nuMax", ("exponentialCoeffs",)),
])
@pytest.mark.parametrize("value", [0, -1])
def test_non_positive_parameter_is_fatal(tmp_path, keyword, dictpath, value):
    """A non-positive model parameter stops with a FatalIOError naming the
    keyword and the file, before the first time step."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        d = tp
        for k in dictpath:
            d = d[k]
        d[keyword] = value
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "FOAM FATAL IO ERROR" in proc.stdout
    assert f"Keyword {keyword} must be > 0" in proc.stdout
    assert "transportProperties" in proc.stdout
    assert "Time = " not in proc.stdout.split("FOAM FATAL")[0]


def _fails_before_first_step(proc, *phrases: str) -> None:
    assert proc.returncode != 0, proc.stdout[-2000:]
    assert "FOAM FATAL IO ERROR" in proc.stdout, proc.stdout[-2000:]
    for phrase in phrases:
        assert phrase in proc.stdout, (phrase, proc.stdout[-2000:])
    assert "Time = " not in proc.stdout.split("FOAM FATAL")[0]


@pytest.mark.parametrize("keyword, closest", [
    ("kPrim", "kPrime"), ("linearizedHeating", "linearisedHeating"),
    ("transportModel", None)])
def test_unknown_keyword_names_the_closest(tmp_path, keyword, closest):
    """A misspelt (or obsolete) keyword of transportProperties stops the run,
    naming it, the closest valid keyword and the file, instead of leaving the
    parameter at its default."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp[keyword] = 1
    proc = foam("granularPimpleFoam", case, check=False)
    phrases = [f"Unknown keyword {keyword}", "constant/transportProperties"]
    if closest:
        phrases.append(f"did you mean {closest}?")
    _fails_before_first_step(proc, *phrases)


def test_unknown_keyword_in_the_law_coefficients(tmp_path):
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp["exponentialCoeffs"]["nuMx"] = 1
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(proc, "Unknown keyword nuMx", "did you mean nuMax?",
                             "transportProperties.exponentialCoeffs")


@pytest.mark.parametrize("change, message", [
    ({"viscosityLaw": "Newtonian"}, "Unknown viscosityLaw Newtonian"),
    ({"viscosityLaw": None}, "Missing keyword viscosityLaw"),
    ({"exponentialCoeffs": None}, "Missing sub-dictionary exponentialCoeffs"),
])
def test_bad_viscosity_law_is_fatal(tmp_path, change, message):
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        for key, value in change.items():
            if value is None:
                del tp[key]
            else:
                tp[key] = value
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(proc, message, "constant/transportProperties")


def test_missing_hRef_is_fatal(tmp_path):
    """Without constant/hRef the free surface would silently be at 0."""
    case = _shear_case(tmp_path)
    (case / "constant" / "hRef").unlink()
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(proc, "Missing file", "constant/hRef")


def test_help(tmp_path):
    """The solver's -help runs; the platform check is its own application."""
    proc = foam(["granularPimpleFoam", "-help"], tmp_path)
    assert "Usage: granularPimpleFoam" in proc.stdout
    assert "-checkOperators" not in proc.stdout
    assert "Usage: checkOperators" in foam(["checkOperators", "-help"], tmp_path).stdout


def test_theta_runaway_stops_the_run(tmp_path):
    """theta above thetaMax stops the run at once with a message naming theta,
    thetaMax and the time, and no time directory is written for that time."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp["thetaMax"] = 0.55        # the heated layer reaches 0.63
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["endTime"] = 400
        cd["writeInterval"] = 1
    proc = foam("granularPimpleFoam", case, check=False)
    assert proc.returncode != 0
    m = re.search(r"theta = (\S+) exceeds thetaMax = 0.55 at time (\S+)", proc.stdout)
    assert m, proc.stdout[-2000:]
    assert float(m.group(1)) > 0.55
    assert not (case / m.group(2)).exists()


def _lid_cavity(tmp_path: Path, alpha: float, independent: bool,
                ranks: int = 1, flux_factor: float | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """The closed box column as a lid-driven Stokes cavity (lid 1 cm/s, nu
    0.2 m2/s, theta frozen), one time step of 1e4 s converged by 600 SIMPLEC
    outer correctors with U relaxed by ``alpha`` (and PIMPLE
    fluxRelaxationFactor ``flux_factor`` if given), on ``ranks`` MPI ranks:
    returns U and p_rgh."""
    case = _column(tmp_path / f"a{alpha}-{independent}-{flux_factor}-np{ranks}", "box")
    with FoamFile(case / "0" / "U") as f:
        f["boundaryField"]["top"] = {"type": "fixedValue", "value": np.array([0.01, 0.0, 0.0])}
    with FoamFile(case / "0" / "p_rgh") as f:
        f["boundaryField"]["top"] = {"type": "fixedFluxPressure", "value": 0}
    with FoamFile(case / "constant" / "transportProperties") as tp:
        tp["solveTheta"] = False
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["deltaT"] = 1e4
        cd["endTime"] = 1e4
        cd["writeInterval"] = 1
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["PIMPLE"]["nOuterCorrectors"] = 600
        fv["PIMPLE"]["nCorrectors"] = 1
        fv["PIMPLE"]["nNonOrthogonalCorrectors"] = 0
        fv["PIMPLE"]["pRefCell"] = 0
        fv["PIMPLE"]["pRefValue"] = 0
        fv["PIMPLE"]["relaxationIndependentFlux"] = independent
        if flux_factor is not None:
            fv["PIMPLE"]["fluxRelaxationFactor"] = flux_factor
        fv["relaxationFactors"] = {"equations": {"U": alpha, "UFinal": alpha}}
    if ranks == 1:
        out = foam("granularPimpleFoam", case).stdout
    else:
        (case / "system" / "decomposeParDict").write_text(
            "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
            f"numberOfSubdomains {ranks};\nmethod simple;\ncoeffs {{ n (1 1 {ranks}); }}\n")
        foam("decomposePar", case)
        out = mpirun(ranks, "granularPimpleFoam", case).stdout
        foam(["reconstructPar", "-latestTime"], case)
    assert ("Face flux independent of the U relaxation factor" in out) == independent
    assert (f"Face flux of the momentum equation relaxed by {flux_factor:g}" in out
            if flux_factor is not None else "Face flux of the momentum" not in out)
    return _field(case, "10000", "U"), _field(case, "10000", "p_rgh")


def test_relaxation_independent_flux(tmp_path):
    """The converged (steady) solution of a Stokes cavity depends on the U
    relaxation factor through the Rhie-Chow face flux: relaxed by 0.5 it is
    1-2% off the unrelaxed one.  With relaxationIndependentFlux (Majumdar's
    correction) the relaxed run converges to the unrelaxed solution to
    round-off."""
    U1, p1 = _lid_cavity(tmp_path, 1.0, False)
    U_off, p_off = _lid_cavity(tmp_path, 0.5, False)
    U_on, p_on = _lid_cavity(tmp_path, 0.5, True)
    lid, p_scale = 0.01, np.abs(p1).max()
    assert np.abs(U_off - U1).max() / lid > 1e-3           # the dependence is there
    assert np.abs(U_on - U1).max() / lid < 1e-9
    assert np.abs(p_on - p1).max() / p_scale < 1e-9


def test_flux_relaxation_factor(tmp_path):
    """PIMPLE fluxRelaxationFactor 0.5 with U relaxed by 0.9 converges to the
    solution of U relaxed by 0.5 without it (to round-off), not to that of
    0.9 (1-2% of the lid velocity away)."""
    U5, p5 = _lid_cavity(tmp_path, 0.5, False)
    U9, _ = _lid_cavity(tmp_path, 0.9, False)
    U9_5, p9_5 = _lid_cavity(tmp_path, 0.9, False, flux_factor=0.5)
    lid = 0.01
    assert np.abs(U9 - U5).max() / lid > 1e-3              # the dependence is there
    assert np.abs(U9_5 - U5).max() / lid < 1e-9
    assert np.abs(p9_5 - p5).max() / np.abs(p5).max() < 1e-9


@pytest.mark.parametrize("entries, message", [
    ({"fluxRelaxationFactor": 0}, "Keyword fluxRelaxationFactor must be in (0, 1], not 0"),
    ({"fluxRelaxationFactor": 1.5}, "Keyword fluxRelaxationFactor must be in (0, 1], not 1.5"),
    ({"fluxRelaxationFactor": 0.7, "relaxationIndependentFlux": True},
     "Keywords fluxRelaxationFactor and relaxationIndependentFlux yes exclude each other"),
])
def test_bad_flux_relaxation_factor_is_fatal(tmp_path, entries, message):
    case = _shear_case(tmp_path)
    with FoamFile(case / "system" / "fvSolution") as fv:
        for key, value in entries.items():
            fv["PIMPLE"][key] = value
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(proc, message, "system/fvSolution")


@pytest.mark.parametrize("extrapolation, message", [
    ({"interval": 1}, "Keyword interval in extrapolation must be an integer >= 2"),
    ({"maxFactor": 0}, "Keyword maxFactor in extrapolation must be > 0"),
    ({"minRatio": 1}, "Keyword minRatio in extrapolation must be in [0, 1)"),
    ({"collinearity": 1.5}, "Keyword collinearity in extrapolation must be in (0, 1]"),
    ({"spacing": 2}, "Keyword spacing in extrapolation must be an integer >= 3"),
    ({"maxJumps": -1}, "Keyword maxJumps in extrapolation must be an integer >= 0"),
    ({"interval": 20}, "PIMPLE extrapolation is for a steady iteration only"
                       " (ddt(U) steadyState), not Euler"),
])
def test_bad_extrapolation_is_fatal(tmp_path, extrapolation, message):
    """PIMPLE extrapolation: bad keywords, and a transient case (it would
    jump over the time history), stop before the first step, naming the
    keyword and the file."""
    case = _shear_case(tmp_path)
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["PIMPLE"]["extrapolation"] = extrapolation
    proc = foam("granularPimpleFoam", case, check=False)
    _fails_before_first_step(proc, message, "system/fvSolution")


def test_relaxation_independent_flux_in_parallel(tmp_path):
    """The corrected cavity on 2 ranks (the box split half-way up) equals the serial one to 1e-9."""
    U1, p1 = _lid_cavity(tmp_path, 0.5, True)
    U2, p2 = _lid_cavity(tmp_path, 0.5, True, ranks=2)
    assert np.abs(U2 - U1).max() / 0.01 < 1e-9
    assert np.abs(p2 - p1).max() / np.abs(p1).max() < 1e-9


def _lid_ramped_column(dest: Path) -> Path:
    """The box column whose top (lid) moves, ramped from rest to 1 cm/s over
    5 s; 5 steps of 1 s, written at the end."""
    case = _column(dest, "box")
    text = (case / "0" / "U").read_text()        # foamlib cannot write a table BC
    (case / "0" / "U").write_text(re.sub(
        r"top\s*\{[^}]*\}",
        "top { type uniformFixedValue; uniformValue table ((0 (0 0 0)) (5 (0.01 0 0)));"
        " value uniform (0 0 0); }", text, count=1))
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["deltaT"] = 1
        cd["endTime"] = 5
        cd["writeInterval"] = 5
    return case


def _ramped_lid(tmp_path: Path, cached: bool) -> dict[str, np.ndarray]:
    """The box column as a cavity whose lid is ramped from rest (0 to 1 cm/s
    over 5 s; theta solved), 5 steps of 3 outer correctors each, so that no
    step is converged and a stale gradient would show; with or without
    ``cache { grad(U); grad(p_rgh); }``.  Returns U, p_rgh and theta at t = 5 s."""
    case = _lid_ramped_column(tmp_path / f"cached-{cached}")
    with FoamFile(case / "system" / "controlDict") as cd:
        # writes the gradients that are in the registry, i.e. were cached
        cd["functions"] = {"grads": {"type": "writeObjects", "libs": ["utilityFunctionObjects"],
                                     "objects": ["grad(U)", "grad(p_rgh)"],
                                     "writeControl": "writeTime"}}
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["PIMPLE"]["nOuterCorrectors"] = 3
        if cached:
            fv["cache"] = {"grad(U)": True, "grad(p_rgh)": True}
    foam("granularPimpleFoam", case)
    assert (case / "5" / "grad(U)").exists() == cached
    assert (case / "5" / "grad(p_rgh)").exists() == cached
    return {n: _field(case, "5", n) for n in ("U", "p_rgh", "theta")}


def test_cached_grad_U_changes_nothing(tmp_path):
    """grad(U) and grad(p_rgh) cached (fvSolution cache) give the same fields
    bit for bit.
    The solver updates U's BCs at the start of each step: the matrix assembly
    updates them without marking U as changed, and the cache would then keep
    the previous step's gradient for the first outer corrector (with the lid
    ramped, the fields then differ: this test fails without that update)."""
    plain = _ramped_lid(tmp_path, cached=False)
    cached = _ramped_lid(tmp_path, cached=True)
    assert np.abs(plain["U"]).max() > 1e-4                 # the lid drives a flow
    for name in plain:
        assert np.array_equal(plain[name], cached[name]), name


def test_allocator_settings_change_nothing(tmp_path, monkeypatch):
    """The solver raises glibc's mmap and trim thresholds for itself
    (granularMalloc.H), unless told not to: the fields are the same bit for
    bit either way, and the log says which allocator settings ran."""
    kept = _ramped_lid(tmp_path / "kept", cached=True)
    monkeypatch.setenv("GRANULARFOAM_MALLOC_DEFAULTS", "1")
    defaults = _ramped_lid(tmp_path / "defaults", cached=True)
    logs = {name: (tmp_path / name / "cached-True" / "column" / "log.granularPimpleFoam")
            .read_text()
            for name in ("kept", "defaults")}
    assert "Memory allocator: freed memory kept (mmap threshold 32 MB)" in logs["kept"]
    assert "Memory allocator: glibc's settings from the environment" in logs["defaults"]
    for name in kept:
        assert np.array_equal(kept[name], defaults[name]), name


@pytest.mark.parametrize("last_outer_only", [False, True])
def test_final_pressure_solver_settings(tmp_path, last_outer_only):
    """p_rghFinal's settings (here relTol 0, to 1e-14) in every outer
    corrector's last pressure solve, as v1912's pimpleFoam does, or with
    PIMPLE { finalSolverOnLastOuter yes; } in the last outer corrector only;
    the other solves stop at p_rgh's relTol 0.1.  The box column with its lid
    ramped, 5 steps of 3 outer correctors, 2 pressure correctors and one
    non-orthogonal corrector each: 12 p_rgh solves per step."""
    case = _lid_ramped_column(tmp_path)
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["solvers"]["p_rgh"]["relTol"] = 0.1
        fv["solvers"]["p_rghFinal"] = {"solver": "PCG", "preconditioner": "DIC",
                                       "tolerance": 1e-14, "relTol": 0}
        fv["PIMPLE"]["nOuterCorrectors"] = 3
        if last_outer_only:
            fv["PIMPLE"]["finalSolverOnLastOuter"] = True
    foam("granularPimpleFoam", case)
    log = (case / "log.granularPimpleFoam").read_text()
    assert ("final solver settings in the last outer corrector only" in log) == last_outer_only
    steps = log.split("\nTime = ")[1:]
    assert len(steps) == 5
    for step in steps:
        final = [float(r) for r in re.findall(
            r"Solving for p_rgh, Initial residual = \S+, Final residual = ([^,]+),", step)]
        assert len(final) == 12
        tight = [i for i, r in enumerate(final) if r < 1e-13]
        assert tight == ([11] if last_outer_only else [3, 7, 11]), final
