"""The DEM-limit bench: a coupled run's wall time against LIGGGHTS alone on the same beads."""
import json

from cfdemrun.studies.bench_dem_limit import bench_dem_limit
from tests.small_scenes import SMALL_SUBMERGED_COLLAPSE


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
