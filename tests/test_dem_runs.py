"""Real LIGGGHTS runs of small dry scenes, checked against physics, not 'it ran'."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cfdemrun.families.granular import stages as api
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from small_scenes import SMALL_COLLAPSE, SMALL_SLIDE, needs_liggghts, start_interruptible

pytestmark = [needs_liggghts, pytest.mark.engine]
D = 8e-4  # bead diameter of the presets


@pytest.fixture(scope="module")
def collapse_run(tmp_path_factory):
    scene = build_scene(apply_sets(load_preset("collapse"), SMALL_COLLAPSE))
    return api.run(scene, tmp_path_factory.mktemp("collapse") / "run", np=2, progress=False)


def test_a_reported_restart_drops_only_the_older_ones(tmp_path):
    # the log is read behind the engine: when the line of step 1134's restart is read, step
    # 2268's may be written already, and must stay
    (tmp_path / "restart").mkdir()
    for name in ("settle", "release_1134", "release_2268"):
        (tmp_path / "restart" / f"{name}.restart").write_text("x")
    api.drop_older_restarts(tmp_path, 1134)
    assert sorted(p.stem for p in (tmp_path / "restart").iterdir()) == ["release_1134", "release_2268", "settle"]
    api.drop_older_restarts(tmp_path, 2268)
    assert sorted(p.stem for p in (tmp_path / "restart").iterdir()) == ["release_2268", "settle"]


@pytest.mark.cores(2)
def test_particle_count_conserved(collapse_run):
    p = collapse_run.summary["particles"]
    assert p["conserved"] and p["initial"] > 1000
    assert (collapse_run.runout["particles"] == p["initial"]).all()


@pytest.mark.cores(2)
def test_initial_column_settled_to_target(collapse_run):
    s = collapse_run.summary
    assert s["initial_height_m"] == pytest.approx(s["h0_m"], rel=0.03)
    assert 0.55 <= s["initial_packing_fraction"] <= 0.64


@pytest.mark.cores(2)
def test_deposit_at_rest_and_final_height_is_h0(collapse_run):
    s = collapse_run.summary
    assert s["final_mean_speed_m_s"] < s["static_speed_m_s"]
    assert s["final_height_ratio"] == pytest.approx(1.0, abs=0.05)  # Lube 2005: H_inf = h0 for a < 1.15


@pytest.mark.cores(2)
def test_runout_monotone_and_of_published_size(collapse_run):
    r = collapse_run.runout
    assert r["runout"].iloc[0] == pytest.approx(0.0, abs=0.05)
    # The front is the farthest grain still touching the mass: tip grains rolling ahead join and
    # leave it, so it may step back by a few grains (up to 6 d seen), never by more than 8 d;
    # and it only gains ground overall: never below its earlier value by 8 d at any later time.
    front = r["front_x"].values
    assert (np.diff(front) > -8 * D).all()
    assert (front >= np.maximum.accumulate(front) - 8 * D).all()
    assert front[-1] > front[len(front) // 2]
    lo, hi = 0.5, 1.0  # 1.2 a .. 1.8 a with a = 0.5 is 0.6 .. 0.9; widened for a 19-grain-high column
    assert lo < collapse_run.summary["final_runout"] < hi


@pytest.mark.cores(2)
def test_outputs_written(collapse_run):
    out = collapse_run.path
    for name in ("summary.json", "runout.csv", "runout.png", "profiles.csv", "profiles.png",
                 "velocity.csv", "forces_T2.csv", "plan.json", "scene.yaml", "log.settle", "log.release",
                 "particles.pvd"):
        assert (out / name).exists(), name
    assert len(list((out / "vtk").glob("*.vtp"))) >= 4
    summary = json.loads((out / "summary.json").read_text())
    assert summary["engines"] == ["dem"]
    # normal contact forces are largest at the bottom of the mass
    layers = summary["normal_force_by_layer"]["T2"]["mean_fn"]
    assert layers[0] > layers[-1]


@pytest.mark.cores(2)
def test_dry_scene_starts_no_openfoam(collapse_run):
    logs = sorted(p.name for p in collapse_run.path.glob("log.*"))
    assert logs == ["log.release", "log.settle"]
    assert not (collapse_run.path / "system").exists()


@pytest.mark.cores(2)
def test_a_slide_on_four_ranks_follows_its_mass_with_the_grid_and_its_front_travels_down_the_incline(tmp_path):
    """Cut in 4 along x, the settled incline's elements once had to skip a rank when the box grew
    to the release's ("Mesh elements have been lost"); the release re-chooses its grid at each
    restart (tests/test_regrid.py)."""
    scene = build_scene(apply_sets(load_preset("slide"), SMALL_SLIDE))
    assert make_plan(scene, 4).stages[0].grid == (4, 1, 1)
    res = api.run(scene, tmp_path / "slide", np=4, progress=False)
    segments = json.loads((tmp_path / "slide" / "status.json").read_text())["segments"]
    assert len({s["grid"] for s in segments}) > 1, "the mass moved on, and the grid with it"
    assert all(s["speedup_bound"] >= s["kept_grid_bound"] for s in segments[1:])
    r = res.runout
    assert res.summary["particles"]["conserved"]
    assert (np.diff(r["front_x"].values) > -8 * D).all()
    # the front passes the toe of the incline (x = 0.05) and spreads on the floor
    assert r["front_x"].iloc[-1] > scene.geometry.slope_toe
    assert res.summary["final_mean_speed_m_s"] < res.summary["static_speed_m_s"]


def test_interrupted_run_resumes_from_its_last_restart(tmp_path):
    out = tmp_path / "r"
    cmd = [sys.executable, "-m", "cfdemrun.cli", "collapse", "--out", str(out), "--np", "1",
           *sum((["--set", s] for s in SMALL_COLLAPSE), [])]
    env = dict(os.environ)
    proc = start_interruptible(cmd)
    deadline = time.time() + 600
    log = out / "log.release"
    while time.time() < deadline:
        if log.exists() and "restart written at step" in log.read_text(errors="replace"):
            break
        time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)
    proc.wait(timeout=60)
    assert (out / "restart" / "settle.restart").exists()
    res = subprocess.run(cmd + ["--resume"], env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["particles"]["conserved"]
    assert list(out.glob("in.release.resume_*")), "the release was resumed, not restarted"
