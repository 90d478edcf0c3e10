# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""Ordinary mistakes are refused, not run into results that look valid
(issue: no silent wrong answers, and your own silo in three commands).

Each mistake: a non-zero exit, a message naming the cause and the file, and
no solver log, no time folder, no NaN and no result file written.  Then the
user workflow end to end: granularfoam-setup with a silo given by its
half-angle, the case's own ./Allrun run without the environment from
outside the repository, granularfoam-check and granularfoam-results.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFile

from conftest import REPO
from granularfoam.analysis import measured_wall_friction, summary_lines
from granularfoam.case import setup_silo_case
from granularfoam.fits import fit_silo, janssen_wall_stress
from granularfoam.flowfield import colorbar_ticks
from granularfoam.geometry import SiloGeometry
from granularfoam.plotting import plot_wall_normal_stress
from granularfoam.preflight import PreflightError, check_keywords
from granularfoam.results import WallProfile

VENV_BIN = REPO / ".venv" / "bin"


@pytest.fixture(scope="module")
def template_case(tmp_path_factory) -> Path:
    """A coarse silo case from granularfoam-setup (meshed, not run), copied per test."""
    dest = tmp_path_factory.mktemp("setup") / "silo"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)          # coarse: shear band
        setup_silo_case(dest, "coarse", control={"endTime": 1})
    return dest


@pytest.fixture
def case(template_case, tmp_path) -> Path:
    dest = tmp_path / "silo"
    shutil.copytree(template_case, dest, symlinks=True)
    return dest


def _nothing_run(case: Path) -> None:
    """No solver log, no time folder but 0, no postProcessing, no results."""
    assert not list(case.glob("log.granularPimpleFoam*")), "the solver ran"
    times = []
    for p in case.iterdir():
        try:
            times.append(float(p.name))
        except ValueError:
            pass
    assert times == [0.0], times
    assert not (case / "postProcessing").exists()
    assert not list(case.rglob("fit.json"))


def _refused(case: Path, *words: str) -> None:
    """./Allrun and granularfoam-run both refuse the case, naming the words."""
    for cmd in (["./Allrun"], ["granularfoam-run", ".", "--quiet"]):
        proc = subprocess.run(cmd, cwd=case, capture_output=True, text=True, timeout=300)
        out = proc.stdout + proc.stderr
        assert proc.returncode != 0, out
        assert "Traceback" not in out, out
        for w in words:
            assert w in out, (cmd, w, out)
        _nothing_run(case)


def test_missing_href_is_refused(case):
    (case / "constant" / "hRef").unlink()
    _refused(case, "constant/hRef missing", "height of the free surface")


def test_href_not_at_the_top_is_refused(case):
    with FoamFile(case / "constant" / "hRef") as f:
        f["value"] = 0.0
    _refused(case, "constant/hRef", "hRef = 0 m, but the top (free surface) is at z = 2.5 m")


def test_href_with_wrong_dimensions_is_refused(case):
    text = (case / "constant" / "hRef").read_text()
    assert "[0 1 0 0 0 0 0]" in text
    (case / "constant" / "hRef").write_text(text.replace("[0 1 0 0 0 0 0]", "[0 1 -1 0 0 0 0]"))
    _refused(case, "constant/hRef: dimensions [0 1 -1 0 0 0 0]: hRef is a height")


def test_outlet_pointing_up_is_refused(case):
    with FoamFile(case / "caseParameters") as f:
        f["Uoutlet"] = [0.0, 0.0, 0.05]
    _refused(case, "0/U: boundaryField.outlet", "(0 0 0.05) m/s (Uoutlet in",
             "caseParameters", "the outlet must be an outflow")


def test_top_pointing_up_is_refused(case):
    """The top's velocity flipped (the top an outflow), the outlet's as it is."""
    with FoamFile(case / "caseParameters") as f:
        f["Utop"] = [0.0, 0.0, 0.003125]
    _refused(case, "0/U: boundaryField.top", "Utop in", "the top must be an inflow")


def test_top_inflow_not_matching_the_outlet_is_refused(case):
    """Utop twice the outlet's flux: the fixed top pressure would force the
    difference through, a "steady" run with stresses many times the weight."""
    with FoamFile(case / "caseParameters") as f:
        f["Utop"] = [0.0, 0.0, -0.00625]
    _refused(case, "0/U: boundaryField.top", "the top's inflow is 2 times the outlet's "
             "outflow", "give Utop = Uoutlet A_outlet/A_top, on this mesh (0 0 -0.003125)")


def test_misspelt_pimple_keyword_is_refused(case):
    """nOuterCorrector for nOuterCorrectors: OpenFOAM ignores it and runs one
    outer corrector per step; the run went to endTime 3000 and then
    reported only that it was not steady."""
    with FoamFile(case / "system" / "fvSolution") as f:
        n = f["PIMPLE", "nOuterCorrectors"]
        del f["PIMPLE", "nOuterCorrectors"]
        f["PIMPLE", "nOuterCorrector"] = n
    _refused(case, "system/fvSolution: PIMPLE: unknown keyword 'nOuterCorrector'; "
             "did you mean 'nOuterCorrectors'?")


def test_top_inflow_it_cannot_compare_is_said(case):
    """A top velocity given by a Function1 of its own (here a sine) cannot be
    compared with the outflow before the run: the pre-flight says so, also
    with --quiet, and does not claim that the fluxes agree."""
    with FoamFile(case / "0" / "U") as f:
        f["boundaryField", "top", "normalVelocity", "uniformValue"] = {
            "type": "sine", "frequency": 0.01, "amplitude": 0.1,
            "scale": "$Utop", "level": "$Utop"}
    for quiet in ([], ["--quiet"]):
        proc = subprocess.run(["granularfoam-check", "--before-run", *quiet, "."],
                              cwd=case, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        assert "warning: " in proc.stderr and "boundaryField.top: type " \
            "fixedNormalInletOutletVelocity" in proc.stderr, proc.stderr
        assert "the top's inflow is not compared with the outlet's outflow" in proc.stderr
        assert "top inflow of the same flux" not in proc.stdout
    proc = subprocess.run(["granularfoam-check", "--before-run", "."], cwd=case,
                          capture_output=True, text=True, timeout=120)
    assert "(the top's inflow not checked)" in proc.stdout, proc.stdout


@pytest.mark.parametrize("outlet, words", [
    ("noSlip", ("0/U: boundaryField.outlet", "type noSlip prescribes no discharge")),
    ("zeroGradient", ("type zeroGradient prescribes no discharge",)),
    (None, ("0/U: boundaryField.outlet", "lets nothing out of the silo",
            "Uoutlet in", "vout > 0")),
])
def test_outlet_that_lets_nothing_out_is_refused(case, outlet, words):
    """An outlet whose condition is not a discharge velocity, or whose
    velocity is zero (Uoutlet (0 0 0), with the top's zero too)."""
    if outlet is None:
        with FoamFile(case / "caseParameters") as f:
            f["Uoutlet"] = [0.0, 0.0, 0.0]
            f["Utop"] = [0.0, 0.0, 0.0]
    else:
        with FoamFile(case / "0" / "U") as f:
            f["boundaryField", "outlet"] = {"type": outlet}
    _refused(case, *words)


def test_the_mesh_top_inflow_carries_the_outlet_flux(tmp_path):
    """The 3-D silo's top inflow from its meshed patches' areas: with the
    disc ratio (r_outlet/R_bin)^2 on its tetrahedral meshes the top would
    let in more than the outlet lets out (0.7% at cell size 0.1 m, 3.7% at
    the tutorial's 0.05 m), which the check refuses; the mesher writes Utop
    so that the two fluxes are equal."""
    from granularfoam.case import write_mesh_top_inflow
    from granularfoam.preflight import check_discharge
    from granularfoam.silo3d import Silo3D, make_silo3d_mesh
    case = tmp_path / "silo3D"
    shutil.copytree(REPO / "tutorials" / "granularPimpleFoam" / "silo3D", case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        make_silo3d_mesh(case, Silo3D(size=0.1), check=False)
    d = check_discharge(case)
    assert d["inflow"] == pytest.approx(d["outflow"], rel=1e-12)
    with FoamFile(case / "caseParameters") as f:
        f["Utop"] = [0.0, 0.0, -0.05 * 0.25**2]          # (r_outlet/R_bin)^2
    with pytest.raises(PreflightError, match=r"the top's inflow is 1\.00[5-9]\d* times"):
        check_discharge(case)
    assert write_mesh_top_inflow(case)[2] > -0.05 * 0.25**2


def test_a_failed_run_gets_no_results_and_its_log_is_checked(case, tmp_path):
    """A run that ends in an error (here: its end time reached without the
    steady state, failAtEnd yes): Allrun exits 1, prints the solver's error
    and leaves only its own log, log.granularPimpleFoam.run; granularfoam-check reads that log by
    default (exit 1, "FAILED: steady", not exit 2 "no solver log"), and
    granularfoam-results writes nothing (exit 1, "the run failed")."""
    with FoamFile(case / "system" / "controlDict") as f:
        f["endTime"] = 6
        f["writeInterval"] = 2
        for name, fo in f["functions"].as_dict().items():
            if isinstance(fo, dict) and "conditions" in fo:
                for cond in fo["conditions"]:
                    f["functions", name, "conditions", cond, "failAtEnd"] = True
    run = subprocess.run(["./Allrun"], cwd=case, capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 1, run.stdout[-2000:] + run.stderr[-2000:]
    # Allrun shows the solver's error, not only where to look for it
    assert "FOAM FATAL IO ERROR" in run.stderr and "without the steady state" in run.stderr
    assert (case / "log.granularPimpleFoam.run").is_file()
    assert not (case / "log.granularPimpleFoam").exists()
    check = subprocess.run(["granularfoam-check", str(case), "--quiet"],
                           capture_output=True, text=True)
    assert check.returncode == 1, check.stdout + check.stderr
    assert "FAILED: steady: log.granularPimpleFoam.run has no 'steady state reached'" \
        in check.stderr
    res = subprocess.run(["granularfoam-results", str(case), "--output-dir",
                          str(tmp_path / "res"), "--no-render"],
                         capture_output=True, text=True)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "the run failed (log.granularPimpleFoam.run:" in res.stderr
    assert not (tmp_path / "res").exists()


@pytest.mark.parametrize("key, value, message", [
    ("rampTime", 0, "caseParameters: rampTime 0: parameter 'rampTime' must be > 0 [s]"),
    ("mu", -0.3, "caseParameters: mu -0.3: parameter 'mu' must be > 0 [-]"),
])
def test_case_parameter_out_of_range_is_refused(case, key, value, message):
    """A caseParameters value edited by hand, checked as --set checks it
    (rampTime 0 stopped the solver with "out-of-order value: 0 at index 1"
    of the outlet's ramp table, naming neither the keyword nor the file)."""
    with FoamFile(case / "caseParameters") as f:
        f[key] = value
    _refused(case, message)


def test_misspelt_case_parameter_is_refused(case):
    text = (case / "caseParameters").read_text()
    (case / "caseParameters").write_text(text + "\nkPrim 5;\n")
    _refused(case, "caseParameters: unknown keyword 'kPrim'", "did you mean 'kPrime'?")


@pytest.mark.parametrize("entry,message", [
    ("slipRatio 5;", "'slipRatio' (not a parameter of the silo case and not used by any of "
                     "its files): caseParameters has slipLength = slipRatio dp [m]"),
    ("startupEndTime 40;", "the start-up is the timeStep table of system/controlDict"),
    ("myOwnValue 3;", "the valid keywords are Uoutlet, Utop, dp"),
])
def test_case_parameters_keyword_in_the_wrong_place_is_named(case, entry, message):
    text = (case / "caseParameters").read_text()
    (case / "caseParameters").write_text(text + f"\n{entry}\n")
    with pytest.raises(PreflightError, match="unknown keyword") as e:
        check_keywords(case)
    assert message in str(e.value)
    # a keyword of one's own that a file of the case uses is allowed
    if entry.startswith("myOwnValue"):
        cd = case / "system" / "controlDict"
        cd.write_text(cd.read_text() + "\n// uses $caseParameters/myOwnValue\n")
        check_keywords(case)


def test_check_without_a_log_says_so(case):
    proc = subprocess.run(["granularfoam-check", str(case)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"no solver log {case / 'log.granularPimpleFoam'}" in proc.stderr
    assert "--log NAME" in proc.stderr
    assert not (case / "checks.json").exists()


def _no_environment() -> dict[str, str]:
    """The environment of a shell that did not source etc/bashrc."""
    drop = ("WM_", "FOAM_", "GRANULARFOAM_", "MPI_")
    env = {k: v for k, v in os.environ.items() if not k.startswith(drop)}
    env["PATH"] = "/usr/bin:/bin"
    env.pop("LD_LIBRARY_PATH", None)
    return env


@pytest.mark.parametrize("tool,args", [
    ("granularfoam-run", ["{case}"]),
    ("granularfoam-setup", ["{tmp}/new"]),
    ("granularfoam-mesh", ["{tmp}/mesh", "--resolution", "coarse"]),
])
def test_tools_without_the_environment_say_what_to_source(case, tmp_path, tool, args):
    args = [a.format(case=case, tmp=tmp_path) for a in args]
    proc = subprocess.run([str(VENV_BIN / tool), *args], capture_output=True, text=True,
                          env=_no_environment(), cwd=tmp_path)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out
    assert "Traceback" not in out and "Errno 2" not in out, out
    assert f"source {REPO / 'etc' / 'bashrc'} first" in out, out
    _nothing_run(case)
    assert not (tmp_path / "new").exists() and not (tmp_path / "mesh").exists()


def test_case_allrun_without_any_environment_says_what_to_source(case):
    """A case whose Allrun knows no checkout, outside the repository."""
    allrun = case / "Allrun"
    text = allrun.read_text()
    assert f'granularFoamDir="{REPO}"' in text        # written by granularfoam-setup
    allrun.write_text(text.replace(f'granularFoamDir="{REPO}"', "granularFoamDir="))
    proc = subprocess.run(["./Allrun"], cwd=case, capture_output=True, text=True,
                          env=_no_environment())
    assert proc.returncode == 1
    assert "the granularFoam environment is not set" in proc.stderr
    assert "/etc/bashrc first" in proc.stderr
    _nothing_run(case)


# --- fits on a bound, measured wall friction, colour bar ---------------------------

GEO = SiloGeometry()


def _profile(z, sigma, mu, patch) -> WallProfile:
    r = GEO.wall_radius(z)
    return WallProfile(x=r, y=np.zeros_like(z), z=z, sigma_n=sigma, tau_w=mu * sigma,
                       mu_w=mu, area=np.full(z.size, 1e-4), patch=np.asarray(patch))


def test_fit_on_a_bound_is_flagged_in_the_summary_and_the_figure():
    """A bin profile that grows like a liquid (no wall friction): phi_w ends
    on the fit's lower bound, and the fit says so everywhere."""
    zb = np.linspace(GEO.hopper_height + 0.01, GEO.free_surface_height - 0.05, 40)
    sb = 1000 * 9.81 * (GEO.free_surface_height - zb)          # hydrostatic
    zh = np.linspace(0.02, GEO.hopper_height - 0.01, 30)
    sh = 1000 * 9.81 * (GEO.free_surface_height - zh) * (zh / GEO.hopper_height)
    fit = fit_silo(zb, sb, zh, sh, GEO, 1000.0, 9.81)
    summary = fit.summary()
    assert "phi_w_bin" in summary["at_bound"] and fit.at_bound == summary["at_bound"]
    lines = summary_lines(summary)
    assert any(l.startswith("WARNING: phi_w (bin) hit its bound") for l in lines), lines
    fig = plot_wall_normal_stress(fit, at_bound=summary["at_bound"])
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any("AT BOUND" in t for t in texts) and any("not determined" in t for t in texts)


def test_fit_inside_its_bounds_is_not_flagged():
    mu = math.tan(math.radians(18))
    zb = np.linspace(GEO.hopper_height + 0.01, GEO.free_surface_height - 0.05, 40)
    sb = janssen_wall_stress(GEO.free_surface_height - zb, 1000, 9.81, GEO.bin_diameter,
                             mu, 1.0)
    zh = np.linspace(0.02, GEO.hopper_height - 0.01, 30)
    sh = sb.max() * (0.3 + 0.7 * zh / GEO.hopper_height)
    summary = fit_silo(zb, sb, zh, sh, GEO, 1000.0, 9.81).summary()
    assert summary["phi_w_bin"] == pytest.approx(18, abs=0.1)
    assert "phi_w_bin" not in summary["at_bound"]


def test_measured_wall_friction_is_the_mean_of_the_saturated_bin_and_the_hopper():
    mu_b, mu_h = 0.32, 0.21
    zb = np.linspace(GEO.hopper_height + 0.01, GEO.free_surface_height - 0.01, 60)
    sb = janssen_wall_stress(GEO.free_surface_height - zb, 1000, 9.81, GEO.bin_diameter,
                             mu_b, 1.0)
    zh = np.linspace(0.02, GEO.hopper_height - 0.01, 30)
    sh = sb.max() * (0.3 + 0.7 * zh / GEO.hopper_height)
    # the shallow part of the bin (not saturated) has another mu_w: left out
    L = GEO.bin_diameter / (4 * mu_b)
    mu_bin = np.where(GEO.free_surface_height - zb < 2 * L, 0.9, mu_b)
    prof = _profile(np.concatenate([zh, zb]), np.concatenate([sh, sb]),
                    np.concatenate([np.full(zh.size, mu_h), mu_bin]),
                    ["hopperWall"] * zh.size + ["binWall"] * zb.size)
    fit = fit_silo(zb, sb, zh, sh, GEO, 1000.0, 9.81)
    m = measured_wall_friction(prof, fit, GEO)
    assert m["bin_saturated"]["mu_w"] == pytest.approx(mu_b, rel=1e-9)
    assert m["bin_saturated"]["z_range"][1] <= GEO.free_surface_height - 2 * L + 1e-3
    assert m["hopper"]["mu_w"] == pytest.approx(mu_h)
    assert m["hopper"]["angle"] == pytest.approx(math.degrees(math.atan(mu_h)))


def test_colour_bar_ticks_label_the_minimum_and_the_maximum():
    t = colorbar_ticks(2.3e-3, 1e4, log=True)
    assert t[0] == 2.3e-3 and t[-1] == 1e4
    assert all(10 ** round(math.log10(v)) == pytest.approx(v) for v in t[1:-1])
    assert t == sorted(t) and len(set(t)) == len(t)
    assert colorbar_ticks(0.1, 0.5) == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5])


def test_geometry_from_the_half_angle():
    g = SiloGeometry.from_sizes(bin_diameter=0.6, bin_height=2.0, outlet_diameter=0.15,
                                hopper_half_angle=15.0)
    assert g.hopper_half_angle == pytest.approx(15.0)
    assert g.hopper_height == pytest.approx(0.225 / math.tan(math.radians(15)))
    with pytest.raises(ValueError, match="half-angle or its height, not both"):
        SiloGeometry.from_sizes(0.6, 2.0, 0.15, hopper_half_angle=15, hopper_height=1)
    with pytest.raises(ValueError, match="hopper_half_angle must be in"):
        SiloGeometry.from_sizes(0.6, 2.0, 0.15, hopper_half_angle=95)


# --- your own silo, end to end -----------------------------------------------------

HOPPER_HEIGHT = 0.225 / math.tan(math.radians(15))


@pytest.fixture(scope="module")
def own_silo(tmp_path_factory) -> Path:
    """granularfoam-setup (D 0.6 m, bin 2 m, 15 deg hopper, 0.15 m outlet,
    mu 0.35, coarse) -> the case's ./Allrun, run without the environment
    and outside the repository."""
    case = tmp_path_factory.mktemp("own") / "mySilo"
    setup = subprocess.run(
        ["granularfoam-setup", str(case), "--bin-diameter", "0.6", "--bin-height", "2",
         "--hopper-half-angle", "15", "--outlet-diameter", "0.15", "--set", "mu=0.35",
         "--mesh", "coarse"], capture_output=True, text=True)
    assert setup.returncode == 0, setup.stdout + setup.stderr
    run = subprocess.run(["./Allrun"], cwd=case, capture_output=True, text=True,
                         env=_no_environment(), timeout=1800)
    (case / "log.Allrun.test").write_text(run.stdout + run.stderr)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert "the case's own mesh" in run.stdout
    return case


def test_own_silo_geometry_and_mesh_are_what_was_asked(own_silo):
    geo = json.loads((own_silo / "geometry.json").read_text())["geometry"]
    assert geo["bin_radius"] == pytest.approx(0.3)
    assert geo["bin_height"] == pytest.approx(2.0)
    assert geo["outlet_diameter"] == pytest.approx(0.15)
    assert geo["hopper_height"] == pytest.approx(HOPPER_HEIGHT)
    assert geo["derived"]["hopper_half_angle"] == pytest.approx(15.0)
    points = np.asarray(FoamFile(own_silo / "constant" / "polyMesh" / "points")[None])
    r, z = np.hypot(points[:, 0], points[:, 1]), points[:, 2]
    assert r.max() == pytest.approx(0.3, rel=1e-6)
    assert z.min() == pytest.approx(0.0, abs=1e-9)
    assert z.max() == pytest.approx(HOPPER_HEIGHT + 2.0, rel=1e-6)
    assert r[np.abs(z) < 1e-9].max() == pytest.approx(0.075, rel=1e-6)
    assert FoamFile(own_silo / "constant" / "hRef")["value"] == pytest.approx(HOPPER_HEIGHT + 2)


def test_own_silo_passes_the_checks(own_silo, tmp_path):
    check = subprocess.run(["granularfoam-check", str(own_silo), "--json",
                            str(tmp_path / "checks.json"), "--quiet"],
                           capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr
    verdicts = json.loads((tmp_path / "checks.json").read_text())["checks"]
    assert {c["check"] for c in verdicts} == {"steady", "finite", "wall_normal_stress",
                                              "discharge", "force_balance"}
    assert all(c["passed"] for c in verdicts), verdicts
    other = subprocess.run(["granularfoam-check", str(own_silo), "--log", "log.nosuch"],
                           capture_output=True, text=True)
    assert other.returncode == 2 and "no solver log" in other.stderr
    assert "Traceback" not in other.stderr


def test_check_fails_when_nothing_leaves_the_outlet(own_silo, tmp_path):
    """A run whose outlet let nothing out (its fluxOutlet and fluxTop rows
    set to 0, as a no-flow outlet gives) fails the discharge check, and
    granularfoam-results writes nothing."""
    case = tmp_path / "noflow"
    shutil.copytree(own_silo, case, symlinks=True)
    for name in ("fluxOutlet", "fluxTop"):
        for path in (case / "postProcessing" / name).glob("*/surfaceFieldValue.dat"):
            lines = path.read_text().splitlines()
            path.write_text("\n".join(l if l.startswith("#") or not l.strip() else
                                      l.split()[0] + "\t0" for l in lines) + "\n")
    proc = subprocess.run(["granularfoam-check", str(case), "--quiet"],
                          capture_output=True, text=True)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "FAILED: discharge: nothing leaves the outlet (0 m3/s" in proc.stderr
    res = subprocess.run(["granularfoam-results", str(case), "--output-dir",
                          str(tmp_path / "res"), "--no-render"],
                         capture_output=True, text=True)
    assert res.returncode == 1 and "nothing leaves the outlet" in res.stderr, res.stderr
    assert not (tmp_path / "res").exists()


def test_results_refuse_a_run_that_is_not_steady_or_not_axisymmetric(own_silo, tmp_path):
    """A killed run (its log cut before the steady state) and the 3-D
    eccentric silo get no results from the axisymmetric results step: a
    killed run's latest write looked like a result (fits close to the
    steady ones), and the 3-D silo's figures were of a concentric silo."""
    case = tmp_path / "killed"
    shutil.copytree(own_silo, case, symlinks=True)
    for name in ("log.granularPimpleFoam", "log.granularPimpleFoam.run"):
        log = case / name
        if log.is_file():
            text = log.read_text()
            log.write_text(text[:text.index("steady state reached")].rsplit("\nTime = ", 1)[0])
    res = subprocess.run(["granularfoam-results", str(case), "--output-dir",
                          str(tmp_path / "res"), "--no-render"],
                         capture_output=True, text=True)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "stopped (killed or still running) at t = " in res.stderr
    assert "without the steady state" in res.stderr and "--time T" in res.stderr
    assert not (tmp_path / "res").exists()

    case3 = tmp_path / "silo3D"
    shutil.copytree(own_silo, case3, symlinks=True)
    geo = json.loads((case3 / "geometry.json").read_text())
    (case3 / "geometry.json").write_text(json.dumps({**geo, "kind": "silo3D"}))
    for tool in ("granularfoam-results", "granularfoam-fit"):
        res = subprocess.run([tool, str(case3), "--output-dir", str(tmp_path / "r3")]
                             + (["--no-render"] if tool == "granularfoam-results" else []),
                             capture_output=True, text=True)
        assert res.returncode == 1, (tool, res.stdout + res.stderr)
        assert "the 3-D silo with an eccentric outlet" in res.stderr
        assert "python -m granularfoam.silo3d" in res.stderr and "--report" in res.stderr
    assert not (tmp_path / "r3").exists()


@pytest.mark.parametrize("damage,failed", [
    (lambda s: -np.abs(s), "FAILED: wall_normal_stress: sigma_n < 0"),
    (lambda s: np.where(np.arange(s.size) == 3, np.nan, s), "FAILED: finite: NaN or Inf"),
])
def test_check_fails_on_a_bad_wall_stress(own_silo, tmp_path, damage, failed):
    """The check's verdicts can fail: the same run with its latest binWall
    table made negative, or NaN in one face."""
    case = tmp_path / "damaged"
    shutil.copytree(own_silo, case, symlinks=True)
    tables = sorted((case / "postProcessing" / "wallStress").glob("*/binWall.dat"),
                    key=lambda p: float(p.parent.name))
    path = tables[-1]
    lines = path.read_text().splitlines()
    head = [l for l in lines if l.startswith("#")]
    data = np.loadtxt(path, comments="#", ndmin=2)
    data[:, 3] = damage(data[:, 3])
    path.write_text("\n".join(head + [" ".join(f"{v:.10g}" for v in row)
                                      for row in data]) + "\n")
    proc = subprocess.run(["granularfoam-check", str(case), "--quiet"],
                          capture_output=True, text=True)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert failed in proc.stderr and "Traceback" not in proc.stderr
    # and granularfoam-results writes nothing of it
    res = subprocess.run(["granularfoam-results", str(case), "--output-dir",
                          str(tmp_path / "results"), "--no-render"],
                         capture_output=True, text=True)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "no results written" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "results").exists()


def test_own_silo_results_report_wall_friction_both_ways(own_silo, tmp_path):
    out = tmp_path / "results"
    res = subprocess.run(["granularfoam-results", str(own_silo), "--output-dir", str(out),
                          "--no-render"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "fitted (Janssen bin / Walker hopper, K = 1 fixed)" in res.stdout
    assert "measured mu_w = tau_w/sigma_n along the wall (mean)" in res.stdout
    fit = json.loads((out / "fit.json").read_text())
    assert fit["geometry"]["bin_radius"] == pytest.approx(0.3)
    wf = fit["wall_friction"]
    assert wf["fitted"]["phi_w_bin"] == fit["phi_w_bin"]
    assert "Janssen" in wf["fitted"]["what"] and "tau_w/sigma_n" in wf["measured"]["what"]
    for part in ("bin_saturated", "hopper"):
        assert wf["measured"][part] is not None, wf["measured"]
        assert 0 < wf["measured"][part]["mu_w"] < 1
    assert fit["at_bound"] == []
    for png in ("wallNormalStress.png", "wallFriction.png", "flowField.png"):
        assert (out / png).stat().st_size > 10_000


@pytest.mark.parametrize("tool, code", [("granularfoam-check", 2),
                                        ("granularfoam-results", 1),
                                        ("granularfoam-fit", 1)])
def test_silo_tools_on_a_flat_silo_point_to_its_own(tmp_path, tool, code):
    """The flat-bottomed silo has a bin and a floor: the silo's tools said
    "[Errno 2] No such file or directory: .../hopperWall.dat"; they now name
    the case's kind and its own results tool."""
    case = tmp_path / "flat"
    case.mkdir()
    (case / "geometry.json").write_text(json.dumps({"kind": "flatSilo", "geometry": {}}))
    proc = subprocess.run([tool, str(case)], capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode == code, out
    assert "is a flat-bottomed silo" in out and "granularfoam.flatresults" in out, out
    assert "Traceback" not in out
