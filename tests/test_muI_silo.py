# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The siloMuI tutorial (the silo with dry glass beads in the mu(I)
rheology) on the coarse mesh, from rest to a steady discharge, serial and on
2 MPI ranks.

Checks what cannot be tuned: the run ends by the steady criterion; the
weight of the material equals the vertical forces on walls + outlet + top;
outflow equals inflow; no theta is read or written; no cell is at pMin at
the steady state; serial equals parallel; the steady mode reaches the
transient's state; granularfoam-check reads the case.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, foam, logged_force_balances, run_tutorial
from granularfoam import checks
from granularfoam.results import read_wall_profile


@pytest.fixture(scope="module")
def serial(tmp_path_factory) -> Path:
    return run_tutorial("siloMuI", tmp_path_factory.mktemp("siloMuI"), 1)


@pytest.fixture(scope="module")
def parallel(tmp_path_factory) -> Path:
    return run_tutorial("siloMuI", tmp_path_factory.mktemp("siloMuI"), 2)


def _caps(case: Path) -> tuple[int, int, int]:
    """Cells at nuMax, at pMin and all cells of the last mu(I) report."""
    log = (case / "log.granularPimpleFoam").read_text()
    found = re.findall(r"mu\(I\): cells at nuMax (\d+), cells at pMin (\d+) \(of (\d+)\)", log)
    assert found, "no mu(I) cap report in the log"
    return tuple(int(v) for v in found[-1])  # type: ignore[return-value]


def test_reaches_steady_state_without_theta(serial):
    t = checks.steady_time(serial)
    assert t is not None, "granularSteadyState never declared the steady state"
    assert 40 < t < 3000
    assert not (serial / "0" / "theta").exists()
    assert not (serial / f"{t:g}" / "theta").exists()
    log = (serial / "log.granularPimpleFoam").read_text()
    assert "mu(I): mu_s 0.382 mu_2 0.643 I0 0.279" in log


def test_walls_carry_the_weight(serial):
    fb = checks.force_balance(serial)
    assert fb["walls"] > 0.5 * fb["weight"]
    assert abs(fb["residual"]) < 0.01, fb
    assert abs(fb["walls_difference"]) < 1e-3, fb
    found = logged_force_balances((serial / "log.granularPimpleFoam").read_text())
    assert found and abs(found[-1]) < 0.01


def test_mass_balance(serial):
    mb = checks.mass_balance(serial)
    assert mb["outflow"] > 0
    assert abs(mb["residual"]) < 1e-3, mb


def test_caps_at_the_steady_state(serial):
    """No cell at pMin; nuMax only in part of the cells (the rigid plug)."""
    n_max, n_min, n = _caps(serial)
    assert n == 1200
    assert n_min == 0
    assert 0 < n_max < 0.3 * n


def test_wall_stress_positive_and_frictional(serial):
    """sigma_n > 0 on every wall face, and the wall friction tau_w/sigma_n
    lies between mu_s and mu_2 along bin and hopper (the bulk is at its
    critical state tau = mu(I) p against the wall; measured 0.404-0.447),
    away from the outlet edge, the top corner and the kink at the
    transition (z = 1 +- 0.05 m, where it dips to 0.37)."""
    prof = read_wall_profile(serial)
    assert (prof.sigma_n > 0).all()
    mid = (prof.z > 0.1) & (prof.z < 2.0) & (np.abs(prof.z - 1.0) > 0.05)
    assert (prof.mu_w[mid] > 0.382).all() and (prof.mu_w[mid] < 0.643).all()


def test_serial_equals_parallel(serial, parallel):
    """The same steady wall stress on 2 ranks within 1e-3 of the peak
    (measured: 1.6e-4).  Unlike the theta model's, the steady time is not
    the same to the step: the last changes decay slowly near the criterion,
    and the round-off of the decomposition moves its crossing (measured:
    985 s serial, 1025 s on 2 ranks)."""
    ts, tp = checks.steady_time(serial), checks.steady_time(parallel)
    assert tp is not None
    assert abs(ts - tp) <= 200, (ts, tp)
    a = read_wall_profile(serial)
    b = read_wall_profile(parallel)
    assert np.allclose(a.z, b.z)
    assert np.abs(a.sigma_n - b.sigma_n).max() / np.abs(a.sigma_n).max() < 1e-3
    assert _caps(parallel)[1] == 0


def test_granularfoam_check_on_a_case_without_theta(serial, tmp_path):
    """granularfoam-check on the mu(I) silo: its five checks pass (exit 0),
    and its bounds are the mu(I) law's caps, the solver's own count (the
    exponential law's thetaMin is not looked for)."""
    out = tmp_path / "check.json"
    assert checks.main([str(serial), "--json", str(out), "--quiet"]) == 0
    doc = json.loads(out.read_text())
    assert all(c["passed"] for c in doc["checks"]) and len(doc["checks"]) == 5
    n_max, n_min, n = _caps(serial)
    bounds = doc["bounds"]
    assert (bounds["at_nuMax"], bounds["at_pMin"], bounds["cells"]) == (n_max, n_min, n)


def test_steady_mode_reaches_the_transients_state(serial, tmp_path):
    """Allrun -steady (U 0.9 with the face flux of 0.7, the extrapolation):
    steady by the criterion within 3000 iterations, with no cell at pMin,
    and the transient's wall normal stress to 1.5e-3 of the peak (both stop
    at tolerance 1e-3; measured 3.0e-4; with U and its flux at 0.7 it took
    4765 iterations and ended 1.3e-3 away)."""
    case = tmp_path / "siloMuI-steady"
    shutil.copytree(REPO / "tutorials" / "granularPimpleFoam" / "siloMuI", case)
    foam(["./Allclean"], case, log="log.Allclean")
    foam(["./Allrun", "-steady"], case, log="log.Allrun", timeout=900)
    ts, tt = checks.steady_time(case), checks.steady_time(serial)
    assert ts is not None and ts < 3000, ts
    assert _caps(case)[1] == 0
    a = read_wall_profile(serial, f"{tt:g}")
    b = read_wall_profile(case, f"{ts:g}")
    assert np.array_equal(a.z, b.z)
    assert np.abs(a.sigma_n - b.sigma_n).max() / np.abs(a.sigma_n).max() < 1.5e-3


def test_compare_and_caps_report(serial, tmp_path):
    """granularfoam.compare on a case without theta: the caps it counts from
    the written fields are the solver's own count (log), no wall face is at
    nuMax, and the figure and numbers of a case against itself are drawn,
    with the fitted angles between 0 and 90 deg and the axis faster than
    the wall at mid-bin."""
    from granularfoam.compare import compare_cases, mu_i_caps

    caps = mu_i_caps(serial)
    n_max, n_min, n = _caps(serial)
    assert (caps["at_nuMax"], caps["at_pMin"], caps["cells"]) == (n_max, n_min, n)
    assert caps["bin"]["at_nuMax"] + caps["hopper"]["at_nuMax"] == n_max
    assert caps["binWall"]["faces_at_nuMax"] == 0 == caps["hopperWall"]["faces_at_nuMax"]
    out = tmp_path / "compare.png"
    a, b = compare_cases([serial, serial], ["a", "b"], out)
    assert out.stat().st_size > 10_000
    for key in ("phi", "phi_w_bin", "phi_w_hopper"):
        assert 0 < a[key] < 90 and a[key] == b[key]
    assert a["mid_bin"]["w_axis"] > a["mid_bin"]["w_wall"] > 0
    with pytest.raises(ValueError, match="labels"):
        compare_cases([serial], ["a", "b"])
