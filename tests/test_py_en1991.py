# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""granularFoam: dense granular flow on OpenFOAM
EN 1991-4 design loads (granularfoam.en1991) against numbers worked by hand.

The hand case: the paper's silo geometry (d_c = 0.4 m, h_c = 1.5 m, hopper
1 m high to a 0.1 m outlet: tan(beta) = 0.15/1 = 0.15, beta = 8.531 deg,
apex 0.05/0.15 = 0.3333 m below the outlet, h_h = 1.3333 m) and a solid with
gamma = 10 kN/m3, K = 0.5, mu = mu_h = 0.4, phi_i = 30 deg.

Vertical wall (5.2.1.1): A/U = d_c/4 = 0.1 m; z_o = 0.1/(0.5 * 0.4) = 0.5 m;
p_ho = gamma K z_o = 10000 * 0.5 * 0.5 = 2500 Pa.  At the transition, z = 1.5 m:
Y_J = 1 - exp(-3) = 0.950213, p_hf = 2375.53 Pa, p_vf = p_hf/K = 4751.06 Pa;
discharge (slender, h_c/d_c = 3.75): p_he = 1.15 * 2375.53 = 2731.86 Pa.

Steep test (6.1): (1 - K)/(2 mu_h) = 0.5/0.8 = 0.625 > tan(beta) = 0.15: steep.

Hopper filling (6.3.2): F_f = 1 - 0.2/(1 + 0.15/0.4) = 1 - 0.2/1.375 = 0.854545;
n = 2 * 0.8 * 0.4/0.15 = 4.26667.  At the transition p_v = p_vft = 4751.06 Pa
(C_b = 1), p_nf = 0.854545 * 4751.06 = 4060.0 Pa.  At the outlet x = 0.3333 m,
x/h_h = 0.25, 0.25^4.26667 = exp(-5.91484) = 0.0026986;
p_v = 10000 * 1.3333/3.26667 * (0.25 - 0.0026986) + 4751.06 * 0.0026986
    = 4081.63 * 0.247301 + 12.82 = 1022.2 Pa, p_nf = 0.854545 * 1022.2 = 873.5 Pa.

Hopper discharge (6.3.3): phi_wh = atan(0.4) = 21.801 deg,
asin(sin(21.801)/sin(30)) = asin(0.742781) = 47.972 deg, eps = 69.773 deg,
2 beta + eps = 86.835 deg; F_e = (1 + 0.5 cos 69.773)/(1 - 0.5 cos 86.835)
= (1 + 0.5 * 0.34575)/(1 - 0.5 * 0.055213) = 1.172875/0.972394 = 1.20617;
n = 2 (F_e 0.4/0.15 + F_e) - 2 = 7.33333 * 1.20617 - 2 = 6.84525;
p_ne at the transition = 1.20617 * 4751.06 = 5730.6 Pa.

Shallow hopper (6.4), beta = 40 deg: tan = 0.83910 > 0.625, shallow;
mu_heff = 0.5/(2 * 0.83910) = 0.297939.

Patch load factors (5.2.1.2, 5.2.2.3), C_op = 0.5, e = 0:
C_pf = 0.21 * 0.5 * (1 - exp(-1.5 * 2.75)) = 0.105 * 0.983837 = 0.103303,
C_pe = 2 C_pf = 0.206606.

Eccentric discharge (5.2.2.3), the 3-D silo's outlet e_o = 0.1 m: E = 2 e_o/d_c
= 0.5, 1 + 2 E^2 = 1.5, C_pe = 0.42 C_op * 1.5 * 0.983837 = 0.619817 C_op:
0.309909 for C_op = 0.5, 0.247927 for C_op = 0.4; patch height s = pi 0.4/16
= 0.0785398 m; e_o/d_c = 0.25 is not beyond 0.25 (not large), 0.12 m is.
The hand values are rounded to 5-6 digits: compared to 2e-4 relative.
"""

from __future__ import annotations

import json
import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from granularfoam import en1991  # noqa: E402
from granularfoam.geometry import SiloGeometry  # noqa: E402

GEO = SiloGeometry()
MAT = en1991.Material(gamma=10000.0, K=0.5, mu=0.4, mu_h=0.4, phi_i=30.0, C_op=0.5)
SHAPE = en1991.Shape.from_geometry(GEO)
REL = 2e-4


def test_shape_of_the_paper_silo():
    assert SHAPE.d_c == pytest.approx(0.4) and SHAPE.h_c == pytest.approx(1.5)
    assert SHAPE.h_h == pytest.approx(4.0 / 3.0)
    assert math.tan(math.radians(SHAPE.beta)) == pytest.approx(0.15)
    assert SHAPE.slenderness == pytest.approx(3.75)
    assert SHAPE.slenderness_class == "slender"


def test_janssen_filling_and_discharge_on_the_vertical_wall():
    w = en1991.filling_wall(1.5, MAT, SHAPE)
    assert w["z_o"] == pytest.approx(0.5, rel=REL)
    assert w["p_ho"] == pytest.approx(2500.0, rel=REL)
    assert float(w["p_hf"]) == pytest.approx(2375.53, rel=REL)
    assert float(w["p_vf"]) == pytest.approx(4751.06, rel=REL)
    assert float(w["p_wf"]) == pytest.approx(0.4 * 2375.53, rel=REL)
    C_h, C_w = en1991.discharge_factors(SHAPE)
    assert (C_h, C_w) == (1.15, 1.10)
    assert C_h * float(w["p_hf"]) == pytest.approx(2731.86, rel=REL)
    assert en1991.discharge_factors(SHAPE, top_emptying=True) == (1.0, 1.0)
    # at the surface nothing; deep down the asymptote p_ho
    assert float(en1991.filling_wall(0.0, MAT, SHAPE)["p_hf"]) == 0.0
    assert float(en1991.filling_wall(50.0, MAT, SHAPE)["p_hf"]) == pytest.approx(2500.0)


def test_steep_hopper_filling_and_discharge():
    assert en1991.is_steep(SHAPE.beta, MAT.K, MAT.mu_h)
    x = GEO.x_above_apex(np.array([0.0, GEO.hopper_height]))
    h = en1991.hopper_loads(x, MAT, SHAPE)
    assert h["steep"] and h["discharge_rule"] == "6.3.3"
    assert h["F_f"] == pytest.approx(0.854545, rel=REL)
    assert h["n_f"] == pytest.approx(4.26667, rel=REL)
    assert h["F_e"] == pytest.approx(1.20617, rel=REL)
    assert h["n_e"] == pytest.approx(6.84525, rel=REL)
    assert h["p_vft"] == pytest.approx(4751.06, rel=REL)
    assert h["p_nf"][1] == pytest.approx(4060.0, rel=REL)
    assert h["p_ne"][1] == pytest.approx(5730.6, rel=REL)
    assert h["p_v_filling"][0] == pytest.approx(1022.2, rel=REL)
    assert h["p_nf"][0] == pytest.approx(873.5, rel=REL)


def test_shallow_hopper_and_the_k_equal_one_limit():
    assert not en1991.is_steep(40.0, 0.5, 0.4)
    assert en1991.effective_hopper_friction(40.0, 0.5) == pytest.approx(0.297939, rel=REL)
    # K = 1 (the model's isotropic bin): no hopper is steep by 6.1, and
    # the rule mobilises no friction
    assert not en1991.is_steep(1.0, 1.0, 0.3)
    assert en1991.effective_hopper_friction(8.5, 1.0) == 0.0


def test_patch_load_coefficients():
    p = en1991.patch_coefficients(0.5, 0.0, SHAPE)
    assert p["C_pf"] == pytest.approx(0.103303, rel=REL)
    assert p["C_pe"] == pytest.approx(0.206606, rel=REL)
    assert en1991.k_from_phi(30.0) == pytest.approx(0.55)


def test_eccentric_discharge_patch():
    en = en1991.eccentric_discharge(0.1, SHAPE, (0.4, 0.5))
    assert en["E"] == pytest.approx(0.5)
    assert en["C_pe"]["0.5"] == pytest.approx(0.309909, rel=REL)
    assert en["C_pe"]["0.4"] == pytest.approx(0.247927, rel=REL)
    assert en["patch_height"] == pytest.approx(0.0785398, rel=REL)
    assert en["large_eccentricity"] is False
    assert en1991.eccentric_discharge(0.12, SHAPE, (0.5,))["large_eccentricity"] is True
    with pytest.raises(en1991.EN1991Error, match="eccentricity"):
        en1991.eccentric_discharge(0.2, SHAPE, (0.5,))
    with pytest.raises(en1991.EN1991Error, match="squat"):
        en1991.eccentric_discharge(0.1, en1991.Shape(d_c=2.0, h_c=1.5), (0.5,))


def test_bad_input_and_unsupported_cases_stop_with_a_message():
    with pytest.raises(en1991.EN1991Error, match="mu_h"):
        en1991.Material(gamma=1e4, K=0.5, mu=0.4, mu_h=-0.1, phi_i=30)
    squat = en1991.Shape(d_c=2.0, h_c=1.5, beta=30.0, h_h=1.0)
    with pytest.raises(en1991.EN1991Error, match="squat"):
        en1991.filling_wall(1.0, MAT, squat)
    with pytest.raises(en1991.EN1991Error, match="phi_i"):
        en1991.discharge_ratio(8.5, math.tan(math.radians(35)), 30.0)
    with pytest.raises(en1991.EN1991Error, match="flat bottom"):
        en1991.hopper_loads(1.0, MAT, en1991.Shape(d_c=0.4, h_c=1.5))


def test_case_loads_from_a_fit_json(tmp_path):
    """material_from_fit takes tan of the fitted angles; design_loads puts the
    curves on the mesh's z; en1991.json holds both variants."""
    a = math.degrees(math.atan(0.4))
    fit = {"phi": 10.0, "phi_w_bin": 5.0, "phi_w_hopper": 5.0, "K": 1.0,
           "K_free": {"K": 0.5, "phi": 30.0, "phi_w_bin": a, "phi_w_hopper": a}}
    mat = en1991.material_from_fit(fit, rho=10000 / 9.81, g=9.81)
    assert (mat.K, mat.mu, mat.mu_h, mat.gamma) == pytest.approx((0.5, 0.4, 0.4, 1e4))
    loads = en1991.write_design_loads(fit, GEO, 10000 / 9.81, 9.81, tmp_path / "en.json")
    d = loads["fitted_K"]
    assert d.z_bin[0] == pytest.approx(1.0) and d.p_he[0] == pytest.approx(2731.86, rel=REL)
    assert d.z_hopper[-1] == pytest.approx(1.0) and d.p_ne[-1] == pytest.approx(5730.6, rel=REL)
    doc = json.loads((tmp_path / "en.json").read_text())
    assert doc["fitted_K"]["coefficients"]["steep"] is True
    assert doc["K_from_phi"]["material"]["K"] == pytest.approx(1.1 * (1 - math.sin(
        math.radians(10.0))))
    assert "UNCONFIRMED" in doc["K_from_phi"]["K_source"]


def test_a_fit_on_a_bound_gives_no_loads_from_it(tmp_path):
    """phi = 89 deg on the Walker fit's bound: K = 1.1 (1 - sin phi) would be
    1.7e-4, and phi_i enters the hopper's F_e.  A variant whose angles are
    on a bound is left out with the reason: here the K = 1 fit's phi on its
    bound (no K_from_phi), and then the K-free fit's too (no fitted_K, and
    nothing drawn).  A fit inside its bounds has both."""
    a = math.degrees(math.atan(0.4))
    inside = {"phi": 30.0, "phi_w_bin": a, "phi_w_hopper": a, "K": 1.0}
    assert set(en1991.write_design_loads(inside, GEO, 10000 / 9.81, 9.81,
                                         tmp_path / "in.json")) == {"fitted_K", "K_from_phi"}
    bound = {**inside, "phi": 89.0, "K_free": {**inside, "K": 0.5}}
    variants = en1991.write_design_loads(bound, GEO, 10000 / 9.81, 9.81,
                                         tmp_path / "bound.json")
    assert set(variants) == {"fitted_K"}
    doc = json.loads((tmp_path / "bound.json").read_text())
    assert doc["K_from_phi"]["skipped"].startswith("the fit's phi (89 deg) on a bound")
    assert doc["K_from_phi"]["fit_at_bound"] == ["phi"]
    both = {**bound, "K_free": {**bound["K_free"], "phi": 89.0}}
    assert en1991.write_design_loads(both, GEO, 10000 / 9.81, 9.81,
                                     tmp_path / "both.json") == {}
    doc = json.loads((tmp_path / "both.json").read_text())
    assert "no loads computed" in doc["fitted_K"]["skipped"]
    fig, ax = plt.subplots()
    en1991.draw_design_loads(ax, {})                  # nothing to draw
    assert not ax.lines
