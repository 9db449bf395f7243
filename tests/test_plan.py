"""The plan: time step from the Rayleigh criterion, particle counts, grids, events."""
from pathlib import Path

import pandas as pd
import pytest

from cfdemrun import physics
from cfdemrun.families.granular.plan import Box, make_plan, processor_grid
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

REFDATA = Path(__file__).resolve().parents[1].parent / "shared" / "refdata"


def collapse(*sets):
    return build_scene(apply_sets(load_preset("collapse"), list(sets)))


@pytest.mark.skipif(not (REFDATA / "dem_rayleigh_timestep.csv").exists(), reason="shared/refdata not present")
def test_rayleigh_time_matches_reference_table():
    table = pd.read_csv(REFDATA / "dem_rayleigh_timestep.csv", comment="#")
    for row in table.itertuples():
        assert physics.rayleigh_time(row.d_m, 2500, row.Y_Pa, row.nu) == pytest.approx(row.t_Rayleigh_s, rel=1e-4)


def test_timestep_is_the_stated_fraction_of_rayleigh():
    plan = make_plan(collapse(), 1)
    assert plan.rayleigh_fraction == pytest.approx(0.2)
    assert plan.timestep == pytest.approx(0.2 * physics.rayleigh_time(8e-4, 2500, 5e6, 0.45))


def test_dry_scene_runs_the_dem_only():
    plan = make_plan(collapse(), 2)
    assert plan.engines == ["dem"]
    assert plan.models["fluid"] is None


def test_particle_count_follows_packing():
    plan = make_plan(collapse(), 1)
    expected = 0.6 * 0.0975 * 0.049 * 0.0024 / physics.sphere_volume(8e-4)
    assert plan.particles_kept == pytest.approx(expected, rel=1e-3)
    assert plan.particles_inserted > plan.particles_kept


def test_processor_grid_balances_the_mass():
    scene = collapse()
    plan = make_plan(scene, 2)
    settle, release = plan.stages
    assert settle.grid == (2, 1, 1)  # the settling box is the column itself
    # not across the 2.4 mm periodic width (every particle would be a ghost of the other rank):
    # along x, the box reaching below the back wall so that the cut halves the column
    assert release.grid == (2, 1, 1) and release.balance == pytest.approx(1.0)
    assert release.box.hi[0] == scene.geometry.tank_length
    assert (release.box.lo[0] + release.box.hi[0]) / 2 == pytest.approx(scene.geometry.column_length / 2)
    # a slide's whole mass moves down the incline: no cut along x for its release
    slide = make_plan(build_scene(load_preset("slide")), 2).stages[1]
    assert slide.grid == (1, 2, 1) and slide.box.lo[0] == 0.0
    grid, balance, box = processor_grid(2, Box((0, 0, 0), (3, 0.6, 1)), (0, 0, 0), (1, 0.6, 1), cutoff=0.4)
    assert grid == (1, 1, 2) and balance == pytest.approx(1.0)  # y too thin for two ranks
    # slabs of 3 cutoffs: a third of each rank's particles are copies; the uncut x is better
    grid, _, _ = processor_grid(2, Box((0, 0, 0), (1, 0.6, 2.4)), (0, 0, 0), (1, 0.6, 2.4), cutoff=0.1)
    assert grid == (1, 1, 2)


def test_events_are_ordered_and_gate_removed_after_it_clears_the_column():
    scene = collapse()
    plan = make_plan(scene, 1)
    steps = [e.step for e in plan.events]
    assert steps == sorted(steps)
    gate = next(e for e in plan.events if "gate_stop" in e.actions)
    assert gate.time * scene.gate.speed > scene.geometry.column_height
    assert plan.events[-1].step == plan.stages[1].steps
    assert "restart" in plan.events[-1].actions


def test_settle_friction_applies_to_the_settling_stage_only(tmp_path):
    from cfdemrun.families.granular import case as render

    scene = collapse("numerics.settle_friction=0.05")
    plan = make_plan(scene, 1)
    settle = render.render_settle(scene, plan, tmp_path).read_text()
    release = render.render_release(scene, plan, tmp_path).read_text()
    low = settle.index("coefficientFriction peratomtypepair 3 " + " ".join(["0.05"] * 9))
    # the relaxation after the trim runs at the material's friction: at rest when released
    assert low < settle.index("delete_atoms") < settle.index("coefficientFriction peratomtypepair 3 0.4 0.4 0.6")
    assert "coefficientFriction peratomtypepair 3 0.4 0.4 0.6" in release


def test_settle_rolling_friction_applies_to_the_settling_stage_only_even_for_free_rolling_grains(tmp_path):
    from cfdemrun.families.granular import case as render

    scene = collapse("material.rolling_friction=0", "numerics.settle_friction=1",
                     "numerics.settle_rolling_friction=0.45")
    plan = make_plan(scene, 1)
    assert dict(plan.rows())["packing"] == ("settled at sliding friction 1 (numerics.settle_friction) and rolling "
                                            "resistance 0.45 (numerics.settle_rolling_friction), relaxed at the "
                                            "material's frictions before the release")
    settle = render.render_settle(scene, plan, tmp_path).read_text()
    release = render.render_release(scene, plan, tmp_path).read_text()
    rough, free = (f"coefficientRollingFriction peratomtypepair 3 {' '.join([mu] * 9)}" for mu in ("0.45", "0.0"))
    # rough while the grains settle, free-rolling from the relaxation on
    assert settle.index(rough) < settle.index("run", settle.index(rough)) < settle.index("delete_atoms") \
        < settle.rindex(free)
    assert rough not in release and free in release
    # the contact law keeps its rolling model in both stages: the restart carries each contact's rolling spring
    for text in (settle, release):
        assert "pair_style      gran model hertz tangential history rolling_friction epsd\n" in text


@pytest.mark.parametrize("model, named", [("cdt", "cdt 0.45"), ("epsd", "epsd 0.45, damping 0.3"),
                                           ("epsd2", "epsd2 0.45")])
def test_the_plan_names_the_rolling_resistance_model_the_engine_is_given(tmp_path, model, named):
    from cfdemrun.families.granular import case as render

    scene = collapse(f"material.rolling_model={model}")
    plan = make_plan(scene, 1)
    assert dict(plan.rows())["contact"].endswith(f"rolling resistance {named}")
    for stage in (render.render_settle(scene, plan, tmp_path), render.render_release(scene, plan, tmp_path)):
        text = stage.read_text()
        assert f"pair_style      gran model hertz tangential history rolling_friction {model}\n" in text
        # only the spring-dashpot model has (and LIGGGHTS then requires) the dashpot's coefficient
        assert ("coefficientRollingViscousDamping peratomtypepair 3 0.3 " in text) == (model == "epsd")
    off = make_plan(collapse("material.rolling_friction=0"), 1)
    assert dict(off.rows())["contact"].endswith("rolling resistance none")


def test_a_settling_too_short_for_the_fill_to_land_is_refused_with_the_time_it_needs():
    from cfdemrun.errors import SceneError

    # the collapse into water at twice its size (Dec 25): settled 0.2 s, the column stood 0.159 m of 0.2, loose
    twice = ["geometry.column_length=0.1", "geometry.column_height=0.2", "geometry.tank_length=1.5",
             "fluid.water_x=[0.1,1.5]", "fluid.water_depth=0.05", "fluid.tank_height=0.24",
             "fluid.gauges_x=[0.44,0.54,0.64]"]
    scene = build_scene(apply_sets(load_preset("collapse_into_water"), twice))
    with pytest.raises(SceneError) as refused:
        make_plan(scene, 2)
    assert [p.split(" (allowed")[1] for p in refused.value.problems
            if p.startswith("numerics.settle_time: 0.2 s ends before")] == [" >= 0.246 s)"]
    make_plan(build_scene(apply_sets(load_preset("collapse_into_water"), twice + ["numerics.settle_time=0.3"])), 2)
