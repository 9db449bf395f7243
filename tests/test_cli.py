"""The command line: bad input exits 2 with one line per problem and touches nothing."""
import json

import pytest

from click.testing import CliRunner

from cfdemrun.cli import main


def invoke(*args, env=None):
    return CliRunner().invoke(main, list(args), env=env)


def test_dry_run_prints_a_short_plan_and_launches_nothing(tmp_path):
    res = invoke("collapse", "--dry-run", "--np", "2", "--out", str(tmp_path / "r"))
    assert res.exit_code == 0, res.output
    lines = res.output.splitlines()
    assert len(lines) < 20 and "on 2 rank(s)" in lines[0] and "nothing launched" in lines[0]
    rows = {line.split()[0]: line for line in lines[1:]}
    assert rows["engines"].endswith("LIGGGHTS (DEM)") and "cfdemSolverVOF" not in res.output
    assert {"particles", "DEM", "settle", "release", "memory", "wall", "outputs"} <= set(rows)
    res = invoke("collapse", "--dry-run", "--json", "--np", "2", "--out", str(tmp_path / "r"))
    plan = json.loads(res.output)["plan"]
    assert plan["engines"] == ["dem"] and plan["np"] == 2
    assert not (tmp_path / "r").exists()


def test_the_plans_wall_time_follows_the_measured_cost_model():
    """The estimate printed by --dry-run against the runs it was fitted on (plan.py, Dec 20-21):
    the default submerged collapse to rest on 2 ranks (settling 165 s, release 3,045 s to T = 40.5)
    within 15 %, its first T = 1 on 1 and 2 ranks (169 and 81 s) and the dry release to T = 2
    (203 and 126 s) within 30 %, the machine's spread from one hour to the next included."""
    from cfdemrun.families.granular.plan import make_plan
    from cfdemrun.families.granular.scene import build_scene, load_preset
    from cfdemrun.scenefile import apply_sets

    def estimate(preset, sets, np_):
        return make_plan(build_scene(apply_sets(load_preset(preset), sets)), np_).estimated_wall_s()

    to_rest = estimate("collapse_submerged", ["end_T=40.54"], 2)
    assert abs(to_rest["release"] / 3045 - 1) < 0.15 and abs(to_rest["settle"] / 165 - 1) < 0.15, to_rest
    first_T = ["end_T=1", "outputs.profiles_T=[0,1]", "outputs.velocity_T=[1]", "outputs.forces_T=[]"]
    dry = ["end_T=2", "outputs.profiles_T=[0,1,2]", "outputs.velocity_T=[1,2]", "outputs.forces_T=[]"]
    for preset, sets, measured in (("collapse_submerged", first_T, {1: 169, 2: 81}), ("collapse", dry, {1: 203, 2: 126})):
        for np_, seconds in measured.items():
            release = estimate(preset, sets, np_)["release"]
            assert abs(release / seconds - 1) < 0.3, (preset, np_, release)


def test_bad_scene_exit_code_2_one_line_each(tmp_path):
    res = invoke("collapse", "--out", str(tmp_path / "r"), "--set", "material.diameter=-1",
                 "--set", "material.friction_particle=-0.2", "--set", "geometry.bogus=1")
    assert res.exit_code == 2
    lines = [l for l in res.output.splitlines() if l.startswith("error:")]
    assert len(lines) == 3
    assert any("material.diameter" in l and "greater than 0" in l for l in lines)
    assert not (tmp_path / "r").exists()


def test_existing_results_are_never_overwritten(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "summary.json").write_text("precious")
    res = invoke("collapse", "--out", str(out))
    assert res.exit_code == 2 and "--force" in res.output
    assert (out / "summary.json").read_text() == "precious"
    # --force refuses to delete a directory that is not a cfdemrun run
    res = invoke("collapse", "--out", str(out), "--force")
    assert res.exit_code == 2 and (out / "summary.json").read_text() == "precious"


def test_bad_scene_with_force_keeps_the_old_run(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "scene.yaml").write_text("old")
    res = invoke("collapse", "--out", str(out), "--force", "--set", "numerics.timestep=1")
    assert res.exit_code == 2 and "Rayleigh" in res.output
    assert (out / "scene.yaml").read_text() == "old"


def test_scene_file_errors(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("preset: collapse\ngeometry:\n  column_length: 0.5\n")
    res = invoke("run", str(f), "--dry-run")
    assert res.exit_code == 2 and "geometry.column_length" in res.output
    res = invoke("run", str(tmp_path / "missing.yaml"))
    assert res.exit_code == 2 and "does not exist" in res.output
    f.write_bytes(bytes(range(256)) * 4)
    res = invoke("run", str(f))
    assert res.exit_code == 2 and "not UTF-8" in res.output and "Traceback" not in res.output
    res = invoke("run", str(tmp_path))
    assert res.exit_code == 2 and "directory" in res.output, res.output
    res = invoke("sweep", str(f))
    assert res.exit_code == 2 and "sweep file" in res.output and "not UTF-8" in res.output


def test_doctor_probes_versions_without_leaving_files_behind(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    invoke("doctor")
    assert list(tmp_path.iterdir()) == []


def test_doctor_names_the_fix_when_engines_are_missing(tmp_path):
    res = invoke("doctor", env={"PATH": str(tmp_path), "WM_PROJECT_DIR": str(tmp_path)})
    assert res.exit_code == 1
    assert "[MISSING] interFoam (OpenFOAM)" in res.output
    assert "make setup" in res.output and "apt-get install openfoam" in res.output
    assert "[MISSING] liggghts (DEM)" in res.output


def test_submerged_flag_plans_the_coupled_scene(tmp_path):
    res = invoke("collapse", "--submerged", "--dry-run", "--np", "2", "--out", str(tmp_path / "r"))
    assert res.exit_code == 0 and "cfdemSolverVOF" in res.output and "fluid mesh" in res.output, res.output
    res = invoke("collapse", "--submerged", "--dry-run", "--json", "--np", "2", "--out", str(tmp_path / "r"))
    out = json.loads(res.output)
    assert out["plan"]["engines"] == ["dem", "cfd"]
    assert out["scene"]["material"]["friction_wall"] == 0.1 and out["scene"]["material"]["friction_gate"] == 0.4
    res = invoke("slide", "--submerged", "--dry-run", "--json", "--set", "fluid.turbulence=kEpsilon")
    assert res.exit_code == 0 and json.loads(res.output)["plan"]["fluid"]["models"]["turbulence"] == "kEpsilon"
    res = invoke("slide", "--submerged", "--dry-run", "--set", "fluid.turbulence=LES")
    assert res.exit_code == 2 and "fluid.turbulence" in res.output


def test_compare_overlays_finished_runs(tmp_path):
    for name, final in (("dry", 0.9), ("wet", 0.5)):
        run = tmp_path / name
        run.mkdir()
        (run / "summary.json").write_text(json.dumps({"scene": name, "final_runout": final, "end_T": 8.0,
                                                      "kind": "collapse"}))
        (run / "runout.csv").write_text("t,T,front_x,runout\n0,0,0.1,0\n0.5,8,0.2," + str(final) + "\n")
    png = tmp_path / "cmp" / "runout.png"
    res = invoke("compare", str(tmp_path / "dry"), str(tmp_path / "wet"), "--out", str(png))
    assert res.exit_code == 0, res.output
    assert png.exists() and "wet: final runout 0.500" in res.output
    assert len(png.with_suffix(".csv").read_text().splitlines()) == 5
    res = invoke("compare", str(tmp_path / "dry"), str(tmp_path / "cmp"), "--out", str(png))
    assert res.exit_code == 2 and "holds no finished run" in res.output


def test_resume_with_a_later_end_continues_a_finished_run_and_nothing_else(tmp_path):
    from cfdemrun.errors import SceneError
    from cfdemrun.families.granular.scene import build_scene, load_preset
    from cfdemrun.families.granular.stages import claim_directory as prepare_directory
    from cfdemrun.rundir import save_status
    from cfdemrun.scenefile import apply_sets

    def scene(*sets):
        return build_scene(apply_sets(load_preset("collapse_submerged"), list(sets)))

    cap = scene().rest.max_T
    out = tmp_path / "run"
    prepare_directory(scene(), out, force=False, resume=False)
    save_status(out, {"settle_done": True, "release_started": True, "release_done": True, "state": "done"})
    with pytest.raises(SceneError) as err:  # another physics is another run
        prepare_directory(scene("material.friction_wall=0.2", f"rest.max_T={cap + 10}"), out, force=False, resume=True)
    assert "differs in material.friction_wall (only a later end_T or rest.max_T" in err.value.problems[0]
    with pytest.raises(SceneError) as err:  # an earlier end is not a continuation
        prepare_directory(scene(f"rest.max_T={cap - 10}"), out, force=False, resume=True)
    assert f"T = {cap - 10:g}, is not later than the run's T = {cap:g}" in err.value.problems[0]
    # a run written before a field existed: its default now may not be the physics it ran with
    written = (out / "scene.yaml").read_text()
    (out / "scene.yaml").write_text(written.replace("  smoothing: explicit\n", ""))
    with pytest.raises(SceneError) as err:
        prepare_directory(scene(f"rest.max_T={cap + 10}"), out, force=False, resume=True)
    assert "differs in fluid.smoothing (" in err.value.problems[0]
    (out / "scene.yaml").write_text(written)
    status = prepare_directory(scene(f"rest.max_T={cap + 10}"), out, force=False, resume=True)
    assert status["release_done"] is False and status["settle_done"]
    assert status["extended"] == [{"from_T": cap, "to_T": cap + 10}]
    assert f"max_T: {cap + 10}" in (out / "scene.yaml").read_text()
    assert f"max_T: {cap}" in (out / f"scene.yaml.until_T{cap:g}").read_text()


@pytest.mark.parametrize("sets, field", [
    (["diameter=-1"], "diameter"), (["density=0"], "density"), (["dt_dem=0"], "dt_dem"),
    (["cell=-0.001"], "cell"), (["cell=1e-6"], "cell"), (["end_time=nan"], "end_time"),
    (["coupling_interval=0"], "coupling_interval"), (["smoothing_radius=1e-4"], "smoothing_radius"),
    (["restitution=1.5"], "restitution"), (["bogus=1"], "bogus"),
])
def test_bead_case_refuses_bad_values_before_launch_and_keeps_the_old_run(tmp_path, sets, field):
    out = tmp_path / "r"
    (out / "system").mkdir(parents=True)
    (out / "system" / "controlDict").write_text("a finished bead run")
    res = invoke("settle", "--out", str(out), "--force", *[a for s in sets for a in ("--set", s)])
    assert res.exit_code == 2, res.output
    lines = [l for l in res.output.splitlines() if l.startswith("error:")]
    assert len(lines) == 1 and field in lines[0], res.output
    assert (out / "system" / "controlDict").read_text() == "a finished bead run"


@pytest.mark.parametrize("sets, form", [([], "face"), (["face_drag=false"], "cell")])
def test_a_bead_scenes_plan_names_its_drag_form(sets, form):
    res = invoke("settle", "--dry-run", *[a for s in sets for a in ("--set", s)])
    assert res.exit_code == 0 and f"drag form {form}" in res.output, res.output


def test_doctor_names_the_dem_engine_in_use_and_why():
    from cfdemrun.engines import liggghts

    res = invoke("doctor")
    row = next(line for line in res.output.splitlines() if "DEM engine in use" in line)
    assert row.startswith("[ok]") and liggghts.choice()["why"] in row, res.output


def test_a_chosen_engine_build_that_is_gone_falls_back_to_debians(tmp_path, monkeypatch):
    from cfdemrun.engines import liggghts

    choice = tmp_path / "liggghts.json"
    choice.write_text(json.dumps({"engine": "native", "binary": str(tmp_path / "gone" / "liggghts"), "why": "faster"}))
    monkeypatch.setattr(liggghts, "CHOICE", choice)
    assert liggghts.choice()["engine"] == "debian" and "gone" in liggghts.choice()["why"]
    assert liggghts.command("-in", "in.x")[0] == "liggghts"
    monkeypatch.setenv("CFDEMRUN_LIGGGHTS", str(tmp_path / "mine"))
    assert liggghts.command("-in", "in.x") == [str(tmp_path / "mine"), "-in", "in.x", "-log", "none", "-nocite"]


def test_a_run_launches_the_dem_engine_in_use_and_names_it_when_it_is_missing(tmp_path):
    from tests.small_scenes import SMALL_COLLAPSE

    sets = [a for s in SMALL_COLLAPSE for a in ("--set", s)]
    res = invoke("collapse", *sets, "--out", str(tmp_path / "r"),
                 env={"CFDEMRUN_LIGGGHTS": str(tmp_path / "no-such-liggghts")})
    assert res.exit_code != 0 and "no-such-liggghts" in res.output, res.output


@pytest.mark.parametrize("regime", ["inertial", "viscous"])
def test_the_rest_line_says_how_fast_the_front_still_went_and_warns_where_the_check_lets_a_creep_pass(regime):
    from cfdemrun.cli.scenes import rest_line
    rest = {"at_rest": True, "time_of_rest_T": 0.0, "detected_T": 1.0, "front_creep_d_per_T": 0.28,
            "stopped_at_rest": False, "cap_reached": False}
    line = rest_line({"rest": rest, "end_T": 8.0, "regime": {"regime": regime}})
    assert line.startswith("at rest from T = 0.0, the front moving 0.28 d per T then")
    assert ("viscous regime" in line) == (regime == "viscous")
    moving = rest_line({"rest": rest | {"at_rest": False, "cap_reached": True}, "end_T": 30.0})
    assert moving == "not at rest at T = 30.0 (the cap rest.max_T)"


def test_a_slide_into_water_prints_the_impulse_product_laws_or_why_they_were_not_evaluated():
    # the shapes of families/granular/waves.impulse_product (the small slide into water at 50 mPa s,
    # Dec 25): the CLI read "impact" at the top of the record, and every slide that hit the water
    # ended in a KeyError after its run
    from cfdemrun.cli.scenes import wave_lines
    waves = {"froude_front": 0.93, "A_over_h0": 0.34, "headline_gauge_x_m": 0.101, "wave_kind": "solitary",
             "A_over_h0_piston_bore": 1.08, "arrival_speed_m_s": 0.481}
    hit = {"slide_at_impact": {"impact": True, "t_s": 0.077},
           "law": {"P": 0.8652, "crest": 0.3958, "location": 5.12, "wave_type": "cnoidal or solitary", "outside": []},
           "largest_gauge_crest": {"crest_over_h": 0.344, "at_x_over_h": 4.42, "over_law": 0.868}}
    lines = wave_lines(waves | {"impulse_product": hit})
    assert lines[1] == ("impulse product (Heller 2007): P 0.87, a_M/h 0.40 at x_M/h 5.1, cnoidal or solitary; "
                        "the largest crest beyond the grains 0.34 at x/h 4.4")
    missed = {"impact": None, "why": "the front never reached the water at x = 0.035 m"}
    assert wave_lines(waves | {"impulse_product": missed})[1] == ("impulse product: not evaluated, the front never "
                                                                 "reached the water at x = 0.035 m")
    assert len(wave_lines(waves)) == 1  # a collapse into water: no slide, no law


def test_a_run_whose_tank_lost_water_through_its_open_top_is_warned_of():
    # the small submerged slide at 50 mPa s in its 8 cm tank (Dec 25): -2.9e-4, where 11 cm kept 3e-14
    from cfdemrun.cli.scenes import fluid_lines
    run = {"regime": {"St": 0.09, "r": 1.58, "regime": "viscous"},
           "fluid": {"water_volume": {"relative_change": -2.8e-4, "max_relative_departure": 2.8e-4},
                     "mesh": {"grains_stayed_on_fine_cells": True}}}
    lost = fluid_lines(run)
    assert len(lost) == 2 and lost[1].startswith("warning: the tank's water changed by up to 2.8e-04")
    assert "fluid.tank_height" in lost[1]
    run["fluid"]["water_volume"] = {"relative_change": 5.1e-14, "max_relative_departure": 5.1e-14}
    assert len(fluid_lines(run)) == 1


def test_grains_that_lay_outside_the_fluid_mesh_are_counted_over_resumed_logs_and_warned_of(tmp_path):
    # the solver's line at an exchange (particleCloud.C); the small submerged slide on 2.5 mm cells printed
    # 31 to 58 at every exchange (Dec 25), on 1 mm cells none
    from cfdemrun.cli.scenes import fluid_lines
    from cfdemrun.families.granular.fluid_case import grains_outside

    line = "Coupling: {} particle(s) outside the CFD mesh feel no fluid force\n"
    (tmp_path / "log.release.until_2").write_text("Time = 0.1\n" + line.format(31) + line.format(58))
    (tmp_path / "log.release").write_text("Time = 0.2\n" + line.format(45))
    assert grains_outside(tmp_path) == {"exchanges": 3, "max": 58}
    (tmp_path / "none").mkdir()
    (tmp_path / "none" / "log.release").write_text("Time = 0.1\n")
    assert grains_outside(tmp_path / "none") == {"exchanges": 0, "max": 0}
    run = {"regime": {"St": 5.4, "r": 0.2, "regime": "inertial"},
           "fluid": {"water_volume": {"relative_change": 2e-14, "max_relative_departure": 2e-14},
                     "grains_outside_fluid": {"exchanges": 3, "max": 58, "of": 1062},
                     "mesh": {"grains_stayed_on_fine_cells": True}}}
    warned = fluid_lines(run)
    assert len(warned) == 2 and warned[1].startswith("warning: up to 58 of the 1062 grains lay in cells cut out")
    run["fluid"]["grains_outside_fluid"] = {"exchanges": 0, "max": 0, "of": 1062}
    assert len(fluid_lines(run)) == 1


def test_the_impulse_slide_is_the_into_water_slide_inside_the_laws_range_and_needs_into_water(tmp_path):
    res = invoke("slide", "--into-water", "--impulse", "--dry-run", "--out", str(tmp_path / "r"))
    assert res.exit_code == 0, res.output
    assert "plan of slide_impulse" in res.output and "25 mm deep" in res.output
    res = invoke("slide", "--impulse", "--dry-run", "--out", str(tmp_path / "r"))
    assert res.exit_code == 2 and "--impulse: " in res.output and not (tmp_path / "r").exists()
