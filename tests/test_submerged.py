"""Real coupled runs (LIGGGHTS + cfdemSolverVOF) of the small submerged collapse, checked
against conservation, the dry collapse with the same beads, and serial vs parallel."""
import json

import numpy as np
import pandas as pd
import pytest

from cfdemrun import api
from cfdemrun.coupled.settle import solver_path
from cfdemrun.scene import apply_sets, build_scene, load_preset

from small_scenes import SMALL_COLLAPSE, SMALL_SUBMERGED_COLLAPSE, needs_liggghts

pytestmark = [needs_liggghts, pytest.mark.engine,
              pytest.mark.skipif(not solver_path().exists(), reason="cfdemSolverVOF not built (make setup)")]


def submerged(*sets):
    return build_scene(apply_sets(load_preset("collapse_submerged"), SMALL_SUBMERGED_COLLAPSE + list(sets)))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("submerged")
    scene = submerged()
    # Same beads, same friction, dry: the reference the submerged run must be slower than
    dry = build_scene(apply_sets(load_preset("collapse_submerged"), SMALL_COLLAPSE + ["end_T=8"]) | {"fluid": None})
    return {
        "serial": api.run(scene, base / "np1", np=1, progress=False),
        "parallel": api.run(scene, base / "np2", np=2, progress=False),
        "dry": api.run(dry, base / "dry", np=2, progress=False),
    }


def test_no_particle_lost_and_water_volume_conserved(runs):
    for key in ("serial", "parallel"):
        s = runs[key].summary
        assert s["particles"]["conserved"] and s["particles"]["initial"] > 1000, key
        volume = s["fluid"]["water_volume"]
        assert abs(volume["relative_change"]) < 1e-6, (key, volume)
        assert volume["max_relative_departure"] < 1e-6, (key, volume)


def test_serial_and_two_ranks_agree(runs):
    a, b = runs["serial"].summary, runs["parallel"].summary
    assert b["final_runout"] == pytest.approx(a["final_runout"], rel=0.02)


def test_submerged_collapse_is_slower_and_keeps_its_height(runs):
    wet, dry = runs["parallel"], runs["dry"]
    assert wet.summary["final_height_ratio"] == pytest.approx(1.0, abs=0.05)

    def time_to(result, fraction):
        r = result.runout
        return float(r["T"][r["runout"] >= fraction * r["runout"].iloc[-1]].iloc[0])

    # the water holds the grains back: half the final runout is reached much later
    assert time_to(wet, 0.5) > 1.5 * time_to(dry, 0.5)
    assert wet.summary["final_runout"] < dry.summary["final_runout"]


def test_regime_numbers_and_fluid_outputs(runs):
    res = runs["parallel"]
    s = res.summary
    assert s["engines"] == ["dem", "cfd"]
    assert s["regime"]["fluid"] == "water" and s["regime"]["regime"] == "inertial"
    assert s["regime"]["St"] == pytest.approx(5.39, rel=0.01) and s["regime"]["r"] == pytest.approx(1.58, rel=0.01)
    out = res.path
    for name in ("water_surface.csv", "fluid_velocity.csv", "surfaces.png", "fluid_velocity_T2.png",
                 "runout.png", "cfd/case.foam", "cfd/log.liggghts"):
        assert (out / name).exists(), name
    surface = pd.read_csv(out / "water_surface.csv")
    # the free surface stays near the still-water level (2.5 cm) within a cell
    assert np.abs(surface["z_surface"] - 0.025).max() < 0.0025
    timing = s["fluid"]["solver_timing"]
    assert {"DEM", "p", "U", "alpha"} <= set(timing)
    assert json.loads((out / "plan.json").read_text())["fluid"]["gate"] is not None
