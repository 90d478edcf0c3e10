# granularFoam: dense granular flow on OpenFOAM. SPDX-License-Identifier: GPL-3.0-or-later
"""ParaView images (pvbatch through xvfb-run), the Fig. 4 style flow field and
the results step (granularfoam-results) on a short run of the silo tutorial.

The case: the silo tutorial on the coarse mesh with theta frozen
(solveTheta false, theta0 = 2, so nu ~ 1.3e-3 m2/s), vout ramped over 1 s,
15 fixed steps of 0.1 s.  That is the start of a discharge, not the paper's
steady state (kept short: the rendering is what is tested); it has every field
the tools use (U, theta, nu, p, wallNormalStress) and the wall-stress tables.
"""

from __future__ import annotations

import json
import subprocess
import warnings

import numpy as np
import pytest
from matplotlib.image import imread

from granularfoam.analysis import case_results
from granularfoam.case import setup_silo_case
from granularfoam.flowfield import plot_flow_field, read_flow_field
from granularfoam.geometry import SiloGeometry
from granularfoam.paraview import IMAGES, missing_tools
from granularfoam.results import read_wall_profile
from granularfoam.run import run_case

END = 1.5
NO_RENDER = missing_tools()
needs_pvbatch = pytest.mark.skipif(NO_RENDER is not None,
                                   reason=f"ParaView images not tested: {NO_RENDER}")


@pytest.fixture(scope="module")
def silo(tmp_path_factory):
    case = tmp_path_factory.mktemp("pv") / "silo"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)       # coarse: shear band warning
        setup_silo_case(case, "coarse",
                        {"theta0": 2.0, "solveTheta": False, "rampTime": 1.0},
                        control={"endTime": END, "deltaT": 0.1, "adjustTimeStep": False,
                                 "writeInterval": END})
    run_case(case, progress=False)
    return case


@pytest.fixture(scope="module")
def results(silo, tmp_path_factory):
    """The results step, once (one pvbatch run for the tests below)."""
    out = tmp_path_factory.mktemp("results") / "results"
    return out, case_results(silo, out, time=f"{END:g}")     # a short run: not steady


def check_png(path, min_colours=20):
    """A PNG that shows something: not empty, not one colour, not all background."""
    assert path.is_file() and path.stat().st_size > 0, path
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", path
    img = imread(path)[..., :3]
    rgb = (img.reshape(-1, 3) * 255).astype(np.uint32)
    colours = np.unique((rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2])
    assert len(colours) >= min_colours, f"{path}: {len(colours)} colours"
    not_white = np.any(img < 0.95, axis=-1).mean()
    assert not_white > 0.02, f"{path}: {100 * not_white:.1f}% of the pixels drawn"


@needs_pvbatch
def test_pvbatch_renders_every_field_at_the_latest_time(silo, results):
    out, r = results
    images = {k: out / v for k, v in r["paraview"].items()}
    assert sorted(images) == sorted(IMAGES)
    for path in images.values():
        check_png(path)
    info = json.loads((out / "paraview" / "render.json").read_text())
    assert info["time"] == pytest.approx(END)
    ranges = {k: v["range"] for k, v in info["images"].items()}
    assert ranges["theta"] == pytest.approx([2.0, 2.0])          # frozen
    assert 0 < ranges["U"][1] < 1
    # the walls ParaView coloured carry the function object's values
    profile = read_wall_profile(silo)
    assert ranges["wallNormalStress"][1] == pytest.approx(profile.sigma_n.max(), rel=1e-5)
    assert ranges["wallNormalStress"][0] == pytest.approx(profile.sigma_n.min(), rel=1e-4)


def test_flow_field_in_the_rz_plane_and_fig4(silo, tmp_path):
    geo = SiloGeometry.from_json(silo / "geometry.json")
    f = read_flow_field(silo)
    assert f.time == pytest.approx(END) and f.r.size == 1200
    assert f.r.max() < geo.bin_radius and f.z.min() > 0
    assert np.all(f.r <= geo.wall_radius(f.z) + 1e-9)
    assert np.all(f.theta == 2.0) and f.nu is not None
    # volume flux through a horizontal layer of cells in the bin = outlet flux
    # (incompressible, impermeable walls): sum u_z dA over the ring areas
    layer = np.abs(f.z - f.z[np.argmin(np.abs(f.z - 1.8))]) < 1e-6
    r = np.sort(f.r[layer])
    order = np.argsort(f.r[layer])
    edges = np.concatenate([[0], 0.5 * (r[1:] + r[:-1]), [geo.bin_radius]])
    q_bin = np.sum(f.u_z[layer][order] * np.pi * np.diff(edges**2))
    q_out = -0.05 * np.pi * geo.outlet_radius**2            # vout after the 1 s ramp
    assert q_bin == pytest.approx(q_out, rel=0.05)
    path = tmp_path / "flowField.png"
    plot_flow_field(f, geo, path, title="test")
    check_png(path)


@needs_pvbatch
def test_results_step_writes_every_output(silo, results):
    out, r = results
    assert float(r["time"]) == END
    for name in ("wallNormalStress.png", "wallFriction.png", "flowField.png"):
        check_png(out / name)
    for name in IMAGES:
        check_png(out / "paraview" / f"{name}.png")
    assert set(r["paraview"]) == set(IMAGES)
    assert (silo / r["foam_file"]).is_file()
    fit = json.loads((out / "fit.json").read_text())
    for key in ("case", "time", "function_object", "phi", "phi_err", "phi_w_bin",
                "phi_w_bin_err", "phi_w_hopper", "phi_w_hopper_err", "K", "K_err",
                "K_fixed", "rms_bin", "rms_hopper", "janssen", "walker", "rho", "g",
                "geometry", "units"):
        assert key in fit, key
    for key in ("phi", "phi_w_bin", "phi_w_hopper", "K", "rms_bin", "rms_hopper"):
        assert np.isfinite(fit[key]), key
    assert json.loads((out / "results.json").read_text()) == r


def test_results_command_line_without_images(silo, tmp_path):
    out = tmp_path / "res"
    proc = subprocess.run(["granularfoam-results", str(silo), "--output-dir", str(out),
                           "--no-render"], capture_output=True, text=True)
    # a short run, not steady: its latest write is not taken as a result
    assert proc.returncode == 1 and "without the steady state" in proc.stderr, proc.stderr
    assert not out.exists()
    proc = subprocess.run(["granularfoam-results", str(silo), "--output-dir", str(out),
                           "--no-render", "--time", f"{END:g}"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "ParaView images skipped" in proc.stdout
    for name in ("fit.json", "wallNormalStress.png", "wallFriction.png", "flowField.png",
                 "en1991.json", "results.json"):
        assert (out / name).stat().st_size > 0, name
    # results.json lists every file it wrote (the age files under "age"),
    # and so does the summary line
    r = json.loads((out / "results.json").read_text())
    assert r["files"]["en1991"] == "en1991.json"
    listed = [*r["files"].values(), *(r["age"][k] for k in ("figure", "json")
                                      if k in r["age"])]
    for name in listed:
        assert (out / name).is_file() and name in proc.stdout, name
