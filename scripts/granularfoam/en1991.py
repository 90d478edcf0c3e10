# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""EN 1991-4 (Eurocode 1, part 4: silos) design loads beside a computed silo.

The loads a structural engineer would take from EN 1991-4:2006 for the
silo of a case, computed with the material values the simulation itself
gives (its fitted wall friction, internal friction and stress ratio), so
that the computed wall normal stress can be read against them.

What is implemented (circular silo, concentric filling and discharge):

* 5.2.1.1, symmetrical filling loads on the vertical wall of a slender
  silo (h_c/d_c >= 2), Janssen's form:
  p_hf = p_ho Y_J(z), p_wf = mu p_hf, p_vf = p_hf/K, p_ho = gamma K z_o,
  z_o = A/(U K mu), Y_J = 1 - exp(-z/z_o)  (eqs. 5.1-5.6), z the depth below
  the equivalent surface;
* 5.2.2.2, symmetrical discharge loads: p_he = C_h p_hf, p_we = C_w p_wf with
  C_h = 1.15 and C_w = 1.10 for slender silos;
* 5.2.1.2 / 5.2.2.3, the patch load coefficients C_pf = 0.21 C_op (1 + 2 E^2)
  (1 - exp(-1.5 (h_c/d_c - 1))) and C_pe = 0.42 C_op (...) with E = 2 e/d_c
  (only when the solid's patch load reference factor C_op is given; the
  patch is not axisymmetric, so it is reported, not drawn on a wedge);
* 5.2.2.3 for an eccentric outlet (:func:`eccentric_discharge`): C_pe with E =
  2 e_o/d_c, the patch p_pe cos(theta) over a height s = pi d_c/16, against
  which the 3-D silo's circumferential variation is read;
* 6.1 (eq. 6.1), the steep hopper test tan(beta) < (1 - K)/(2 mu_h);
* 6.1.2, the vertical stress at the transition p_vft = C_b p_vf(h_c)
  (eq. 6.2), C_b = 1.0 (eq. 6.3);
* 6.3.1, the mean vertical stress in the hopper
  p_v(x) = gamma h_h/(n - 1) [x/h_h - (x/h_h)^n] + p_vft (x/h_h)^n,
  x the height above the apex, h_h the apex-to-transition height,
  n = S (F mu_h cot(beta) + F) - 2, S = 2 for a cone;
* 6.3.2, steep hopper filling: p_nf = F_f p_v, F_f = 1 - b/(1 + tan(beta)/mu_h),
  b = 0.2, n = S (1 - b) mu_h cot(beta);
* 6.3.3, steep hopper discharge: p_ne = F_e p_v,
  F_e = (1 + sin(phi_i) cos(eps))/(1 - sin(phi_i) cos(2 beta + eps)),
  eps = phi_wh + asin(sin(phi_wh)/sin(phi_i)), phi_wh = atan(mu_h);
* 6.4, shallow hopper (the test of 6.1 fails): the wall friction is only
  partly mobilised, mu_heff = (1 - K)/(2 tan(beta)), n = S (1 - b) mu_heff
  cot(beta) (eq. 6.28), p_n = F_f(mu_heff) p_v.

Sources (the standard's own text was not available to read here): the
formulas and clause numbers as used in three public implementations of EN
1991-4:2006, keipalahniuk/silo-calcs (sample/silo_calcs.py: eqs. 5.1-5.6,
5.8-5.10, 5.14, 5.18-5.22, 5.27-5.28, 6.2, 6.3, 6.26, the hopper formulas
and Table 3.1's combinations of characteristic values),
arturopala/encalmo (structures/.../actions/silos/CircularSilos.scala:
clause numbers 5.2.1.1, 5.2.1.2, 5.2.2.1, 5.2.2.2, 6.1, 6.1.2, 6.3.2,
6.3.3 and the same formulas; its F_e has cos(beta + eps) where
silo-calcs, sthanhe/engMan, Walker's theory and the project's model notes
have cos(2 beta + eps); 2 beta is used here) and sthanhe/engMan
(@Silo/Silo.m of the sandTES Engineering Manual: the same wall, patch and
hopper formulas, the patch height pi d_c/16, and a shallow hopper's
discharge pressures set equal to its filling ones), and Dlubal's worked
example "Loads on Silo Hopper According to EN 1991-4" (knowledge base
article 001450: eqs. 6.1, 6.2, 6.3, 6.28, 5.75, clause 6.1.1(2)).  See
docs/engineering.md.

Not confirmed in a source read (marked ``UNCONFIRMED`` in the output):
the stress ratio from the internal friction K = 1.1 (1 - sin(phi_i)) (eq.
4.7, from memory; none of the implementations derives K from phi_i, they
take K from the solid's table), offered only as a variant; C_b for Action
Assessment Class 1 (the paper's silo, 0.25 m3, is Class 1 by capacity;
silo-calcs and engMan use 1.0 without a class, 1.0 is the Class 2 value of
Dlubal's example); the limit of a large outlet eccentricity, e_o > 0.25
d_c (5.2.4, from memory).  The discharge of a shallow hopper equal to its
filling (6.4) is read in engMan only, not in the standard's text.
Squat and intermediate silos (h_c/d_c < 2) and the Class 1 discharge
factors for mean material values are not implemented: the functions stop
with a clear message instead.

Units: SI (m, Pa, N/m3), angles in degrees unless a name says _rad.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .fits import at_bound
from .geometry import SiloGeometry

#: Empirical coefficient b of the hopper filling pressure ratio (6.3.2)
B_HOPPER = 0.2
#: Hopper shape factor S: 2 for a cone (6.3.1)
S_CONE = 2.0
#: Discharge factors of a slender silo, concentric discharge (5.2.2.2)
C_H_SLENDER = 1.15
C_W_SLENDER = 1.10
#: Bottom load magnifier at the transition (6.1.2, eq. 6.3; Class 2 value)
C_B_DEFAULT = 1.0

SOURCES = [
    "EN 1991-4:2006 Eurocode 1: Actions on structures, Part 4: Silos and tanks "
    "(clauses as cited; formulas read in the implementations below)",
    "github.com/keipalahniuk/silo-calcs sample/silo_calcs.py",
    "github.com/arturopala/encalmo structures/src/main/scala/org/encalmo/"
    "structures/eurocode/actions/silos/CircularSilos.scala",
    "github.com/sthanhe/engMan @Silo/Silo.m (sandTES Engineering Manual)",
    "dlubal.com knowledge base 001450: Loads on Silo Hopper According to EN 1991-4",
]


class EN1991Error(ValueError):
    """The case is outside what this module implements (message says why)."""


@dataclass(frozen=True)
class Material:
    """Stored solid for EN 1991-4: unit weight gamma [N/m3], stress ratio K,
    wall friction mu (vertical wall) and mu_h (hopper), internal friction
    phi_i [deg]; C_op: patch load reference factor (Annex E), or None."""

    gamma: float
    K: float
    mu: float
    mu_h: float
    phi_i: float
    C_op: float | None = None

    def __post_init__(self) -> None:
        for name in ("gamma", "K", "mu", "mu_h", "phi_i"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise EN1991Error(f"{name} must be a positive number, got {v!r}")
        if not self.phi_i < 90:
            raise EN1991Error(f"phi_i must be below 90 deg, got {self.phi_i!r}")
        if self.C_op is not None and not (math.isfinite(self.C_op) and self.C_op >= 0):
            raise EN1991Error(f"C_op must be >= 0, got {self.C_op!r}")


@dataclass(frozen=True)
class Shape:
    """Circular silo: d_c [m] inner diameter, h_c [m] transition to the
    equivalent surface, beta [deg] hopper half-angle from the vertical, h_h [m]
    apex to transition (beta and h_h None for a flat bottom)."""

    d_c: float
    h_c: float
    beta: float | None = None
    h_h: float | None = None

    @classmethod
    def from_geometry(cls, g: SiloGeometry) -> "Shape":
        """The paper's silo: the free surface is flat, so it is the equivalent
        surface and h_c is the bin height; h_h is Walker's transition_x."""
        return cls(d_c=g.bin_diameter, h_c=g.bin_height, beta=g.hopper_half_angle,
                   h_h=g.transition_x)

    @property
    def A_over_U(self) -> float:
        """Area over perimeter of the circular section [m] (= d_c/4)."""
        return self.d_c / 4.0

    @property
    def slenderness(self) -> float:
        """h_c/d_c"""
        return self.h_c / self.d_c

    @property
    def slenderness_class(self) -> str:
        """slender (>= 2), intermediate (1-2), squat (0.4-1), retaining (<= 0.4)."""
        s = self.slenderness
        if s >= 2.0:
            return "slender"
        if s > 1.0:
            return "intermediate"
        if s > 0.4:
            return "squat"
        return "retaining"


# --- vertical wall -----------------------------------------------------------
def janssen_depth(K: float, mu: float, A_over_U: float) -> float:
    """z_o = A/(U K mu) [m] (eq. 5.5)."""
    return A_over_U / (K * mu)


def filling_wall(z: np.ndarray | float, mat: Material, shape: Shape) -> dict[str, np.ndarray]:
    """Symmetrical filling pressures on the vertical wall at depth z [m] below
    the equivalent surface (5.2.1.1): p_hf, p_wf, p_vf [Pa], and z_o, p_ho."""
    if shape.slenderness_class != "slender":
        raise EN1991Error(
            f"h_c/d_c = {shape.slenderness:.3g}: {shape.slenderness_class} silo; only "
            "slender silos (h_c/d_c >= 2, 5.2) are implemented")
    z = np.asarray(z, dtype=float)
    z_o = janssen_depth(mat.K, mat.mu, shape.A_over_U)
    p_ho = mat.gamma * mat.K * z_o
    Y = 1.0 - np.exp(-np.clip(z, 0.0, None) / z_o)
    p_hf = p_ho * Y
    return {"p_hf": p_hf, "p_wf": mat.mu * p_hf, "p_vf": p_hf / mat.K,
            "z_o": z_o, "p_ho": p_ho}


def discharge_factors(shape: Shape, top_emptying: bool = False) -> tuple[float, float]:
    """(C_h, C_w) of 5.2.2.2: 1.0 for a silo emptied from the top, else the
    slender-silo values 1.15 and 1.10."""
    if top_emptying:
        return 1.0, 1.0
    if shape.slenderness_class != "slender":
        raise EN1991Error(f"discharge factors for a {shape.slenderness_class} silo "
                          "(5.3.2) are not implemented")
    return C_H_SLENDER, C_W_SLENDER


def patch_coefficients(C_op: float, e: float, shape: Shape) -> dict[str, float]:
    """C_pf (eq. 5.9) and C_pe (eq. 5.28) for an eccentricity e [m]; E = 2e/d_c."""
    E = 2.0 * e / shape.d_c
    shape_term = (1.0 + 2.0 * E * E) * (1.0 - math.exp(-1.5 * (shape.slenderness - 1.0)))
    return {"E": E, "C_pf": max(0.0, 0.21 * C_op * shape_term),
            "C_pe": max(0.0, 0.42 * C_op * shape_term)}


#: Outlet eccentricity over d_c beyond which EN 1991-4 has its separate rules
#: for discharge with a large eccentricity (5.2.4; UNCONFIRMED: from memory)
LARGE_ECCENTRICITY = 0.25


def patch_height(shape: Shape) -> float:
    """Height of the patch load zone s = pi d_c/16 [m] (5.2.1.2; silo-calcs
    rounds it to 0.2 d_c)."""
    return math.pi * shape.d_c / 16.0


def eccentric_discharge(e_o: float, shape: Shape, C_op: Sequence[float]) -> dict[str, Any]:
    """EN 1991-4's treatment of an eccentric outlet in a slender circular
    silo: the discharge patch load of 5.2.2.3, p_pe = C_pe p_he with E =
    2 e_o/d_c (the filling is flat: no filling eccentricity), spread as p_pe
    cos(theta) around a thin-walled circular silo over a height s, i.e. a
    first harmonic of amplitude C_pe relative to p_he, for each of the
    solid's patch reference factors C_op given (a property of a real solid,
    Annex E; the model has none).  Whether the outlet is a large eccentricity
    (e_o > 0.25 d_c, 5.2.4: not implemented) is reported."""
    if not (math.isfinite(e_o) and 0 <= e_o < shape.d_c / 2):
        raise EN1991Error(f"the outlet eccentricity must be in [0, d_c/2), got {e_o!r} m")
    if shape.slenderness_class != "slender":
        raise EN1991Error(f"the discharge patch of a {shape.slenderness_class} silo "
                          "(h_c/d_c < 2) is not implemented")
    ratio = e_o / shape.d_c
    return {"e_o": e_o, "e_o_over_d_c": ratio, "E": 2.0 * ratio,
            "patch_height": patch_height(shape),
            "distribution": "p_pe cos(theta), theta from the patch's centre (thin-walled "
                            "circular silo)",
            "C_pe": {f"{c:g}": patch_coefficients(c, e_o, shape)["C_pe"] for c in C_op},
            "large_eccentricity": ratio > LARGE_ECCENTRICITY,
            "large_eccentricity_rule": f"5.2.4: e_o > {LARGE_ECCENTRICITY} d_c "
                                       "(UNCONFIRMED; not implemented)"}


# --- hopper --------------------------------------------------------------------
def is_steep(beta: float, K: float, mu_h: float) -> bool:
    """Steep hopper test of 6.1 (eq. 6.1): tan(beta) < (1 - K)/(2 mu_h)."""
    return math.tan(math.radians(beta)) < (1.0 - K) / (2.0 * mu_h)


def effective_hopper_friction(beta: float, K: float) -> float:
    """Mobilised wall friction of a shallow hopper mu_heff = (1 - K)/(2 tan(beta))
    (6.4), not below 0 (K >= 1 mobilises none by this rule)."""
    return max(0.0, (1.0 - K) / (2.0 * math.tan(math.radians(beta))))


def filling_ratio(beta: float, mu_h: float, b: float = B_HOPPER) -> float:
    """F_f = 1 - b/(1 + tan(beta)/mu_h) (6.3.2); 1 - 0 = 1 when mu_h = 0."""
    if mu_h <= 0:
        return 1.0
    return 1.0 - b / (1.0 + math.tan(math.radians(beta)) / mu_h)


def discharge_ratio(beta: float, mu_h: float, phi_i: float) -> float:
    """F_e of 6.3.3 (Walker's passive ratio), needs phi_wh = atan(mu_h) < phi_i."""
    phi_wh = math.atan(mu_h)
    phi = math.radians(phi_i)
    if not phi_wh < phi:
        raise EN1991Error(f"F_e needs the hopper wall friction angle "
                          f"({math.degrees(phi_wh):.2f} deg) below phi_i ({phi_i:.2f} deg)")
    eps = phi_wh + math.asin(math.sin(phi_wh) / math.sin(phi))
    b2 = 2.0 * math.radians(beta)
    return (1.0 + math.sin(phi) * math.cos(eps)) / (1.0 - math.sin(phi) * math.cos(b2 + eps))


def hopper_exponent(F: float, mu_h: float, beta: float, S: float = S_CONE) -> float:
    """n = S (F mu_h cot(beta) + F) - 2 (6.3.1)."""
    cot = 1.0 / math.tan(math.radians(beta))
    return S * (F * mu_h * cot + F) - 2.0


def hopper_vertical_stress(x: np.ndarray | float, h_h: float, n: float, gamma: float,
                           p_vft: float) -> np.ndarray:
    """p_v(x) [Pa] at height x [m] above the apex (6.3.1); n = 1 is the limit
    gamma x ln(h_h/x) + p_vft x/h_h."""
    r = np.clip(np.asarray(x, dtype=float), 0.0, None) / h_h
    if abs(n - 1.0) < 1e-9:
        with np.errstate(divide="ignore", invalid="ignore"):
            body = np.where(r > 0, -gamma * h_h * r * np.log(np.where(r > 0, r, 1.0)), 0.0)
    else:
        body = gamma * h_h / (n - 1.0) * (r - r**n)
    return body + p_vft * r**n


def hopper_loads(x: np.ndarray | float, mat: Material, shape: Shape,
                 C_b: float = C_B_DEFAULT) -> dict[str, Any]:
    """Filling and discharge normal pressures on a conical hopper wall at
    heights x [m] above the apex: p_nf, p_ne [Pa] and the coefficients."""
    if shape.beta is None or shape.h_h is None:
        raise EN1991Error("no hopper (flat bottom): hopper loads do not apply")
    beta = shape.beta
    p_vft = C_b * float(filling_wall(shape.h_c, mat, shape)["p_vf"])
    steep = is_steep(beta, mat.K, mat.mu_h)
    out: dict[str, Any] = {"steep": steep, "C_b": C_b, "p_vft": p_vft,
                           "C_b_rule": "6.1.2 eq. 6.3: 1.0 (UNCONFIRMED for Action "
                                       "Assessment Class 1)",
                           "tan_beta": math.tan(math.radians(beta)),
                           "steep_limit": (1.0 - mat.K) / (2.0 * mat.mu_h)}
    if steep:
        F_f = filling_ratio(beta, mat.mu_h)
        n_f = S_CONE * (1.0 - B_HOPPER) * mat.mu_h / math.tan(math.radians(beta))
        F_e = discharge_ratio(beta, mat.mu_h, mat.phi_i)
        n_e = hopper_exponent(F_e, mat.mu_h, beta)
        out.update(mu_heff=mat.mu_h, discharge_rule="6.3.3")
    else:
        mu_eff = effective_hopper_friction(beta, mat.K)
        F_f = filling_ratio(beta, mu_eff)
        n_f = S_CONE * (1.0 - B_HOPPER) * mu_eff / math.tan(math.radians(beta))
        F_e, n_e = F_f, n_f
        out.update(mu_heff=mu_eff,
                   discharge_rule="6.4: discharge = filling (as sthanhe/engMan)")
    p_vf = hopper_vertical_stress(x, shape.h_h, n_f, mat.gamma, p_vft)
    p_ve = hopper_vertical_stress(x, shape.h_h, n_e, mat.gamma, p_vft)
    out.update(F_f=F_f, n_f=n_f, F_e=F_e, n_e=n_e, p_v_filling=p_vf, p_v_discharge=p_ve,
               p_nf=F_f * p_vf, p_ne=F_e * p_ve)
    return out


# --- a case ---------------------------------------------------------------------
def k_from_phi(phi_i: float) -> float:
    """K = 1.1 (1 - sin(phi_i)) (eq. 4.7, UNCONFIRMED: from memory of the standard)."""
    return 1.1 * (1.0 - math.sin(math.radians(phi_i)))


def _angles_source(fit: dict[str, Any], K: float | None) -> dict[str, Any]:
    """The fit whose angles (and, for K None, K) a material takes: the K-free
    fit's if K is None and fit.json has one, else fit.json's own."""
    return fit.get("K_free", fit) if K is None else fit


def material_from_fit(fit: dict[str, Any], rho: float, g: float, K: float | None = None,
                      C_op: float | None = None) -> Material:
    """EN 1991-4 material from a fit.json: mu = tan(phi_w bin), mu_h = tan(phi_w
    hopper), phi_i = phi (Walker), gamma = rho g.  K None: the K-free fit's
    K with that fit's angles (a consistent set) if fit.json has one, else
    fit.json's own K and angles; K given: fit.json's angles with it."""
    src = _angles_source(fit, K)
    K = float(src["K"]) if K is None else K
    return Material(gamma=rho * g, K=K, mu=math.tan(math.radians(src["phi_w_bin"])),
                    mu_h=math.tan(math.radians(src["phi_w_hopper"])),
                    phi_i=float(src["phi"]), C_op=C_op)


@dataclass
class DesignLoads:
    """EN 1991-4 loads along the wall of a silo geometry (mesh coordinates)."""

    geometry: SiloGeometry
    material: Material
    K_source: str
    z_bin: np.ndarray
    p_hf: np.ndarray
    p_he: np.ndarray
    z_hopper: np.ndarray
    p_nf: np.ndarray
    p_ne: np.ndarray
    coefficients: dict[str, Any]

    def summary(self) -> dict[str, Any]:
        """JSON-ready inputs, coefficients and the curves."""
        return {
            "material": asdict(self.material), "K_source": self.K_source,
            "shape": asdict(Shape.from_geometry(self.geometry)),
            "coefficients": self.coefficients,
            "bin": {"z": self.z_bin.tolist(), "p_hf": self.p_hf.tolist(),
                    "p_he": self.p_he.tolist()},
            "hopper": {"z": self.z_hopper.tolist(), "p_nf": self.p_nf.tolist(),
                       "p_ne": self.p_ne.tolist()},
        }


def design_loads(geometry: SiloGeometry, mat: Material, K_source: str = "given",
                 n: int = 101, C_b: float = C_B_DEFAULT) -> DesignLoads:
    """Filling and discharge normal pressures on the bin and hopper walls of
    the silo, sampled at n heights each (z in mesh coordinates, outlet z = 0)."""
    shape = Shape.from_geometry(geometry)
    z_bin = np.linspace(geometry.hopper_height, geometry.free_surface_height, n)
    wall = filling_wall(geometry.free_surface_height - z_bin, mat, shape)
    C_h, C_w = discharge_factors(shape)
    z_hop = np.linspace(0.0, geometry.hopper_height, n)
    hop = hopper_loads(geometry.x_above_apex(z_hop), mat, shape, C_b=C_b)
    coeff: dict[str, Any] = {
        "slenderness": shape.slenderness, "slenderness_class": shape.slenderness_class,
        "z_o": wall["z_o"], "p_ho": wall["p_ho"], "C_h": C_h, "C_w": C_w,
        **{k: v for k, v in hop.items() if not isinstance(v, np.ndarray)},
    }
    if mat.C_op is not None:
        coeff["patch"] = patch_coefficients(mat.C_op, 0.0, shape)
    else:
        coeff["patch"] = "not computed: no C_op (the solid's patch load reference factor)"
    return DesignLoads(geometry=geometry, material=mat, K_source=K_source, z_bin=z_bin,
                       p_hf=wall["p_hf"], p_he=C_h * wall["p_hf"], z_hopper=z_hop,
                       p_nf=hop["p_nf"], p_ne=hop["p_ne"], coefficients=coeff)


def fit_at_bound(fit: dict[str, Any], K: float | None = None) -> list[str]:
    """The angles that :func:`material_from_fit` takes (the K-free fit's for
    K None, if fit.json has one, else fit.json's own) that are on a bound of
    the fits' search (:func:`granularfoam.fits.at_bound`): not material
    values."""
    return at_bound(_angles_source(fit, K))


def case_design_loads(fit: dict[str, Any], geometry: SiloGeometry, rho: float,
                      g: float) -> dict[str, DesignLoads]:
    """The two variants written by granularfoam-results: K fitted to the
    computed bin ("fitted K") and K from phi_i by eq. 4.7 ("K from phi_i").
    A variant whose angles are on a bound of their fit is left out (phi =
    89 deg is no material: K = 1.1 (1 - sin phi) = 1.7e-4, and phi_i enters
    the hopper's F_e)."""
    variants: dict[str, DesignLoads] = {}
    if not fit_at_bound(fit):
        fitted = material_from_fit(fit, rho, g)
        src = ("K-free Janssen/Walker fit (its K, phi_w and phi)" if "K_free" in fit
               else "fit.json (its K, phi_w and phi)")
        variants["fitted_K"] = design_loads(geometry, fitted, src)
    if not fit_at_bound(fit, K=0.0):
        en = material_from_fit(fit, rho, g, K=k_from_phi(float(fit["phi"])))
        variants["K_from_phi"] = design_loads(
            geometry, en, "K = 1.1 (1 - sin phi_i), eq. 4.7 (UNCONFIRMED)")
    return variants


def compare(loads: DesignLoads, z: np.ndarray, sigma_n: np.ndarray,
            patch: np.ndarray, top_corner: float = 0.03) -> dict[str, float]:
    """Computed sigma_n against the EN discharge load at the computed wall
    faces (EN curves interpolated): the maxima of each and the largest
    ratio, bin and hopper.  Faces within top_corner [m] of the free surface
    are left out (the stress singularity at the top corner, where the EN
    load goes to 0)."""
    z, s = np.asarray(z), np.asarray(sigma_n)
    keep = z < loads.geometry.free_surface_height - top_corner
    out: dict[str, float] = {}
    for part, zz, pe in (("binWall", loads.z_bin, loads.p_he),
                         ("hopperWall", loads.z_hopper, loads.p_ne)):
        m = (patch == part) & keep
        if not m.any():
            continue
        en = np.interp(z[m], zz, pe)
        ok = en > 0
        i = int(np.argmax(s[m][ok] / en[ok]))
        out[f"{part}_max_sigma_n"] = float(s[m].max())
        out[f"{part}_max_EN_discharge"] = float(pe.max())
        out[f"{part}_max_ratio_computed_to_EN"] = float((s[m][ok] / en[ok])[i])
        out[f"{part}_z_of_max_ratio"] = float(z[m][ok][i])
    return out


def write_design_loads(fit: dict[str, Any], geometry: SiloGeometry, rho: float, g: float,
                       path: str | Path, profile: Any = None) -> dict[str, DesignLoads]:
    """Write en1991.json (both variants, their comparison with the profile)."""
    variants = case_design_loads(fit, geometry, rho, g)
    doc: dict[str, Any] = {"standard": "EN 1991-4:2006", "sources": SOURCES,
                           "units": {"pressures": "Pa", "lengths": "m", "angles": "deg"},
                           "values": "mean (computed) material values, no conversion "
                                     "factors; gamma = rho g"}
    for name, loads in variants.items():
        doc[name] = loads.summary()
        if profile is not None:
            doc[name]["comparison"] = compare(loads, profile.z, profile.sigma_n,
                                              profile.patch)
    for name, K in (("fitted_K", None), ("K_from_phi", 0.0)):
        if name not in variants:
            src = _angles_source(fit, K)
            bound = at_bound(src)
            doc[name] = {"skipped": "the fit's " + ", ".join(
                f"{b} ({float(src[b]):.4g} deg)" for b in bound) + " on a bound of its "
                "search, not material values: no loads computed from them",
                "fit_at_bound": bound}
    Path(path).write_text(json.dumps(doc, indent=2) + "\n")
    return variants


def draw_design_loads(ax: Any, variants: dict[str, DesignLoads]) -> None:
    """EN 1991-4 curves on a sigma_n [kPa] vs z [m] axes: filling dashed,
    discharge solid (fitted K), discharge with K from phi_i dotted."""
    main = variants.get("fitted_K")
    if main is not None:
        c = "tab:green"
        K = main.material.K
        ax.plot(np.concatenate([main.p_nf, main.p_hf]) / 1e3,
                np.concatenate([main.z_hopper, main.z_bin]), "--", color=c, lw=1,
                label=f"EN 1991-4 filling (K = {K:.2f})")
        ax.plot(np.concatenate([main.p_ne, main.p_he]) / 1e3,
                np.concatenate([main.z_hopper, main.z_bin]), "-", color=c, lw=1.2,
                label=f"EN 1991-4 discharge (K = {K:.2f})")
    alt = variants.get("K_from_phi")
    if alt is not None:
        ax.plot(np.concatenate([alt.p_ne, alt.p_he]) / 1e3,
                np.concatenate([alt.z_hopper, alt.z_bin]), ":", color="tab:purple",
                lw=1.2, label=f"EN discharge, K(phi_i) = {alt.material.K:.2f}")


def add_to_results(fig: Any, fit: dict[str, Any], geometry: SiloGeometry, rho: float,
                   g: float, profile: Any, out_dir: str | Path,
                   name: str = "wallNormalStress.png") -> dict[str, Any]:
    """granularfoam-results' EN 1991-4 step: en1991.json in out_dir and the
    design curves drawn on the wall-normal-stress figure (saved again).  A
    case outside what is implemented gets en1991.json with the reason and an
    unchanged figure."""
    out = Path(out_dir)
    try:
        variants = write_design_loads(fit, geometry, rho, g, out / "en1991.json", profile)
    except EN1991Error as e:
        doc = {"standard": "EN 1991-4:2006", "skipped": str(e)}
        (out / "en1991.json").write_text(json.dumps(doc, indent=2) + "\n")
        return doc
    ax = fig.axes[0]
    draw_design_loads(ax, variants)
    ax.relim()
    ax.autoscale(axis="x")
    ax.set_xlim(left=0)
    ax.legend(loc="lower right", fontsize=7, frameon=False)
    fig.savefig(out / name, dpi=150)
    return {k: v.coefficients for k, v in variants.items()}


if __name__ == "__main__":
    # a library module: its command is granularfoam-results
    print("granularfoam.en1991 has no command of its own: granularfoam-results CASE "
          "writes en1991.json (the EN 1991-4 loads) with the other results "
          "(docs/engineering.md)", file=sys.stderr)
    raise SystemExit(2)
