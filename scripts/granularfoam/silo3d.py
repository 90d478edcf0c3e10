# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's silo in full 3-D with an eccentric outlet (gmsh OCC, tetrahedra).

The bin is a cylinder of radius R from z = hopper_height to the free
surface; the hopper is the ruled solid from the outlet circle (radius r_o,
centre (e, 0) on the floor z = 0) to the bin's circle at the transition:
with e = 0 it is the paper's cone, with e > 0 its wall is steepest on the
side of the outlet.  The two volumes are meshed with tetrahedra (gmsh,
characteristic length h) and kept as cellZones bin and hopper.  Patches:
binWall, hopperWall (wall), outlet, top (patch), as in the axisymmetric
silo, so the silo tutorial's fields and function objects apply unchanged.

``python -m granularfoam.silo3d CASE [--eccentricity E] [--size H]`` meshes a
case; ``python -m granularfoam.silo3d CASE --report [--time T]`` writes
CASE/results/silo3D.json: sigma_n's first harmonic around rings of wall
faces (:func:`circumferential`) at the steady time (file steadyTime,
written by Allrun; else the latest), beside EN 1991-4's discharge patch for
the outlet's eccentricity (granularfoam.en1991.eccentric_discharge).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import gmsh
import numpy as np

from . import en1991
from .case import write_mesh_top_inflow
from .geometry import SiloGeometry
from .gmshcase import save_msh
from .mesh import check_mesh, msh_to_case
from .results import read_wall_profile

#: Heights [m] of the report's rings of wall faces: four in the hopper, four in the bin
RING_HEIGHTS = (0.15, 0.3, 0.6, 0.9, 1.2, 1.6, 2.0, 2.3)
#: Height of a ring [m]
RING_DZ = 0.1
#: Patch load reference factors C_op of real solids (EN 1991-4 Annex E as
#: silo-calcs lists them: sand 0.4, cement 0.5); the model's solid has none
C_OP_EXAMPLES = (0.4, 0.5)
PATCH_TYPES = {"binWall": "wall", "hopperWall": "wall", "outlet": "patch", "top": "patch"}
MSH_NAME = "silo3D.msh"


@dataclass(frozen=True)
class Silo3D:
    """The axisymmetric silo's sizes, an outlet eccentricity e [m] and the cell size h [m]."""

    geometry: SiloGeometry = SiloGeometry()
    eccentricity: float = 0.1
    size: float = 0.05

    def __post_init__(self) -> None:
        g = self.geometry
        if not (math.isfinite(self.eccentricity) and self.eccentricity >= 0):
            raise ValueError(f"eccentricity must be >= 0, got {self.eccentricity!r} m")
        if self.eccentricity + g.outlet_radius >= g.bin_radius:
            raise ValueError(f"the outlet (centre {self.eccentricity} m, radius "
                             f"{g.outlet_radius} m) must lie inside the bin radius "
                             f"{g.bin_radius} m")
        if not (math.isfinite(self.size) and 0 < self.size < g.bin_radius):
            raise ValueError(f"size must be in (0, bin_radius), got {self.size!r} m")


def write_silo3d_msh(path: str | Path, s: Silo3D) -> Path:
    """Tetrahedral msh 2.2 of the 3-D silo (module docstring)."""
    g = s.geometry
    R, r0, Hh, H = g.bin_radius, g.outlet_radius, g.hopper_height, g.free_surface_height
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("silo3D")
        occ = gmsh.model.occ
        c_out = occ.addCircle(s.eccentricity, 0, 0, r0)
        c_tr = occ.addCircle(0, 0, Hh, R)
        w_out, w_tr = occ.addCurveLoop([c_out]), occ.addCurveLoop([c_tr])
        hopper = occ.addThruSections([w_out, w_tr], makeSolid=True, makeRuled=True)
        bin_ = occ.addCylinder(0, 0, Hh, 0, 0, H - Hh, R)
        out, _ = occ.fragment(hopper, [(3, bin_)])
        occ.synchronize()
        vols = [t for d, t in out if d == 3]
        if len(vols) != 2:
            raise RuntimeError(f"gmsh: expected 2 volumes, got {vols}")
        zc = {v: gmsh.model.occ.getCenterOfMass(3, v)[2] for v in vols}
        v_hop, v_bin = sorted(vols, key=lambda v: zc[v])
        groups: dict[str, list[int]] = {k: [] for k in PATCH_TYPES}
        tol = 1e-6 * H
        for dim, tag in gmsh.model.getEntities(2):
            up, down = gmsh.model.getAdjacencies(2, tag)
            if len(up) != 1:
                continue                      # the transition: between the volumes
            x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(2, tag)
            if abs(z1 - z0) < tol:
                groups["outlet" if abs(z0) < tol else "top"].append(tag)
            elif up[0] == v_bin:
                groups["binWall"].append(tag)
            else:
                groups["hopperWall"].append(tag)
        for name, tags in groups.items():
            if not tags:
                raise RuntimeError(f"gmsh: no {name} surface")
            gmsh.model.addPhysicalGroup(2, tags, name=name)
        gmsh.model.addPhysicalGroup(3, [v_hop], name="hopper")
        gmsh.model.addPhysicalGroup(3, [v_bin], name="bin")
        gmsh.option.setNumber("Mesh.MeshSizeMax", s.size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.2 * s.size)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 12)
        gmsh.option.setNumber("Mesh.Optimize", 1)
        save_msh(path)
    finally:
        gmsh.finalize()
    return Path(path)


def make_silo3d_mesh(case_dir: str | Path, s: Silo3D | None = None, check: bool = True) -> Path:
    """Mesh the 3-D silo into case_dir (constant/polyMesh, hRef, geometry.json,
    and caseParameters' Utop from the meshed outlet's and top's areas)."""
    s = Silo3D() if s is None else s
    case = msh_to_case(case_dir, lambda p: write_silo3d_msh(p, s), MSH_NAME, PATCH_TYPES,
                       s.geometry.free_surface_height)
    info = {"kind": "silo3D", "geometry": s.geometry.to_dict(),
            "eccentricity": s.eccentricity, "size": s.size}
    if check:
        r = check_mesh(case)
        if not r.ok:
            raise RuntimeError(f"checkMesh failed in {case}; see {case / 'log.checkMesh'}")
        info.update(n_cells=r.n_cells, volume=r.volume)
    (case / "geometry.json").write_text(json.dumps(info, indent=2) + "\n")
    write_mesh_top_inflow(case)
    return case


def circumferential(profile: Any, z: float, dz: float) -> dict[str, Any]:
    """Wall faces within dz/2 of height z [m]: angle atan2(y, x) [deg] (0 on
    the outlet's side, +x) and sigma_n [Pa], sorted by angle, with the
    area-weighted mean, min and max, and the first harmonic: sigma_n =
    c0 (1 + cos_amplitude cos(angle) + sin_amplitude sin(angle)) + residual."""
    m = np.abs(profile.z - z) <= dz / 2
    if not m.any():
        raise ValueError(f"no wall face within {dz / 2} m of z = {z} m")
    ang = np.degrees(np.arctan2(profile.y[m], profile.x[m]))
    o = np.argsort(ang)
    s, a = profile.sigma_n[m][o], profile.area[m][o]
    mean = float((s * a).sum() / a.sum())
    # area-weighted least squares s = c0 + c1 cos(angle) + s1 sin(angle): the
    # first harmonic is the systematic variation (EN's patch has this cos
    # form), the residual the face-to-face scatter of the mesh
    t = np.radians(ang[o])
    A = np.column_stack([np.ones_like(t), np.cos(t), np.sin(t)]) * np.sqrt(a)[:, None]
    (c0, c1, s1), *_ = np.linalg.lstsq(A, s * np.sqrt(a), rcond=None)
    resid = s - (c0 + c1 * np.cos(t) + s1 * np.sin(t))
    return {"z": z, "dz": dz, "faces": int(m.sum()), "angle": ang[o].tolist(),
            "sigma_n": s.tolist(), "mean": mean, "min": float(s.min()),
            "max": float(s.max()), "max_over_mean": float(s.max() / mean),
            "min_over_mean": float(s.min() / mean),
            "cos_amplitude": float(c1 / c0), "sin_amplitude": float(s1 / c0),
            "residual_rms_over_mean": float(np.sqrt((resid**2 * a).sum() / a.sum()) / c0)}


def eccentric_report(case: str | Path, time: str | None = None,
                     heights: Sequence[float] = RING_HEIGHTS, dz: float = RING_DZ
                     ) -> dict[str, Any]:
    """The rings' circumferential variation of sigma_n at a time (default:
    the steady time of file steadyTime, else the latest) against EN
    1991-4's discharge patch for the case's eccentricity; written to
    case/results/silo3D.json.  ValueError if a ring has no wall face."""
    case = Path(case)
    info = json.loads((case / "geometry.json").read_text())
    if info.get("kind") != "silo3D":
        raise ValueError(f"{case / 'geometry.json'}: not a silo3D case (kind "
                         f"{info.get('kind')!r})")
    g = SiloGeometry.from_dict(info["geometry"])
    if time is None and (case / "steadyTime").is_file():
        time = (case / "steadyTime").read_text().split()[0]
    prof = read_wall_profile(case, time)
    rings = []
    for z in heights:
        r = circumferential(prof, z, dz)
        rings.append({"wall": "hopper" if z < g.hopper_height else "bin",
                      **{k: v for k, v in r.items() if k not in ("angle", "sigma_n")}})
    en = en1991.eccentric_discharge(float(info["eccentricity"]),
                                    en1991.Shape(d_c=g.bin_diameter, h_c=g.bin_height),
                                    C_OP_EXAMPLES)
    bins = [r for r in rings if r["wall"] == "bin"]
    doc = {"case": case.resolve().name, "time": prof.time, "cells": info.get("n_cells"),
           "eccentricity": info["eccentricity"], "rings": rings, "en1991": en,
           "bin_largest_abs_cos_amplitude":
               max((abs(r["cos_amplitude"]) for r in bins), default=None),
           "angle": "atan2(y, x) [deg], 0 on the outlet's side"}
    out = case / "results"
    out.mkdir(exist_ok=True)
    (out / "silo3D.json").write_text(json.dumps(doc, indent=2) + "\n")
    return doc


def main(argv: Sequence[str] | None = None) -> int:
    """Mesh the 3-D eccentric silo, or report its circumferential stresses."""
    p = argparse.ArgumentParser(prog="python -m granularfoam.silo3d",
                                description="Tetrahedral 3-D mesh of the paper's silo with "
                                            "an eccentric outlet.")
    p.add_argument("case", type=Path)
    p.add_argument("--eccentricity", type=float, default=0.1, help="[m] (%(default)s)")
    p.add_argument("--size", type=float, default=0.05, help="cell size [m] (%(default)s)")
    p.add_argument("--report", action="store_true",
                   help="no meshing: write results/silo3D.json from the case's wall stress")
    p.add_argument("--time", default=None, help="--report's time (default: the steady time)")
    args = p.parse_args(argv)
    if args.report:
        try:
            d = eccentric_report(args.case, args.time)
        except (FileNotFoundError, ValueError, KeyError) as e:
            print(f"silo3d: {e}")
            return 1
        print(f"t = {d['time']}: z [m], wall, faces, mean sigma_n [Pa], cos and sin "
              "amplitudes, scatter")
        for r in d["rings"]:
            print(f"{r['z']:5.2f} {r['wall']:6s} {r['faces']:4d} {r['mean']:8.0f} "
                  f"{r['cos_amplitude']:+.3f} {r['sin_amplitude']:+.3f} "
                  f"{r['residual_rms_over_mean']:.3f}")
        en = d["en1991"]
        print(f"EN 1991-4 discharge patch (5.2.2.3): E = {en['E']:.3f}, C_pe = "
              + ", ".join(f"{v:.3f} (C_op {k})" for k, v in en["C_pe"].items()))
        return 0
    try:
        make_silo3d_mesh(args.case, Silo3D(eccentricity=args.eccentricity, size=args.size))
    except (ValueError, RuntimeError, subprocess.CalledProcessError) as e:
        print(f"silo3d: {e}")
        return 1
    print(json.loads((args.case / "geometry.json").read_text()).get("n_cells"), "cells")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
