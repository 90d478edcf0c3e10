# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Figures and granularfoam-fit on a synthetic case (tables made from known phi, phi_w)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from foamlib import FoamFile
from foamlib.typing import Dimensioned, DimensionSet

from granularfoam.analysis import fit_case
from granularfoam.case import case_density, case_gravity
from granularfoam.fits import janssen_vertical_stress, janssen_wall_stress, walker_wall_stress
from granularfoam.geometry import SiloGeometry
from granularfoam.plotting import plot_profiles, plot_wall_friction, plot_wall_normal_stress
from granularfoam.results import read_wall_profile

PNG = b"\x89PNG\r\n\x1a\n"
GEO = SiloGeometry()
RHO, G = 1500.0, 9.81
PHI, PHI_W_BIN, PHI_W_HOPPER = 32.0, 18.0, 14.0


def _write(path, z, sn, mu):
    path.parent.mkdir(parents=True, exist_ok=True)
    r = GEO.wall_radius(z)
    lines = [f"{ri} 0 {zi} {s} {m * s} {m} 1e-4" for ri, zi, s, m in zip(r, z, sn, mu)]
    path.write_text("# x y z sigma_n tau_w mu_w area\n" + "\n".join(lines) + "\n")


@pytest.fixture
def synthetic_case(tmp_path):
    case = tmp_path / "silo"
    (case / "constant").mkdir(parents=True)
    (case / "geometry.json").write_text(json.dumps({"geometry": GEO.to_dict()}))
    tp = FoamFile(case / "constant" / "transportProperties")
    tp["FoamFile"] = {"version": 2.0, "format": "ascii", "class": "dictionary",
                      "object": "transportProperties"}
    tp["rho"] = Dimensioned(RHO, DimensionSet(mass=1, length=-3), "rho")
    gf = FoamFile(case / "constant" / "g")
    gf["FoamFile"] = {"version": 2.0, "format": "ascii",
                      "class": "uniformDimensionedVectorField", "object": "g"}
    gf["dimensions"] = DimensionSet(length=1, time=-2)
    gf["value"] = [0.0, 0.0, -G]
    rng = np.random.default_rng(3)
    mu_b, mu_h = (math.tan(math.radians(a)) for a in (PHI_W_BIN, PHI_W_HOPPER))
    zb = GEO.hopper_height + (np.arange(60) + 0.5) / 60 * GEO.bin_height
    sb = janssen_wall_stress(GEO.free_surface_height - zb, RHO, G, GEO.bin_diameter, mu_b, 1.0)
    svt = float(janssen_vertical_stress(GEO.bin_height, RHO, G, GEO.bin_diameter, mu_b, 1.0))
    zh = (np.arange(40) + 0.5) / 40 * GEO.hopper_height
    sh = walker_wall_stress(GEO.x_above_apex(zh), RHO, G, GEO.hopper_half_angle, PHI,
                            PHI_W_HOPPER, GEO.transition_x, svt)
    noise = 0.01 * max(sb.max(), sh.max())
    for time, scale in (("50", 0.8), ("200", 1.0)):
        d = case / "postProcessing" / "wallStress" / time
        _write(d / "binWall.dat", zb, scale * sb + rng.normal(0, noise, zb.size),
               np.full(zb.size, mu_b) + rng.normal(0, 0.01, zb.size))
        _write(d / "hopperWall.dat", zh, scale * sh + rng.normal(0, noise, zh.size),
               np.full(zh.size, mu_h) + rng.normal(0, 0.01, zh.size))
    return case


def _is_png(path):
    data = path.read_bytes()
    return len(data) > 5000 and data[:8] == PNG


def test_case_density_and_gravity(synthetic_case):
    assert case_density(synthetic_case) == pytest.approx(RHO)
    assert case_gravity(synthetic_case) == pytest.approx(G)


def test_fit_case_recovers_the_angles_and_writes_fit_json(synthetic_case, tmp_path):
    fit, summary = fit_case(synthetic_case, output_dir=tmp_path / "out")
    s = json.loads((tmp_path / "out" / "fit.json").read_text())
    assert s["time"] == "200" and s["rho"] == pytest.approx(RHO)
    assert s["K"] == 1.0 and s["K_fixed"]
    for key, true in (("phi", PHI), ("phi_w_bin", PHI_W_BIN), ("phi_w_hopper", PHI_W_HOPPER)):
        assert abs(s[key] - true) < 3 * s[key + "_err"], key
    assert SiloGeometry.from_dict(s["geometry"]) == GEO
    assert _is_png(tmp_path / "out" / "wallNormalStress.png")
    assert _is_png(tmp_path / "out" / "wallFriction.png")


def test_figures_are_written(synthetic_case, tmp_path):
    fit, _ = fit_case(synthetic_case, output_dir=tmp_path / "fit")
    profile = read_wall_profile(synthetic_case)
    fig = plot_wall_normal_stress(fit, profile, tmp_path / "fig5.png", title="synthetic")
    ax = fig.axes[0]
    assert "kPa" in ax.get_xlabel() and "z" in ax.get_ylabel()
    assert any("phi" in t.get_text() for a in fig.axes for t in a.texts)  # the fit box
    assert _is_png(tmp_path / "fig5.png")
    plot_wall_friction(profile, fit, tmp_path / "mu.png")
    assert _is_png(tmp_path / "mu.png")
    early = read_wall_profile(synthetic_case, "50")
    plot_profiles({"t = 50 s": early, "t = 200 s": profile}, tmp_path / "sweep.png",
                  parameter="time", hopper_height=GEO.hopper_height)
    assert _is_png(tmp_path / "sweep.png")
    plot_profiles([("0.3", profile.z, profile.sigma_n)], tmp_path / "sweep2.png",
                  parameter="mu")
    assert _is_png(tmp_path / "sweep2.png")


def test_fit_cli(synthetic_case):
    exe = [sys.executable, "-m", "granularfoam.analysis"]
    h = subprocess.run([*exe, "--help"], capture_output=True, text=True, check=True)
    assert "--fit-K" in h.stdout
    run = subprocess.run([*exe, str(synthetic_case), "--time", "50", "--fit-K"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    s = json.loads((synthetic_case / "fit.json").read_text())
    assert s["time"] == "50" and not s["K_fixed"]
    assert _is_png(synthetic_case / "wallNormalStress.png")
    missing = subprocess.run([*exe, str(synthetic_case / "nothing")],
                             capture_output=True, text=True)
    assert missing.returncode != 0 and "geometry.json" in missing.stderr   # errors: stderr
