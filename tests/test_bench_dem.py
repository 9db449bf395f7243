"""The DEM benches: the DEM inside a run and a coupled run's wall time, against LIGGGHTS alone on
the same beads."""
import json

import pytest

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets
from cfdemrun.studies.bench.dem import _in_run_rows
from cfdemrun.studies.bench.dem_limit import bench_dem_limit
from tests.small_scenes import SMALL_SUBMERGED_COLLAPSE, TINY, as_sets


def test_the_in_run_dem_is_cut_where_the_gate_stops_and_each_part_has_the_engine_alone_beside_it(tmp_path):
    scene = build_scene(apply_sets(load_preset("collapse"), as_sets(TINY)))
    granular.run(scene, tmp_path, np=1, force=True, progress=False)
    plan = make_plan(scene, 1)
    rows = {r["run"]: r for r in _in_run_rows("release", scene, plan, tmp_path, tmp_path / "log.release", 1)}
    rising, flowing, whole = rows["release, gate rising"], rows["release, flowing"], rows["release"]
    beads = json.loads((tmp_path / "summary.json").read_text())["particles"]["final"]
    stop = plan.gate_stop_step()
    assert rising["particle_steps"] == stop * beads
    assert rising["particle_steps"] + flowing["particle_steps"] == whole["particle_steps"] == plan.stages[1].steps * beads
    # the references: the gate rising from the settled column, then the run's beads in motion
    assert "move/mesh" in (tmp_path / "in.plain_rising").read_text()
    flowing_in = (tmp_path / "in.plain_flowing").read_text()
    assert f"release_{plan.stages[1].steps}.restart" in flowing_in and "gate" not in flowing_in.split("read_restart")[1]
    # the whole release against the engine alone is a weighted mean of its two parts
    low, high = sorted((rising["of_engine"], flowing["of_engine"]))
    assert low <= whole["of_engine"] <= high


@pytest.mark.cores(2)
def test_the_dem_limit_counts_every_particle_step_and_holds_the_dem_inside_the_wall_time(tmp_path):
    sets = [s for s in SMALL_SUBMERGED_COLLAPSE if not s.startswith(("end_T", "outputs"))] + [
        "end_T=1", "outputs.profiles_T=[0,1]", "outputs.velocity_T=[1]", "outputs.forces_T=[]"]
    table, info = bench_dem_limit(tmp_path, echo=lambda *_: None, sets=tuple(sets))
    rows = {r["stage"]: r for r in info["rows"]}
    plan = json.loads((tmp_path / "run" / "plan.json").read_text())
    release = rows["coupled release"]
    # every DEM step of every bead, counted from the engine's own loop lines
    assert release["particle_steps"] == plan["stages"][1]["steps"] * info["particles"]["final"]
    assert release["limit_s"] == release["particle_steps"] / (info["ranks"] * info["engine_rate_per_core"])
    for row in rows.values():  # the DEM's loops run inside the stage's wall time
        assert row["dem_loop_s"] <= row["wall_s"] and row["wall_over_dem"] >= 1
    assert rows["whole run"]["limit_s"] == rows["settle"]["dem_loop_s"] + release["limit_s"]
    assert (tmp_path / "dem_limit.csv").exists() and list(table["stage"]) == list(rows)


def test_the_dem_step_bench_changes_only_the_dem_step_and_flags_a_halving_beyond_the_seeds():
    import pandas as pd

    from cfdemrun.studies.bench.dem_step import PRESET_FRACTION, halved, points_params

    coupled = points_params("collapse_submerged")
    # the exchange's interval in time is the preset's (10 DEM steps at 0.2 Rayleigh times) at every step
    assert {p["fluid.coupling_interval"] * p["numerics.rayleigh_fraction"] for p in coupled} == {2.0}
    assert all("fluid.coupling_interval" not in p for p in points_params("collapse"))
    runs = [{"scene": "s", "rolling_model": m, "rayleigh_fraction": f, "seed": seed, "runout_T8": 0.5,
             "runout_T12": None, "final_runout": final}
            for m, shift in (("steady", 0.0), ("moving", -0.08)) for seed, noise in enumerate((-0.01, 0.0, 0.01))
            for f, final in ((PRESET_FRACTION, 0.8 + noise), (PRESET_FRACTION / 2, 0.8 + shift + noise))]
    rows = halved(pd.DataFrame(runs)).set_index(["rolling_model", "quantity"])
    assert rows.loc[("steady", "final_runout"), "converged"]
    # -10 % against a pooled sd of 0.01: beyond max(2 sd, 3 %) = 0.024
    assert not rows.loc[("moving", "final_runout"), "converged"]
    assert abs(rows.loc[("moving", "final_runout"), "change_pct"] + 10) < 1e-9
    assert ("moving", "runout_T12") not in rows.index  # no run reached T = 12
