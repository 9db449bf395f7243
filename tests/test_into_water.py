"""Dry grains running into water: the plan (water only ahead of the gate, bad regions refused) and a
small real collapse into a water layer, its impulse wave checked against shallow-water theory."""
import math

import pytest
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.errors import SceneError
from cfdemrun.families.granular import coupled
from cfdemrun.families.granular import stages as api
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.physics import G
from cfdemrun.post import reference
from cfdemrun.scenefile import apply_sets
from cfdemrun.studies.validate.impulse_wave import SMALL_INTO_WATER
from cfdemrun.templates import render_templates

from small_scenes import needs_liggghts


def into_water(*sets):
    return build_scene(apply_sets(load_preset("collapse_into_water"), list(sets)))


def test_into_water_plans_three_phases_with_water_only_ahead_of_the_gate(tmp_path):
    scene = into_water()
    plan = make_plan(scene, 2)
    assert plan.engines == ["dem", "cfd"]
    assert plan.fluid.water_x == (0.05, 0.75) and plan.fluid.gate["x"] == 0.05
    assert not any("dry" in w for w in plan.warnings)  # a dry column is the point, not a warning
    render_templates(coupled.template_dirs(scene), coupled.context(scene, plan), tmp_path)
    fields = (tmp_path / "system" / "setFieldsDict").read_text()
    assert "box (0.05 -1 -1) (10 10 0.025)" in fields  # water from the gate, up to the still-water line
    probes = (tmp_path / "system" / "controlDict").read_text()
    # every cell centre of the three gauge columns, 48 cells high
    assert probes.count("(0.2212") == 48 and probes.count("(0.2712") == 48 and probes.count("(0.3212") == 48
    # the submerged collapse keeps water over the whole tank
    sub = build_scene(load_preset("collapse_submerged"))
    ctx = coupled.context(sub, make_plan(sub, 1))
    assert ctx["water_x"] == [0.0, sub.geometry.tank_length] and ctx["gauge_points"] == []


def test_the_slide_into_water_has_its_still_water_line_below_the_mass():
    scene = build_scene(load_preset("slide_into_water"))
    plan = make_plan(scene, 2)
    assert scene.fluid.water_depth < plan.fluid.gate["z_bottom"]  # the gate's foot on the incline: 0.14 m
    assert not any("dry" in w for w in plan.warnings)
    floors = [g["floor"] for g in plan.fluid.gauges]
    assert floors == [0.0, 0.0, 0.0]  # on the flat floor beyond the toe


@pytest.mark.parametrize("sets, key, words", [
    (["fluid.water_x=[0.05,0.9]"], "fluid.water_x", "outside the tank"),
    (["fluid.water_x=[0.02,0.75]"], "fluid.water_x", "over the mass"),
    (["fluid.water_x=[0.1,0.75]"], "fluid.water_x", "nothing holding it"),
    (["fluid.water_x=[0.05,0.5]"], "fluid.water_x", "end wall"),
    (["fluid.gate_in_fluid=false"], "fluid.gate_in_fluid", "hold it"),
    (["fluid.gauges_x=[0.03]"], "fluid.gauges_x", "ahead of the gate"),
])
def test_a_bad_water_region_or_gauge_is_refused_with_one_line(sets, key, words):
    with pytest.raises(SceneError) as err:
        make_plan(into_water(*sets), 1)
    assert len(err.value.problems) == 1
    assert err.value.problems[0].startswith(key) and words in err.value.problems[0]


def test_the_dry_run_shows_the_water_ahead_of_the_gate_and_the_gauges():
    res = CliRunner().invoke(main, ["collapse", "--into-water", "--dry-run"])
    assert res.exit_code == 0, res.output
    assert "LIGGGHTS (DEM) + cfdemSolverVOF" in res.output
    assert "25 mm deep from x = 0.05 m (the gate, which holds it) to 0.75 m, air above; gauges at x = 0.22, 0.27, " \
           "0.32 m" in res.output


def test_the_cli_refuses_a_water_region_over_the_column_with_exit_2_before_launching(tmp_path):
    res = CliRunner().invoke(main, ["collapse", "--into-water", "--out", str(tmp_path / "r"),
                                    "--set", "fluid.water_x=[0.0,0.5]"])
    assert res.exit_code == 2 and "fluid.water_x" in res.output
    assert not (tmp_path / "r").exists()
    both = CliRunner().invoke(main, ["collapse", "--into-water", "--submerged", "--dry-run"])
    assert both.exit_code == 2 and "choose one" in both.output


def test_piston_law_is_linear_for_small_froude_and_inverts():
    assert reference.piston_bore_amplitude(0.01) == pytest.approx(0.01, rel=0.01)
    for a in (0.1, 0.5, 1.0):
        assert reference.piston_bore_amplitude(reference.piston_bore_froude(a)) == pytest.approx(a, rel=1e-9)


def engine(test):
    """Runs LIGGGHTS and cfdemSolverVOF."""
    for mark in (needs_liggghts, pytest.mark.engine,
                 pytest.mark.skipif(not solver_path().exists(), reason="cfdemSolverVOF not built (make setup)")):
        test = mark(test)
    return test


@engine
def test_blockmesh_puts_the_growing_cells_where_the_plan_does(tmp_path):
    import numpy as np

    from cfdemrun.engines.openfoam import cell_centres, utility
    from cfdemrun.families.granular.fluid_plan import x_faces

    scene = into_water()
    plan = make_plan(scene, 1)
    case = coupled.render_case(scene, plan, tmp_path)
    utility(case, ["blockMesh"])
    utility(case, ["checkMesh"])
    assert "Mesh OK." in (case / "log.checkMesh").read_text()
    (case / "0").mkdir()
    columns = np.unique(np.round(cell_centres(case)[:, 0], 12))
    faces = x_faces(plan.fluid.x_blocks)
    assert len(columns) == plan.fluid.cells[0] == 193
    assert np.abs(columns - (faces[1:] + faces[:-1]) / 2).max() < 1e-9


@pytest.fixture(scope="module")
def wave_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("into_water")
    small = SMALL_INTO_WATER + ["outputs.vtk=false"]  # the validation's small column, with its plots
    wet = into_water(*small)
    dry = build_scene(apply_sets(load_preset("collapse_into_water"), small) | {"fluid": None})
    return {"wet": api.run(wet, base / "wet", np=2, progress=False),
            "dry": api.run(dry, base / "dry", np=2, progress=False)}


@engine
@pytest.mark.cores(2)
def test_a_column_into_water_raises_a_wave_that_travels_at_the_shallow_water_speed(wave_runs):
    s = wave_runs["wet"].summary
    w = s["waves"]
    first, second = w["gauges"]
    assert not first["grains_reached"] and not second["grains_reached"]
    assert 0 < first["crest_s"] < second["crest_s"]
    # the wave arrives at sqrt(g (h0 + A)) (solitary wave / bore speed), measured over 6 cm: faster than a
    # linear wave (its crest, 2 cells high on this coarse a mesh, lags: 0.37 m/s against 0.44)
    assert w["arrival_speed_m_s"] == pytest.approx(w["crest_speed_shallow_water_m_s"], rel=0.15)
    assert w["arrival_speed_m_s"] > math.sqrt(G * w["water_depth_m"])
    assert 0.05 < w["A_over_h0"] < 1.0 and w["froude_front"] > 0
    assert (wave_runs["wet"].path / "waves.csv").exists() and (wave_runs["wet"].path / "waves.png").exists()


@engine
@pytest.mark.cores(2)
def test_grains_run_out_shorter_into_water_and_nothing_is_lost(wave_runs):
    wet, dry = wave_runs["wet"].summary, wave_runs["dry"].summary
    assert wet["final_runout"] < dry["final_runout"]
    assert wet["particles"]["conserved"] and dry["particles"]["conserved"]
    assert wet["particles"]["initial"] == dry["particles"]["initial"]
    assert abs(wet["fluid"]["water_volume"]["max_relative_departure"]) < 1e-9


@engine
@pytest.mark.cores(2)
def test_the_two_ranks_hold_equal_shares_of_the_fluid_cells(wave_runs):
    """The DEM's slabs meet in the column (96 of the 2,424 cells on the first rank): the tank's far
    end goes to the first rank, a piece of its own, which no grain's copy is sent to."""
    import re

    run = wave_runs["wet"].path
    counts = [int(re.search(r"nCells:(\d+)", (run / "cfd" / f"processor{p}" / "constant" / "polyMesh" / "owner")
                            .read_text()[:4000])[1]) for p in (0, 1)]
    assert counts == [1200, 1224]
    # the growing cells beyond 0.21 m: located by the table, not by a search of the mesh; no grain got there
    log = (run / "log.release").read_text()
    assert "Cell locator: graded Cartesian lattice 101 x 1 x 24" in log
    assert wave_runs["wet"].summary["fluid"]["mesh"]["grains_stayed_on_fine_cells"]
    assert "[0] Coupling: this rank's cells lie in 2 pieces" in (run / "log.release").read_text()


@engine
@pytest.mark.cores(2)
def test_the_cost_row_splits_the_solvers_time_into_the_dem_the_coupling_and_the_fluid(wave_runs):
    from cfdemrun.studies.bench.coupled_cost import cost_row

    row = cost_row("collapse_into_water", wave_runs["wet"].path)
    assert row["solver_over_DEM"] > 1 and row["solver_wall_s"] >= row["solver_s"]
    dem_pct = 100 * row["DEM_s"] / row["solver_s"]
    assert 95 < dem_pct + row["coupling_pct"] + row["fluid_pct"] <= 100.01  # the rest: the gate, the writes
    assert 0 < row["smoothing_pct"] < row["coupling_pct"] and 0 < row["p_pct"] < row["fluid_pct"]
    assert len(row["A_over_h0"]) == 2 and row["cells"] == 2424 and abs(row["water_volume_departure"]) < 1e-9
