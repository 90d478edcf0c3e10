# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The mu(I) law's Barker-Gray branch and its relaxation (muI.H), on the
plane shear layer tests/cases/muI_shear (uniform p = 0.005 m2/s2, linear
profile); the plain law, the inclined plane (Bagnold) and the bad-parameter
stops of the other keywords are in test_viscosity_laws.py.

- Barker & Gray (2017) join their low-I branch at I_1^N, the lower root of
  the well-posedness condition of Barker et al. (2015): computed here
  independently (numpy bisection) and compared with the solver's.
- nuRelax moves nu geometrically between updates; the converged state is
  the unrelaxed law's.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile, FoamFile

from conftest import copy_case, foam

# tests/cases/muI_shear: glass beads (Jop, Forterre & Pouliquen 2006)
MU_S, MU_2, I0 = 0.382, 0.643, 0.279
RHO, RHO_S, DP, P, H = 1000.0, 2500.0, 0.001, 0.005, 0.05


def mu_jop(I: float) -> float:
    return MU_S + (MU_2 - MU_S) * I / (I0 + I)


def well_posedness(I: float) -> float:
    """Barker et al. (2015): < 0 where the mu(I) equations are well posed."""
    slope = (MU_2 - MU_S) * I0 / (I0 + I) ** 2
    nu = I * slope / mu_jop(I)
    return 4 * nu**2 - 4 * nu + mu_jop(I) ** 2 * (1 - nu / 2) ** 2


def lower_well_posed_I() -> float:
    """I_1^N by bisection: ill posed (> 0) below it, well posed above."""
    lo, hi = 1e-12, 0.1
    assert well_posedness(lo) > 0 > well_posedness(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if well_posedness(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def _field(case: Path, time: str, name: str) -> np.ndarray:
    return np.asarray(FoamFieldFile(case / time / name).internal_field, dtype=float)


def _shear_case(tmp_path: Path, coeffs: dict, wall_velocity: float | None = None) -> Path:
    case = copy_case("muI_shear", tmp_path)
    foam("blockMesh", case)
    with FoamFile(case / "constant" / "transportProperties") as tp:
        for key, value in coeffs.items():
            tp["muICoeffs"][key] = value
    if wall_velocity is not None:
        with FoamFieldFile(case / "0" / "U") as U:
            U.boundary_field["top"]["value"] = [wall_velocity, 0.0, 0.0]
    return case


def test_barker_gray_joins_at_the_well_posed_limit(tmp_path):
    """alpha = 1.9 without IN: the solver joins at I_1^N (0.0194 for these
    beads, to the 6 digits of its log), and a layer sheared at I = 0.0089
    below it has nu = sqrt(alpha/ln(A/I)) p/|gd| cell by cell to 1e-10, with
    A = I_1^N exp(alpha/mu(I_1^N)^2), 0.89% below Jop's mu there."""
    IN = lower_well_posed_I()
    assert abs(IN - 0.019429) < 1e-6
    # the branch is continuous at I_1^N but its slope is not Jop's
    alpha = 1.9
    A = IN * math.exp(alpha / mu_jop(IN) ** 2)
    slope_jop = (MU_2 - MU_S) * I0 / (I0 + IN) ** 2
    assert abs(math.sqrt(alpha / math.log(A / IN)) - mu_jop(IN)) < 1e-12
    assert abs(mu_jop(IN) ** 3 / (2 * alpha * IN) / slope_jop - 1) > 0.04

    V = 0.02                                   # I = dp (V/H)/sqrt(p rho/rhoS)
    case = _shear_case(tmp_path, {"alpha": alpha}, wall_velocity=V)
    foam("granularPimpleFoam", case)
    log = (case / "log.granularPimpleFoam").read_text()
    m = re.search(r"Barker-Gray below I = (\S+) \(alpha 1\.9, A (\S+)\)", log)
    assert m, log[:3000]
    assert abs(float(m.group(1)) / IN - 1) < 1e-5
    assert abs(float(m.group(2)) / A - 1) < 1e-5
    gd, p, nu = (_field(case, "200", n) for n in ("gammaDot", "p", "nu"))
    I = DP * gd / np.sqrt(p * RHO / RHO_S)
    assert I.max() < IN
    np.testing.assert_allclose(nu, np.sqrt(alpha / np.log(A / I)) * p / gd, rtol=1e-10)
    I_exact = DP * (V / H) / math.sqrt(P * RHO / RHO_S)
    np.testing.assert_allclose(I, I_exact, rtol=1e-4)
    mu_bg = math.sqrt(alpha / math.log(A / I_exact))
    assert 0.008 < 1 - mu_bg / mu_jop(I_exact) < 0.010      # 0.89%


def test_relaxed_nu_converges_to_the_law(tmp_path):
    """nuRelax 0.5 with each step converged by 20 outer correctors: the
    steady layer's nu is the unrelaxed law's mu(I) p/|gd| to 1e-10 and the
    profile linear (the relaxation changes the way there, not the result).
    Relaxation lags nu behind U: with the case's single outer corrector per
    step, nuRelax 0.5 blew up at t = 32 s, and with 20 correctors nuRelax
    0.3 drove p below pMin from t = 5 s (muI.H, docs/muI.md)."""
    case = _shear_case(tmp_path, {"nuRelax": 0.5})
    with FoamFile(case / "system" / "fvSolution") as fv:
        fv["PIMPLE"]["nOuterCorrectors"] = 20
    foam("granularPimpleFoam", case)
    assert "nu relaxed by 0.5 (geometric)" in (case / "log.granularPimpleFoam").read_text()
    gd, p, nu = (_field(case, "200", n) for n in ("gammaDot", "p", "nu"))
    I = DP * gd / np.sqrt(p * RHO / RHO_S)
    mu = MU_S + (MU_2 - MU_S) * I / (I0 + I)
    np.testing.assert_allclose(nu, mu * p / gd, rtol=1e-10)
    np.testing.assert_allclose(gd, 0.5 / H, rtol=1e-8)


@pytest.mark.parametrize("coeffs, message", [
    ({"alpha": 2.0}, "Keyword alpha (2) must be below 2"),
    ({"alpha": 0}, "Keyword alpha must be > 0"),
    ({"IN": 0.02}, "Keyword IN needs alpha"),
    ({"nuRelax": 1.5}, "Keyword nuRelax must be in (0, 1], not 1.5"),
    ({"nuRelax": 0}, "Keyword nuRelax must be > 0"),
])
def test_bad_regularisation_or_relaxation_is_fatal(tmp_path, coeffs, message):
    case = _shear_case(tmp_path, coeffs)
    proc = foam("granularPimpleFoam", case, check=False)
    out = proc.stdout
    assert proc.returncode != 0, out[-2000:]
    assert "FOAM FATAL IO ERROR" in out, out[-2000:]
    assert message in out, out[-2000:]
    assert "transportProperties.muICoeffs" in out
    assert "Time = " not in out.split("FOAM FATAL")[0]
