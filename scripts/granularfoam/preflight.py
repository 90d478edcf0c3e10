# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Checks of a silo case before its solver runs: mistakes that would otherwise
give results that look valid.

- constant/hRef: present, a finite height, and the top's height when the
  case has a geometry.json (granularPimpleFoam refuses a missing hRef too;
  a wrong height would put the free surface elsewhere and the silo in tension);
  geometry.json's ``kind`` says whose it is: the silo's (no kind), the
  flat-bottomed silo's (``flatSilo``) or the 3-D silo's (``silo3D``);
- caseParameters: no unknown keyword (a typo), with the closest valid one,
  and the silo's parameters in their ranges (granularfoam.case.PARAMETERS:
  a rampTime of 0 made the outlet's ramp table fail with "out-of-order
  value", naming neither);
- the outlet's velocity is an outflow and the top's an inflow (or zero), in
  0/U (else 0.orig/U) with caseParameters' ``$name`` values, against the
  outward normals of the patches in constant/polyMesh (else geometry.json's
  silo: outlet at z = 0 facing down, top facing up);
- the discharge: the outlet prescribes an outflow, and the top's inflow
  carries the same volume flux (U.n times the patch areas of
  constant/polyMesh, at the end of the ramp, within
  :data:`DISCHARGE_TOLERANCE`).  The top's pressure is fixed, so a top
  inflow that does not match would be forced through by the pressure: a
  run to a "steady" state with stresses many times the weight.

:func:`preflight` raises :class:`PreflightError` naming the cause and the
file.  ``granularfoam-check --before-run CASE`` is the command line (the
tutorial's Allrun and granularfoam-run call it).
"""

from __future__ import annotations

import difflib
import json
import math
import re
from pathlib import Path
from typing import Any, Iterator

import numpy as np
from foamlib import FoamFile

from .case import PARAMETERS, PARAMETERS_FILE, STORED, template_dir

#: caseParameters keywords besides the stored parameters of granularfoam.case
CASE_KEYWORDS = ("Uoutlet", "Utop")
#: Parameters of granularfoam-setup that caseParameters holds in another form
ELSEWHERE = {
    "slipRatio": "caseParameters has slipLength = slipRatio dp [m]",
    "vout": "caseParameters has Uoutlet = (0 0 -vout) [m/s]",
    "startupEndTime": "the start-up is the timeStep table of system/controlDict",
    "startupDeltaT": "the start-up is the timeStep table of system/controlDict",
}
#: The patches whose velocity has a required direction: outlet out, top in
FLOW_PATCHES = {"outlet": "outflow", "top": "inflow"}
#: Outward normals of the meshed silo (outlet at z = 0, axis z up)
SILO_NORMALS = {"outlet": np.array([0.0, 0.0, -1.0]), "top": np.array([0.0, 0.0, 1.0])}


#: Largest relative difference of the top's inflow from the outlet's outflow
#: (prescribed velocities times patch areas): caseParameters' printed digits
DISCHARGE_TOLERANCE = 1e-3
#: Outlet conditions that prescribe its velocity (checked by value)
PRESCRIBED = ("fixedValue", "uniformFixedValue", "fixedNormalInletOutletVelocity")

#: geometry.json kinds (its "kind" entry) whose geometry is the silo's
SILO_KINDS = (None, "silo3D")


class PreflightError(ValueError):
    """A case that must not be run; the message names the cause and the file."""


def top_height(geo: str | Path) -> float:
    """The height of the top (free surface) [m] from a geometry.json of any
    of the tutorials' meshers; PreflightError for an unknown kind."""
    geo = Path(geo)
    kind = json.loads(geo.read_text()).get("kind")
    if kind == "flatSilo":
        from .flatsilo import FlatSiloGeometry
        return FlatSiloGeometry.from_json(geo).free_surface_height
    if kind in SILO_KINDS:
        from .geometry import SiloGeometry
        return SiloGeometry.from_json(geo).free_surface_height
    raise PreflightError(f"{geo}: unknown kind {kind!r} (known: the silo's, with no kind, "
                         "'flatSilo', 'silo3D')")


def _plain(value: Any) -> Any:
    return value.tolist() if hasattr(value, "tolist") else value


def check_href(case: str | Path) -> float:
    """constant/hRef's value [m]; PreflightError if it is missing, not a
    finite number, or not the top's height in geometry.json."""
    case = Path(case)
    path = case / "constant" / "hRef"
    if not path.is_file():
        raise PreflightError(
            f"{path} missing: granularPimpleFoam needs hRef, the height of the free "
            "surface (the top patch) [m], where p = p_rgh + g.(x - x_ref) is 0; "
            "granularfoam-mesh writes it")
    try:
        value = float(np.asarray(_plain(FoamFile(path)["value"]), dtype=float))
    except Exception as e:                          # noqa: BLE001 (any parse failure)
        raise PreflightError(f"{path}: no readable 'value' (a height [m]): {e}") from None
    if not math.isfinite(value):
        raise PreflightError(f"{path}: value must be a finite height [m], got {value}")
    dims = FoamFile(path).get("dimensions")
    if dims is not None and tuple(dims) != (0, 1, 0, 0, 0, 0, 0):
        # the solver would stop on "Different dimensions for '(a - b)'", naming
        # neither the file nor the keyword
        given = " ".join(f"{float(d):g}" for d in dims)
        raise PreflightError(f"{path}: dimensions [{given}]: hRef is a height, "
                             "dimensions [0 1 0 0 0 0 0]")
    geo = case / "geometry.json"
    if geo.is_file():
        top = top_height(geo)
        if abs(value - top) > 1e-6 * max(abs(top), 1.0):
            raise PreflightError(
                f"{path}: hRef = {value:g} m, but the top (free surface) is at "
                f"z = {top:g} m ({geo}): hRef must be the top's height")
    return value


def _referenced(case: Path) -> set[str]:
    """Names used as $name (or ${name}, $caseParameters/name) in the case's
    dictionaries and Allrun."""
    names: set[str] = set()
    files = [case / "Allrun"]
    for d in ("0.orig", "0", "constant", "system"):
        if (case / d).is_dir():
            files += [p for p in (case / d).iterdir() if p.is_file()]
    for p in files:
        if p.is_file() and p.stat().st_size < 1_000_000:
            text = p.read_text(errors="replace")
            # $name, ${name}, and scoped $caseParameters/name, $../caseParameters/name
            names |= set(re.findall(
                r"\$\{?(?:\.\./)*(?:" + PARAMETERS_FILE + r"/)?([A-Za-z_]\w*)", text))
            names |= set(re.findall(r"param\s+(\w+)", text))      # Allrun's param()
    return names


def known_keywords() -> set[str]:
    """The caseParameters keywords of the tutorial and of granularfoam.case."""
    known = set(STORED) | set(CASE_KEYWORDS)
    try:
        known |= {k for k in FoamFile(template_dir() / PARAMETERS_FILE).as_dict()
                  if k != "FoamFile"}
    except FileNotFoundError:
        pass
    return known


def check_keywords(case: str | Path) -> list[str]:
    """caseParameters' keywords; PreflightError at the first that is neither
    a known one nor used as $name by the case's files, naming the closest
    valid keyword."""
    case = Path(case)
    path = case / PARAMETERS_FILE
    if not path.is_file():
        raise PreflightError(f"{path} missing: not a case set up from the silo tutorial")
    keys = [k for k in FoamFile(path).as_dict() if k != "FoamFile"
            and not str(k).startswith("#")]
    known = known_keywords()
    used = _referenced(case)
    for k in keys:
        if k in known or k in used:
            continue
        close = difflib.get_close_matches(k, sorted(known), n=1, cutoff=0.6)
        if k in ELSEWHERE:
            hint = f": {ELSEWHERE[k]} (granularfoam-setup --set {k}=... writes it)"
        elif close:
            hint = f"; did you mean {close[0]!r}?"
        else:
            hint = f"; the valid keywords are {', '.join(sorted(known))}"
        raise PreflightError(f"{path}: unknown keyword {k!r} (not a parameter of the "
                             f"silo case and not used by any of its files){hint}")
    return keys


#: Keywords of fvSolution's PIMPLE dictionary that granularPimpleFoam reads
#: (pimpleControl's and its own).  OpenFOAM ignores a keyword it does not
#: know, so a misspelt one (nOuterCorrector) runs with the default.
PIMPLE_KEYWORDS = frozenset({
    "nOuterCorrectors", "nCorrectors", "nNonOrthogonalCorrectors", "momentumPredictor",
    "transonic", "consistent", "residualControl", "outerCorrectorResidualControl",
    "turbOnFinalIterOnly", "finalOnLastPimpleIterOnly", "simpleRho", "ddtCorr",
    "pRefCell", "pRefValue", "pRefPoint", "checkMeshCourantNo", "moveMeshOuterCorrectors",
    "correctPhi", "finalSolverOnLastOuter", "relaxationIndependentFlux",
    "fluxRelaxationFactor", "extrapolation"})


def check_solution_controls(case: str | Path) -> list[str]:
    """The PIMPLE keywords of system/fvSolution (and fvSolution.steady, the
    steady mode's); PreflightError for one that is not known but close to a
    known one (a misspelling OpenFOAM would ignore).  Other unknown keywords
    pass: they may be OpenFOAM's own that this list does not name."""
    found: list[str] = []
    for name in ("fvSolution", "fvSolution.steady"):
        path = Path(case) / "system" / name
        if not path.is_file():
            continue
        try:
            pimple = FoamFile(path)["PIMPLE"]
        except (KeyError, ValueError, TypeError):
            continue
        keys = pimple.as_dict() if hasattr(pimple, "as_dict") else dict(pimple)
        for k in keys:
            k = str(k)
            if k in PIMPLE_KEYWORDS or k.startswith("#") or k.startswith("$"):
                found.append(k)
                continue
            close = difflib.get_close_matches(k, sorted(PIMPLE_KEYWORDS), n=1, cutoff=0.8)
            if close:
                raise PreflightError(
                    f"{path}: PIMPLE: unknown keyword {k!r}; did you mean {close[0]!r}? "
                    "(OpenFOAM ignores a keyword it does not know: the run would use "
                    f"the default of {close[0]})")
    return found


def check_values(case: str | Path) -> dict[str, Any]:
    """caseParameters' values of the silo's parameters (granularfoam.case's
    STORED ones that are there), each checked as granularfoam-setup --set
    checks it; PreflightError naming the keyword and the file."""
    path = Path(case) / PARAMETERS_FILE
    if not path.is_file():
        return {}
    out: dict[str, Any] = {}
    for key, value in FoamFile(path).as_dict().items():
        if key not in STORED:
            continue
        value = _plain(value)
        try:
            out[key] = PARAMETERS[key].check(value)
        except ValueError as e:
            hint = (" (a missing ';' after it?)" if isinstance(value, (tuple, list))
                    else "")
            raise PreflightError(f"{path}: {key} {value}: {e}{hint}") from None
    return out


def _face_areas(case: Path, patches: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The face area vectors of each of the patches that constant/polyMesh
    has (an array of shape (faces, 3) per patch)."""
    poly = case / "constant" / "polyMesh"
    boundary = dict(FoamFile(poly / "boundary")[None])
    faces = FoamFile(poly / "faces")[None]
    if isinstance(faces, tuple):                    # faceCompactList: offsets, points
        offsets, flat = (np.asarray(a, dtype=int) for a in faces)
        faces = [flat[a:b] for a, b in zip(offsets[:-1], offsets[1:])]
    points = np.asarray(FoamFile(poly / "points")[None], dtype=float)
    out: dict[str, np.ndarray] = {}
    for name in patches:
        if name not in boundary:
            continue
        start, n = int(boundary[name]["startFace"]), int(boundary[name]["nFaces"])
        out[name] = np.array([0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0)
                              for p in (points[np.asarray(f, dtype=int)]
                                        for f in faces[start:start + n])]).reshape(-1, 3)
    return out


def patch_normals(case: str | Path, patches: tuple[str, ...] = tuple(FLOW_PATCHES)
                  ) -> dict[str, np.ndarray]:
    """Unit outward normals of planar patches, from constant/polyMesh
    (sum of the face area vectors), else from geometry.json's silo."""
    case = Path(case)
    poly = case / "constant" / "polyMesh"
    if not (poly / "faces").is_file():
        if (case / "geometry.json").is_file():
            return {p: SILO_NORMALS[p] for p in patches if p in SILO_NORMALS}
        raise PreflightError(f"{poly} has no mesh and {case / 'geometry.json'} is "
                             "missing: mesh the case (granularfoam-mesh) first")
    out: dict[str, np.ndarray] = {}
    for name, sf in _face_areas(case, patches).items():
        area = sf.sum(axis=0)
        norm = float(np.linalg.norm(area))
        if norm > 0:
            out[name] = area / norm
    return out


def patch_areas(case: str | Path, patches: tuple[str, ...] = tuple(FLOW_PATCHES)
                ) -> dict[str, float]:
    """The areas [m2] of patches, from constant/polyMesh (the mesh's own:
    of the wedge for an axisymmetric mesh); empty without a mesh."""
    case = Path(case)
    if not (case / "constant" / "polyMesh" / "faces").is_file():
        return {}
    return {name: float(np.linalg.norm(sf, axis=1).sum())
            for name, sf in _face_areas(case, patches).items()}


def _resolve(value: Any, params: dict[str, Any], where: str) -> Any:
    """A value with caseParameters' $name replaced (recursively in lists)."""
    if isinstance(value, str) and value.startswith("$"):
        name = re.sub(r"^(?:\.\./)*(?:" + PARAMETERS_FILE + "/)?", "", value[1:].strip("{}"))
        if name not in params:
            raise PreflightError(f"{where}: {value} is not in caseParameters")
        return _plain(params[name])
    if isinstance(value, (list, tuple)):
        return [_resolve(v, params, where) for v in value]
    return _plain(value)


def _vectors(bc: dict[str, Any], params: dict[str, Any], where: str
             ) -> Iterator[tuple[str, np.ndarray]]:
    """(source, vector) of every velocity a boundary condition imposes:
    fixedValue's value, uniformFixedValue's constant or table entries, and
    fixedNormalInletOutletVelocity's normalVelocity (the same again)."""
    kind = bc.get("type")
    if kind == "fixedNormalInletOutletVelocity" and isinstance(bc.get("normalVelocity"), dict):
        yield from _vectors(bc["normalVelocity"], params, where + ".normalVelocity")
        return
    if kind == "uniformFixedValue":
        raw = _plain(bc.get("uniformValue"))
        spec = list(raw) if isinstance(raw, tuple) else raw
        if isinstance(spec, list) and spec and spec[0] == "table":
            for t, v in spec[1]:
                src = v if isinstance(v, str) else f"table at t = {t}"
                yield str(src), np.asarray(_resolve(v, params, where), dtype=float)
            return
        if isinstance(spec, list) and spec and spec[0] == "constant":
            spec = spec[1]
        if isinstance(spec, (list, str)):
            try:
                yield str(spec), np.asarray(_resolve(spec, params, where), dtype=float)
            except (TypeError, ValueError):
                pass                                # a Function1 not checked here
        return
    if kind == "fixedValue" and "value" in bc:
        v = _plain(bc["value"])
        if isinstance(v, tuple) and v and v[0] == "uniform":
            v = v[1]
        try:
            yield "value", np.asarray(_resolve(v, params, where), dtype=float)
        except (TypeError, ValueError):
            pass


def _flow_conditions(case: Path) -> tuple[Path, Path, dict[str, Any], dict[str, dict]]:
    """0/U (else 0.orig/U), caseParameters, its values, and the boundary
    conditions of the FLOW_PATCHES that 0/U has, as dictionaries."""
    path = case / "0" / "U"
    if not path.is_file():
        path = case / "0.orig" / "U"
    if not path.is_file():
        raise PreflightError(f"{case / '0' / 'U'} (and 0.orig/U) missing")
    pfile = case / PARAMETERS_FILE
    params = ({k: v for k, v in FoamFile(pfile).as_dict().items()}
              if pfile.is_file() else {})
    boundary = FoamFile(path)["boundaryField"]
    conditions = {}
    for patch in FLOW_PATCHES:
        if patch in boundary:
            bc = boundary[patch]
            conditions[patch] = bc.as_dict() if hasattr(bc, "as_dict") else dict(bc)
    return path, pfile, params, conditions


def check_flow_directions(case: str | Path) -> dict[str, float]:
    """The largest normal velocity U.n [m/s] imposed on the outlet and the top
    (n outward); PreflightError if the outlet's is an inflow (U.n < 0) or
    the top's an outflow (U.n > 0)."""
    case = Path(case)
    path, pfile, params, conditions = _flow_conditions(case)
    normals = patch_normals(case)
    out: dict[str, float] = {}
    for patch, want in FLOW_PATCHES.items():
        if patch not in conditions or patch not in normals:
            continue
        bc = conditions[patch]
        n = normals[patch]
        where = f"{path}: boundaryField.{patch}"
        worst = 0.0
        for src, u in _vectors(bc, params, where):
            if u.shape != (3,):
                continue
            un = float(u @ n)
            bad = un < 0 if want == "outflow" else un > 0
            if bad:
                via = f" ({src[1:]} in {pfile})" if src.startswith("$") else ""
                raise PreflightError(
                    f"{where}: the velocity ({u[0]:g} {u[1]:g} {u[2]:g}) m/s{via} "
                    f"points {'into' if want == 'outflow' else 'out of'} the silo "
                    f"(the {patch}'s outward normal is ({n[0]:.3g} {n[1]:.3g} "
                    f"{n[2]:.3g})): the {patch} must be an {want}"
                    + (" (Uoutlet = (0 0 -vout), vout > 0)" if patch == "outlet" else
                       " (Utop = (0 0 -vout (r_outlet/R_bin)^2))"))
            worst = max(worst, abs(un))
        out[patch] = worst
    return out


def check_discharge(case: str | Path) -> dict[str, Any]:
    """The volume fluxes [m3/s, of the mesh] that 0/U prescribes at the end of
    its ramp: {'outflow', 'inflow'}.  PreflightError if the outlet's
    condition prescribes no velocity or no outflow, or if the top's inflow
    differs from the outflow by more than DISCHARGE_TOLERANCE of it.
    Nothing is checked without a mesh.  A top velocity that is not a plain
    value or table (a Function1 of its own) cannot be compared: then
    'unchecked' says so, and granularfoam-check --before-run prints it."""
    case = Path(case)
    path, pfile, params, conditions = _flow_conditions(case)
    areas = patch_areas(case)
    normals = patch_normals(case)
    if "outlet" not in areas or "outlet" not in conditions:
        return {}
    flux: dict[str, float] = {}
    for patch, bc in conditions.items():
        if patch not in areas:
            continue
        where = f"{path}: boundaryField.{patch}"
        kind = bc.get("type")
        if patch == "outlet" and kind not in PRESCRIBED:
            raise PreflightError(
                f"{where}: type {kind} prescribes no discharge: the outlet of a "
                "discharging silo needs its velocity, uniformFixedValue ramped to "
                "$Uoutlet = (0 0 -vout) with vout > 0 (as in the tutorial's 0.orig/U)")
        values = [u for _, u in _vectors(bc, params, where) if u.shape == (3,)]
        if not values:
            continue
        # the last value: of a table, its last entry (the end of the ramp)
        flux[patch] = float(values[-1] @ normals[patch]) * areas[patch]
    out = flux.get("outlet")
    if out is None:
        return {}
    via = f" (Uoutlet in {pfile})" if (pfile.is_file() and "Uoutlet" in params) else ""
    if not out > 0:
        raise PreflightError(
            f"{path}: boundaryField.outlet: the velocity lets nothing out of the "
            f"silo{via}: a discharging silo needs Uoutlet = (0 0 -vout) with vout > 0")
    result: dict[str, Any] = {"outflow": out}
    if "top" in conditions and "top" in areas and "top" not in flux:
        result["unchecked"] = (
            f"{path}: boundaryField.top: type {conditions['top'].get('type')}: its "
            "velocity is not a value or a table, so the top's inflow is not compared "
            "with the outlet's outflow; they must carry the same flux (Utop = Uoutlet "
            "A_outlet/A_top)")
    if "top" in flux:
        inflow = -flux["top"]
        result["inflow"] = inflow
        if abs(inflow - out) > DISCHARGE_TOLERANCE * out:
            ratio = inflow / out
            utop = -out / areas["top"]
            raise PreflightError(
                f"{path}: boundaryField.top: the top's inflow is {ratio:.4g} times "
                f"the outlet's outflow ({inflow:.4g} against {out:.4g} m3/s on the "
                "mesh): the material cannot leave as fast as it comes in (or the "
                "reverse), and the fixed pressure at the top would force the "
                "difference through; give Utop = Uoutlet A_outlet/A_top, on this "
                f"mesh (0 0 {utop:.6g}) m/s, in {pfile} (granularfoam-setup writes "
                "Uoutlet (r_outlet/R_bin)^2, the 3-D silo's mesher the meshed areas' "
                "ratio)")
    return result


def preflight(case: str | Path) -> dict[str, Any]:
    """All pre-flight checks of a silo case; PreflightError at the first that fails."""
    case = Path(case)
    if not (case / "system" / "controlDict").is_file():
        raise PreflightError(f"{case / 'system' / 'controlDict'} missing: not a case")
    return {"hRef": check_href(case),
            "caseParameters": check_keywords(case),
            "values": check_values(case),
            "solution_controls": check_solution_controls(case),
            "normal_velocity": check_flow_directions(case),
            "discharge": check_discharge(case)}
