# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""navierSlip: the Navier slip wall condition against analytic Poiseuille flow.

Fully developed flow through a one-cell-long cyclic channel (or pipe) driven
by the ``meanVelocityForce`` fvOption of Debian's simpleFoam (Newtonian,
laminar).  The option adjusts the body force G (= -dp/dx, kinematic) until the
mean velocity is Ubar and writes G to <time>/uniform/momentumSourceProperties.

Plane channel, walls at y = +-h, slip length lambda:
    u(y) = G/(2 nu) (h^2 - y^2) + lambda G h/nu,   Ubar = G h/nu (h/3 + lambda)
Pipe of radius R (wedge mesh):
    u(r) = G/(4 nu) (R^2 - r^2) + lambda G R/(2 nu),
    Ubar = G R^2/(8 nu) + lambda G R/(2 nu)

The finite-volume solution of the channel is also known exactly: the
two-point wall flux equals the exact wall stress (global force balance), so the
slip velocity is exact and the whole profile is shifted by G dy^2/(8 nu):
    G_h = Ubar nu / (h (h/3 + lambda) + dy^2/6)
which the tests check to round-off.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile, FoamFile

from conftest import CASES, copy_case, foam, mpirun

NU = 0.01      # [m2/s] transportProperties
H = 0.5        # [m] channel half-width
R = 0.5        # [m] pipe radius
UBAR = 1.0     # [m/s] meanVelocityForce Ubar


# --------------------------------------------------------------------------
# Analytic solutions
# --------------------------------------------------------------------------

def channel_gradient(lam: float, h: float = H) -> float:
    """Body force G [m/s2] giving mean velocity UBAR in a slip channel."""
    return UBAR*NU/(h*(h/3 + lam))


def channel_discrete_gradient(lam: float, dy: float, h: float = H) -> float:
    """G of the exact finite-volume solution on a uniform mesh of spacing dy."""
    return UBAR*NU/(h*(h/3 + lam) + dy**2/6)


def channel_velocity(y: np.ndarray, G: float, lam: float, h: float = H) -> np.ndarray:
    """Plane Poiseuille profile with Navier slip on both walls [m/s]."""
    return G/(2*NU)*(h**2 - y**2) + lam*G*h/NU


def pipe_gradient(lam: float) -> float:
    """Body force G [m/s2] giving mean velocity UBAR in a slip pipe."""
    return UBAR/(R**2/(8*NU) + lam*R/(2*NU))


def pipe_velocity(r: np.ndarray, G: float, lam: float) -> np.ndarray:
    """Hagen-Poiseuille profile with Navier slip [m/s]."""
    return G/(4*NU)*(R**2 - r**2) + lam*G*R/(2*NU)


# --------------------------------------------------------------------------
# Running the cases
# --------------------------------------------------------------------------

def latest_time(case: Path) -> Path:
    times = [d for d in case.iterdir()
             if d.is_dir() and d.name.replace(".", "", 1).isdigit()]
    return max(times, key=lambda d: float(d.name))


def set_wall(case: Path, patch: str = "walls", **entries) -> None:
    """Set entries of the U boundary condition of ``patch`` in 0/U."""
    U = FoamFieldFile(case / "0" / "U")
    for key, value in entries.items():
        U.boundary_field[patch][key] = value


def run_flow(case: Path, n: int | None = None, mesh_key: str = "ny",
             transform: list[str] | None = None, np_: int = 1) -> dict:
    """blockMesh, [transformPoints], simpleFoam; return the final fields."""
    if n is not None:
        FoamFile(case / "system" / "blockMeshDict")[mesh_key] = n
    foam("blockMesh", case)
    if transform:
        foam(["transformPoints", *transform], case)
    if np_ > 1:
        foam("decomposePar", case)
        mpirun(np_, "simpleFoam", case)
        foam("reconstructPar -latestTime", case)
    else:
        foam("simpleFoam", case)
    foam("postProcess -func writeCellCentres -latestTime", case)
    t = latest_time(case)
    U = FoamFieldFile(t / "U")
    return {
        "C": np.asarray(FoamFieldFile(t / "C").internal_field, dtype=float),
        "U": np.asarray(U.internal_field, dtype=float),
        "Uwall": np.atleast_2d(np.asarray(U.boundary_field["walls"]["value"],
                                            dtype=float)),
        "G": float(FoamFile(t / "uniform" / "momentumSourceProperties")["gradient"]),
    }


def channel_case(case_dir: Path, tag: str, ny: int, lam, **wall) -> dict:
    case = copy_case("bc_channel", case_dir / tag)
    set_wall(case, slipLength=lam, **wall)
    return run_flow(case, ny)


def profile_error(res: dict, G: float, lam: float) -> float:
    """Max |u - u_exact| over the cells, relative to Ubar."""
    y = res["C"][:, 1]
    return float(np.max(np.abs(res["U"][:, 0] - channel_velocity(y, G, lam)))/UBAR)


# --------------------------------------------------------------------------
# Plane channel
# --------------------------------------------------------------------------

@pytest.mark.parametrize("lam", [0.0, 0.01, 0.05, 0.5, 5.0])
def test_plane_poiseuille_slip_lengths(case_dir, lam):
    """Profile, slip velocity and driving gradient against the analytic solution."""
    ny = 40
    res = channel_case(case_dir, "channel", ny, lam)
    G = channel_gradient(lam)

    # Within 1% of the continuum solution
    assert abs(res["G"] - G)/G < 0.01
    assert profile_error(res, G, lam) < 0.01
    u_slip = lam*G*H/NU
    assert np.allclose(res["Uwall"][:, 0], u_slip, rtol=0.01, atol=1e-12)

    # ... and exactly the finite-volume solution (round-off)
    Gh = channel_discrete_gradient(lam, 2*H/ny)
    assert res["G"] == pytest.approx(Gh, rel=1e-9)
    assert np.allclose(res["Uwall"][:, 0], lam*Gh*H/NU, rtol=1e-9, atol=1e-12)
    assert np.allclose(res["Uwall"][:, 1:], 0, atol=1e-12)   # v.n = 0


def test_plane_poiseuille_convergence(case_dir):
    """Second-order convergence on 3 meshes (profile and driving gradient)."""
    lam = 0.05
    G = channel_gradient(lam)
    rows = []
    for ny in (10, 20, 40):
        res = channel_case(case_dir, f"ny{ny}", ny, lam)
        rows.append((ny, profile_error(res, G, lam), abs(res["G"] - G)/G))
    orders_u = [math.log2(a[1]/b[1]) for a, b in zip(rows, rows[1:])]
    orders_G = [math.log2(a[2]/b[2]) for a, b in zip(rows, rows[1:])]
    print("\nny  err_u/Ubar  err_G/G")
    for row in rows:
        print(f"{row[0]:3d} {row[1]:.3e} {row[2]:.3e}")
    print("orders u:", orders_u, "G:", orders_G)
    for p in orders_u + orders_G:
        assert 1.9 < p < 2.1


def test_nonuniform_slip_length(case_dir):
    """Different slip lengths on the two walls (a per-face field)."""
    lam1, lam2 = 0.02, 0.2            # bottom (y = -h), top (y = +h)
    ny = 40
    case = copy_case("bc_channel", case_dir)
    # face order of the walls patch: bottom, top (blockMeshDict)
    U = case / "0" / "U"
    U.write_text(U.read_text().replace(
        "slipLength      0.05;",
        f"slipLength      nonuniform List<scalar> 2({lam1} {lam2});"))
    res = run_flow(case, ny)

    # u = G/(2nu)(h^2 - y^2) + a + b y with u(-h) = lam1 u'(-h), u(h) = -lam2 u'(h)
    def shape(G):
        b = (lam2 - lam1)*G*H/(NU*(2*H + lam1 + lam2))
        a = lam2*G*H/NU - b*(H + lam2)
        return a, b
    a1, b1 = shape(1.0)
    G = UBAR/(H**2/(3*NU) + a1)
    a, b = a1*G, b1*G
    y = res["C"][:, 1]
    u = G/(2*NU)*(H**2 - y**2) + a + b*y
    assert abs(res["G"] - G)/G < 0.01
    assert np.max(np.abs(res["U"][:, 0] - u)) < 0.01*UBAR
    assert res["Uwall"][0, 0] == pytest.approx(a - b*H, rel=0.01)
    assert res["Uwall"][1, 0] == pytest.approx(a + b*H, rel=0.01)


def test_time_varying_slip_length(case_dir):
    """slipLength as a Function1 of time: ramped from 0 to 0.05 by t = 100."""
    lam, ny = 0.05, 20
    case = copy_case("bc_channel", case_dir)
    U = case / "0" / "U"
    U.write_text(U.read_text().replace(
        "slipLength      0.05;",
        "slipLength      table ((0 0) (100 0.05) (1000 0.05));"))
    res = run_flow(case, ny)
    assert res["G"] == pytest.approx(channel_discrete_gradient(lam, 2*H/ny), rel=1e-9)


def test_negative_slip_length_is_fatal(case_dir):
    case = copy_case("bc_channel", case_dir)
    set_wall(case, slipLength=-0.01)
    foam("blockMesh", case)
    proc = foam("simpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "FOAM FATAL IO ERROR" in proc.stdout
    assert "slipLength" in proc.stdout


@pytest.mark.parametrize("entry, message", [
    ("frm fullStrain;", "Unknown keyword frm (did you mean form?)"),
    ("slipLenght 0.01;", "Unknown keyword slipLenght (did you mean slipLength?)"),
])
def test_misspelt_keyword_is_fatal(case_dir, entry, message):
    """A misspelt optional keyword of the condition would be ignored (form's
    default used): an error naming it, the closest keyword and the file."""
    case = copy_case("bc_channel", case_dir)
    U = case / "0" / "U"
    text = U.read_text()
    assert text.count("slipLength      0.05;") == 1
    U.write_text(text.replace("slipLength      0.05;", f"slipLength      0.05;\n        {entry}"))
    foam("blockMesh", case)
    proc = foam("simpleFoam", case, check=False)
    assert proc.returncode != 0
    assert "FOAM FATAL IO ERROR" in proc.stdout and message in proc.stdout, proc.stdout[-1500:]
    assert "0/U" in proc.stdout


# --------------------------------------------------------------------------
# Wedge pipe, rotated 3-D channel, full-strain form
# --------------------------------------------------------------------------

def pipe_case(case_dir: Path, tag: str, nr: int, lam: float, **wall) -> dict:
    case = copy_case("bc_pipe", case_dir / tag)
    set_wall(case, slipLength=lam, **wall)
    return run_flow(case, nr, mesh_key="nr")


@pytest.mark.parametrize("lam", [0.0, 0.05, 0.5])
def test_pipe_wedge(case_dir, lam):
    """Axisymmetric pipe on a 5-degree wedge mesh."""
    res = pipe_case(case_dir, "pipe", 40, lam)
    G = pipe_gradient(lam)
    r = np.hypot(res["C"][:, 0], res["C"][:, 1])
    u = pipe_velocity(r, G, lam)
    assert abs(res["G"] - G)/G < 0.01
    assert np.max(np.abs(res["U"][:, 2] - u)) < 0.01*UBAR
    assert res["Uwall"][0, 2] == pytest.approx(lam*G*R/(2*NU), rel=0.01, abs=1e-12)
    # v.n = 0 on the wall (its normal is the radial direction x)
    assert abs(res["Uwall"][0, 0]) < 1e-12


def rodrigues(axis, angle_deg: float) -> np.ndarray:
    """Rotation tensor about ``axis`` by ``angle_deg`` (right hand)."""
    k = np.asarray(axis, dtype=float)
    k /= np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = math.radians(angle_deg)
    return np.eye(3) + math.sin(a)*K + (1 - math.cos(a))*K @ K


def rotated_channel(case_dir: Path, lam: float, form: str = "normalGradient",
                    np_: int = 1) -> tuple[dict, np.ndarray, np.ndarray]:
    axis, angle = (1.0, 2.0, 3.0), 37.0
    Q = rodrigues(axis, angle)
    e_flow, n_wall = Q @ [1, 0, 0], Q @ [0, 1, 0]
    case = copy_case("bc_channel", case_dir)
    shutil.copytree(CASES / "bc_channel3d", case, dirs_exist_ok=True)
    set_wall(case, slipLength=lam, form=form)
    FoamFile(case / "constant" / "fvOptions")["momentumSource"]["Ubar"] = UBAR*e_flow
    res = run_flow(case, 20, transform=[
        "-rotate-angle", f"(({axis[0]} {axis[1]} {axis[2]}) {angle})"], np_=np_)
    return res, e_flow, n_wall


def test_rotated_channel_3d(case_dir):
    """The channel rotated in 3-D (walls along no axis): the same solution."""
    lam, ny = 0.05, 20
    res, e_flow, n_wall = rotated_channel(case_dir, lam)
    # The mesh really is rotated: the wall normal is along no axis
    assert np.min(np.abs(n_wall)) > 0.2
    y = res["C"] @ n_wall
    u = res["U"] @ e_flow
    Gh = channel_discrete_gradient(lam, 2*H/ny)
    assert res["G"] == pytest.approx(Gh, rel=1e-8)
    assert np.max(np.abs(u - channel_velocity(y, Gh, lam) - Gh*(2*H/ny)**2/(8*NU))) < 1e-8
    # no velocity off the flow direction, slip velocity along it (to the
    # ~1e-7 by which transformPoints' rotation differs from ours)
    assert np.max(np.abs(res["U"] - np.outer(u, e_flow))) < 1e-6
    assert np.allclose(res["Uwall"], lam*Gh*H/NU*e_flow, atol=1e-6)
    # v.n = 0 on the walls to round-off, whatever the orientation
    assert np.max(np.abs(res["Uwall"] @ n_wall)) < 1e-6


@pytest.mark.parametrize("geometry", ["channel", "pipe"])
def test_full_strain_form_on_straight_walls(case_dir, geometry):
    """fullStrain = normalGradient when the walls have no curvature along the flow.

    n.grad(v)^T is the tangential derivative of v.n, which vanishes on the
    flat walls and, for swirl-free flow, on the wedge pipe's wall too.
    """
    run = channel_case if geometry == "channel" else pipe_case
    a = run(case_dir, "normal", 20, 0.05)
    b = run(case_dir, "full", 20, 0.05, form="fullStrain")
    assert b["G"] == pytest.approx(a["G"], rel=1e-9)
    assert np.allclose(b["U"], a["U"], rtol=0, atol=1e-9)


def test_rotated_channel_full_strain(case_dir):
    """fullStrain on the rotated 3-D channel: same profile as normalGradient."""
    lam, ny = 0.05, 20
    res, e_flow, n_wall = rotated_channel(case_dir, lam, form="fullStrain")
    assert res["G"] == pytest.approx(channel_discrete_gradient(lam, 2*H/ny), rel=1e-8)


# --------------------------------------------------------------------------
# Lid-driven cavity: the limits, partialSlip equivalence, parallel
# --------------------------------------------------------------------------

def cavity(case_dir: Path, tag: str, wall: dict, np_: int = 1,
           method: str = "simple") -> dict:
    """Run the graded lid-driven cavity with ``wall`` as the fixedWalls BC."""
    case = copy_case("bc_cavity", case_dir / tag)
    U = case / "0" / "U"
    entries = "".join(f"        {k:<15} {v};\n" for k, v in wall.items())
    text, n = re.subn(r"    fixedWalls\n    \{.*?\n    \}",
                      "    fixedWalls\n    {\n" + entries + "    }",
                      U.read_text(), flags=re.S)
    assert n == 1
    U.write_text(text)
    foam("blockMesh", case)
    if np_ > 1:
        FoamFile(case / "system" / "decomposeParDict")["method"] = method
        foam("decomposePar", case)
        mpirun(np_, "pimpleFoam", case)
        foam("reconstructPar -latestTime", case)
    else:
        foam("pimpleFoam", case)
    t = latest_time(case)
    assert t.name != "0"
    U = FoamFieldFile(t / "U")
    return {
        "case": case,
        "U": np.asarray(U.internal_field, dtype=float),
        "p": np.asarray(FoamFieldFile(t / "p").internal_field, dtype=float),
        "Uwall": np.asarray(U.boundary_field["fixedWalls"]["value"], dtype=float)
                 if "value" in U.boundary_field["fixedWalls"] else None,
    }


def test_zero_slip_length_is_no_slip(case_dir):
    """slipLength 0 gives the same fields as OpenFOAM's noSlip."""
    a = cavity(case_dir, "navier", {"type": "navierSlip", "slipLength": 0,
                                    "value": "uniform (0 0 0)"})
    b = cavity(case_dir, "noSlip", {"type": "noSlip"})
    print("\nmax |U_navier - U_noSlip| =", np.max(np.abs(a["U"] - b["U"])),
          " max |p diff| =", np.max(np.abs(a["p"] - b["p"])))
    assert np.max(np.abs(b["U"])) > 0.1          # the cavity flows
    assert np.allclose(a["U"], b["U"], rtol=0, atol=1e-13)
    assert np.allclose(a["p"], b["p"], rtol=0, atol=1e-13)
    assert np.all(np.atleast_2d(a["Uwall"]) == 0)


def test_huge_slip_length_is_slip(case_dir):
    """A huge slipLength tends to OpenFOAM's slip."""
    a = cavity(case_dir, "navier", {"type": "navierSlip", "slipLength": 1e12,
                                    "value": "uniform (0 0 0)"})
    b = cavity(case_dir, "slip", {"type": "slip"})
    c = cavity(case_dir, "noSlip", {"type": "noSlip"})
    diff = np.max(np.abs(a["U"] - b["U"]))
    print("\nmax |U_navier(1e12) - U_slip| =", diff,
          " (slip vs noSlip:", np.max(np.abs(b["U"] - c["U"])), ")")
    assert np.max(np.abs(b["U"] - c["U"])) > 0.1  # slip and no-slip differ
    assert diff < 1e-8


def wall_geometry(case: Path, patch: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """deltaCoeffs 1/(n.(Cf - Cc)), wall cells and unit normals of ``patch``.

    From the mesh files only (cell and face centres, owner, boundary).
    """
    foam("postProcess -func writeCellCentres -time 0", case)
    C = FoamFieldFile(case / "0" / "C")
    Cc = np.asarray(C.internal_field, dtype=float)
    Cf = np.asarray(C.boundary_field[patch]["value"], dtype=float)
    boundary = dict(FoamFile(case / "constant" / "polyMesh" / "boundary")[None])
    start, n = boundary[patch]["startFace"], boundary[patch]["nFaces"]
    owner = np.asarray(FoamFile(case / "constant" / "polyMesh" / "owner")[None])
    cells = owner[start:start + n]
    d = Cf - Cc[cells]
    # the cavity's walls are axis-aligned: d is normal to the wall
    normals = d/np.linalg.norm(d, axis=1)[:, None]
    return 1/np.linalg.norm(d, axis=1), cells, normals


def test_equals_partial_slip(case_dir):
    """Same fields as partialSlip with valueFraction = 1/(1 + lambda Delta)."""
    lam = 0.002
    a = cavity(case_dir, "navier", {"type": "navierSlip", "slipLength": lam,
                                    "value": "uniform (0 0 0)"})
    delta, cells, normals = wall_geometry(a["case"], "fixedWalls")
    assert np.ptp(delta) > 100              # graded: the faces differ
    vf = 1/(1 + lam*delta)
    vf_entry = f"nonuniform List<scalar> {len(vf)}(" + " ".join(
        f"{v:.17g}" for v in vf) + ")"
    b = cavity(case_dir, "partialSlip", {"type": "partialSlip",
                                         "valueFraction": vf_entry,
                                         "value": "uniform (0 0 0)"})
    diff = np.max(np.abs(a["U"] - b["U"]))
    print("\nmax |U_navier - U_partialSlip| =", diff)
    assert np.max(np.abs(b["U"])) > 0.1
    assert np.allclose(a["U"], b["U"], rtol=0, atol=1e-12)
    assert np.allclose(a["p"], b["p"], rtol=0, atol=1e-12)
    # The written value is the slip velocity (1 - vf) (I - nn).U_cell
    Uc = a["U"][cells]
    Ut = Uc - np.sum(Uc*normals, axis=1)[:, None]*normals
    assert np.allclose(a["Uwall"], (1 - vf)[:, None]*Ut, rtol=0, atol=1e-12)
    assert np.max(np.abs(a["Uwall"])) > 0.01    # a slip length really slips


@pytest.mark.parametrize("form,method", [("normalGradient", "simple"),
                                         ("normalGradient", "scotch"),
                                         ("fullStrain", "simple")])
def test_parallel_equals_serial(case_dir, form, method):
    """The walls split across 2 ranks give the serial result."""
    wall = {"type": "navierSlip", "slipLength": 0.002, "form": form,
            "value": "uniform (0 0 0)"}
    a = cavity(case_dir, "serial", wall)
    b = cavity(case_dir, "parallel", wall, np_=2, method=method)
    # the wall patch really is split
    sizes = [dict(FoamFile(b["case"] / f"processor{i}" / "constant" / "polyMesh"
                           / "boundary")[None])["fixedWalls"]["nFaces"]
             for i in range(2)]
    assert min(sizes) > 0 and sum(sizes) == 60
    assert f"Selecting decompositionMethod {method}" in \
        (b["case"] / "log.decomposePar").read_text()
    print(f"\nfixedWalls faces per rank ({method}):", sizes,
          " max |U_par - U_ser| =", np.max(np.abs(a["U"] - b["U"])))
    assert np.allclose(a["U"], b["U"], rtol=0, atol=1e-10)
    assert np.allclose(a["Uwall"], b["Uwall"], rtol=0, atol=1e-10)
