"""Dam break (scene 3): scene validation, plan, rendering, post helpers, and a real interFoam run."""
import json
import math
import re
import shutil

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.io import foam as foamio
from cfdemrun.families.dambreak import reference
from cfdemrun.families.dambreak.plan import make_plan
from cfdemrun.families.dambreak.post import front_position
from cfdemrun.families.dambreak.case import render_case
from cfdemrun.families.dambreak.scene import build_scene
from cfdemrun.engines.watch import FoamLogWatch
from cfdemrun.errors import SceneError
from cfdemrun.physics import G

needs_openfoam = pytest.mark.skipif(shutil.which("interFoam") is None, reason="interFoam not installed (make setup)")


def problems(data, np=1):
    with pytest.raises(SceneError) as info:
        make_plan(build_scene(data), np)
    return info.value.problems


# ---------------------------------------------------------------- scene and plan
def test_defaults_are_lobovsky():
    s = build_scene({})
    t = s.tank
    assert (t.length, t.height, t.column_length, t.column_height, t.width) == (1.61, 0.6, 0.6, 0.3, 0.15)
    assert (s.fluids.water_density, s.fluids.water_nu, s.fluids.surface_tension) == (997.0, 8.9e-7, 0.072)
    assert (s.fluids.air_density, s.fluids.air_nu) == (1.0, 1.48e-5)
    assert s.sensors.pressure_heights == [0.003, 0.015, 0.03, 0.08]
    assert s.sensors.wave_probe_x == [0.3, 0.865, 1.114, 1.3625]
    assert t.dims == "2d" and s.mesh.cell == 0.01


@pytest.mark.parametrize("data, field", [
    ({"numerics": {"max_courant": 1.5}}, "numerics.max_courant"),
    ({"numerics": {"max_alpha_courant": 2}}, "numerics.max_alpha_courant"),
    ({"mesh": {"cell": 0.2}}, "mesh.cell"),
    ({"mesh": {"cell": -0.01}}, "mesh.cell"),
    ({"fluids": {"water_density": 0}}, "fluids.water_density"),
    ({"tank": {"dims": "4d"}}, "tank.dims"),
    ({"tank": {"colour": "red"}}, "tank.colour"),
])
def test_bad_values_name_the_field(data, field):
    (line,) = problems(data)
    assert line.startswith(field + ":"), line


def test_courant_above_one_is_refused_with_exit_code_2():
    result = CliRunner().invoke(main, ["dambreak", "--dry-run", "--set", "numerics.max_courant=1.2"])
    assert result.exit_code == 2
    assert "numerics.max_courant" in result.output and "less than or equal to 1" in result.output


def test_every_problem_at_once_and_cross_field_checks():
    lines = problems({"tank": {"column_length": 2.0, "column_height": 0.7}, "sensors": {"wave_probe_x": [1.7]}})
    fields = {line.split(":")[0] for line in lines}
    assert {"tank.column_length", "tank.column_height", "sensors.wave_probe_x"} <= fields
    lines = problems({"end_T": 3})  # default profiles 3.27, 4.93, 5.85 lie after the end
    assert len(lines) == 3 and all(line.startswith("outputs.profiles_T:") for line in lines)


def test_plan_mesh_steps_and_sampling():
    scene = build_scene({"mesh": {"cell": 0.01}})
    plan = make_plan(scene, 2)
    assert plan.engines == ["cfd"] and plan.solver == "interFoam"
    assert plan.x.cells == [60, 101] and plan.z.cells == [30, 30] and plan.y.cells == [1]
    assert plan.n_cells == 161 * 60
    assert plan.decomposition == {"method": "simple", "n": (2, 1, 1)}
    assert plan.time_unit == pytest.approx(math.sqrt(0.3 / G))
    assert plan.end_time == pytest.approx(7 * plan.time_unit)
    assert plan.max_courant <= 1 and plan.max_delta_t == pytest.approx(0.2 * 0.01 / (2 * math.sqrt(G * 0.3)), rel=0.01)
    assert plan.water_volume == pytest.approx(0.6 * 0.3 * plan.thickness)
    # pressure sensors half a cell inside the downstream wall, at the sensor heights
    assert [p[0] for p in plan.pressure_points] == pytest.approx([1.61 - 0.01 / 2] * 4, abs=1e-4)
    assert [p[2] for p in plan.pressure_points] == [0.003, 0.015, 0.03, 0.08]
    assert plan.profile_times == pytest.approx([T * plan.time_unit for T in (0.91, 2.13, 3.27, 4.93, 5.85)])
    three_d = make_plan(build_scene({"mesh": {"cell": 0.03}, "tank": {"dims": "3d"}}), 4)
    assert three_d.y.cells == [5] and three_d.thickness == pytest.approx(0.15)
    assert math.prod(three_d.decomposition["n"]) == 4


def test_rendered_case_has_probes_and_no_undefined_values(tmp_path):
    scene = build_scene({"mesh": {"cell": 0.03}})
    plan = make_plan(scene, 2)
    files = {p.relative_to(tmp_path).as_posix() for p in render_case(scene, plan, tmp_path)}
    assert {"system/controlDict", "system/blockMeshDict", "system/setFieldsDict", "system/decomposeParDict",
            "system/fvSchemes", "system/fvSolution", "constant/transportProperties", "constant/g",
            "0/U", "0/p_rgh", "0/alpha.water"} <= files
    control = (tmp_path / "system/controlDict").read_text()
    assert "maxCo           0.2;" in control and control.count("type            writeObjects;") == 5
    transport = (tmp_path / "constant/transportProperties").read_text()
    assert re.search(r"rho\s+997", transport) and re.search(r"sigma\s+0.072", transport)
    assert "empty" in (tmp_path / "0/U").read_text()
    assert "n (2 1 1)" in (tmp_path / "system/decomposeParDict").read_text()


# ---------------------------------------------------------------- post helpers
def test_front_position_interpolates_the_half_level():
    xc = np.arange(10) + 0.5
    alpha = np.array([1, 1, 1, 0.8, 0.2, 0, 0, 1, 1, 0.0])  # a detached blob at x = 7.5..8.5 is ignored
    assert front_position(alpha, xc, 10.0) == pytest.approx(3.5 + 0.3 / 0.6)
    assert front_position(np.ones(10), xc, 10.0) == 10.0
    assert front_position(np.zeros(10), xc, 10.0) == 0.0


def test_probe_reader_joins_restarts(tmp_path):
    for start, rows in (("0", [(0.1, 1.0), (0.2, 2.0), (0.3, 3.0)]), ("0.25", [(0.3, 30.0), (0.4, 40.0)])):
        d = tmp_path / "postProcessing" / "wallPressure" / start
        d.mkdir(parents=True)
        body = "".join(f"{t} {v}\n" for t, v in rows)
        (d / "p").write_text("# Probe 0 (1.6 0.005 0.003)\n#  Probe 0\n#  Time\n" + body)
    t, v, loc = foamio.read_probes(tmp_path, "wallPressure", "p")
    assert t.tolist() == [0.1, 0.2, 0.3, 0.4] and v[:, 0].tolist() == [1.0, 2.0, 30.0, 40.0]
    assert loc.tolist() == [[1.6, 0.005, 0.003]]


def test_solver_watch_stops_on_nan_and_fatal_errors():
    w = FoamLogWatch(1.0, "test", show_progress=False)
    assert w.check("Time = 0.25") is None and w.time == 0.25
    assert w.check("Courant Number mean: 0.1 max: 0.5") is None
    assert "NaN" in w.check("Courant Number mean: nan max: nan")
    assert "blow-up" in w.check("Courant Number mean: 3 max: 1e+12")
    assert "FOAM FATAL" in w.check("--> FOAM FATAL ERROR: cannot find file")
    assert w.check("DICPCG:  Solving for p_rgh, Initial residual = -nan, Final residual = -nan") is not None
    assert w.check("Reading field alpha.water") is None  # 'nan' inside words is not a NaN


SHARED_REFDATA = Path(__file__).resolve().parents[1].parent / "shared" / "refdata"


@pytest.mark.skipif(not SHARED_REFDATA.exists(), reason="shared/refdata not present beside the checkout")
def test_the_measurements_are_found_beside_the_checkout():
    # without them every comparison is skipped quietly: a moved module must not lose them
    assert reference.REFDATA.resolve() == SHARED_REFDATA.resolve()
    assert reference.measured_pressure() is not None


def test_rmse_and_onset_helpers():
    T = np.linspace(0, 4, 401)
    p = np.where(T > 2.4, 1.0, 0.0)
    assert reference.onset_T(T, p) == pytest.approx(2.41)
    assert reference.rmse(T, p, T, p + 0.1, (0, 4)) == pytest.approx(0.1)
    assert reference.rmse(T, p, T[:200], p[:200], (0, 4)) == pytest.approx(0.0)  # only where simulated


# ---------------------------------------------------------------- real OpenFOAM run
@pytest.fixture(scope="module")
def coarse_run(tmp_path_factory):
    """A 2D dam break on 2 cm cells to T = 3.2 on 2 ranks (impact on the downstream wall at T ~ 2.5).

    maxCo 0.5 instead of the default 0.2 keeps it near a minute; the checks below do not need
    the resolved impact peak."""
    from cfdemrun.families.dambreak.stages import run

    scene = build_scene({"name": "dambreak_smoke", "mesh": {"cell": 0.02}, "end_T": 3.2,
                         "numerics": {"max_courant": 0.5, "max_alpha_courant": 0.5},
                         "outputs": {"profiles_T": [0, 0.91, 2.13], "plots": True}})
    out = tmp_path_factory.mktemp("dambreak") / "run"
    return scene, make_plan(scene, 2), run(scene, out, np=2, progress=False)


@pytest.mark.engine
@needs_openfoam
@pytest.mark.cores(2)
def test_water_volume_is_conserved(coarse_run):
    scene, plan, result = coarse_run
    vol = result.tables["volume"]
    assert vol["volume"].iloc[0] == pytest.approx(plan.water_volume, rel=1e-6)
    assert np.abs(vol["rel_error"]).max() < 1e-6
    assert result.summary["volume"]["max_rel_error"] < 1e-6


@pytest.mark.engine
@needs_openfoam
@pytest.mark.cores(2)
def test_surge_front_advances_and_arrives_in_time(coarse_run):
    scene, plan, result = coarse_run
    front = result.tables["front"]
    arrival = result.summary["front"]["arrival_T"]
    before = front[front["T"] <= arrival]
    assert len(before) > 20
    assert np.all(np.diff(before["x_front"]) >= -0.5 * plan.x.sizes[-1])  # monotonic within half a cell
    assert before["x_front"].iloc[-1] > before["x_front"].iloc[0] + 0.5
    # Ritter's 2 sqrt(gH) front is an upper bound on the speed: arrival no earlier than T = 1.68
    assert result.summary["front"]["ritter_arrival_T"] < arrival < 3.0
    # and the front never runs ahead of Ritter's
    ritter = 0.6 + 2 * math.sqrt(G * 0.3) * before["t"]
    assert np.all(before["x_front"] <= ritter + plan.x.sizes[-1])


@pytest.mark.engine
@needs_openfoam
@pytest.mark.cores(2)
def test_impact_pressure_is_of_order_rho_g_H(coarse_run):
    scene, plan, result = coarse_run
    s1 = result.summary["pressure"]["S1"]
    assert 0.5 < s1["peak_pstar"] < 10
    assert 2.0 < s1["peak_T"] < 3.2
    p = result.tables["pressure"]
    assert np.abs(p.loc[p["T"] < 1.5, "pstar_S1"]).max() < 0.05  # dry wall before the surge arrives


@pytest.mark.engine
@needs_openfoam
@pytest.mark.cores(2)
def test_outputs_written(coarse_run):
    scene, plan, result = coarse_run
    for name in ("pressure", "water_levels", "front", "volume", "profiles"):
        assert (result.path / f"{name}.csv").exists() and (result.path / f"{name}.png").exists()
    summary = json.loads((result.path / "summary.json").read_text())
    assert summary["np"] == 2 and summary["wall_time_s"] > 0
    profiles = result.tables["profiles"]
    assert sorted(profiles["T"].unique()) == [0, 0.91, 2.13]
    initial = profiles[profiles["T"] == 0]
    assert initial["x"].max() == pytest.approx(0.6, abs=0.02) and initial["z"].max() == pytest.approx(0.3, abs=0.02)
    level = result.tables["water_levels"]
    assert level["hstar_H1"].iloc[0] == pytest.approx(1.0, abs=0.02)  # the reservoir probe starts at H
    if (reference.REFDATA / reference.PRESSURE).exists():
        assert summary["pressure"]["S1"]["rmse_pstar"] is not None


@pytest.mark.engine
@needs_openfoam
def test_cli_runs_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "cli"
    args = ["dambreak", "--cell", "0.04", "--out", str(out), "--set", "end_T=1", "--set", "outputs.profiles_T=[0]",
            "--set", "outputs.plots=false"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert "sensor 1 peak" in result.output
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 2 and "--force" in again.output


def test_mesh_study_reuses_finished_runs_and_tabulates(tmp_path):
    from cfdemrun.studies.bench import dambreak as bench

    cell = 0.015
    name = f"dambreak_2d_{cell * 1e3:g}mm"
    scene = build_scene({"name": name, "mesh": {"cell": cell}, "end_T": 7.0,
                         "outputs": {"profiles_T": [0, 0.91, 2.13, 3.27, 4.93, 5.85]}})
    case = tmp_path / name
    case.mkdir()
    (case / "scene.yaml").write_text(scene.to_yaml())
    sensor = {"peak_pstar": 2.7, "peak_T": 2.41, "peak_in_band": True, "peak_T_minus_measured_onset": -0.03,
              "rmse_pstar": 0.2}
    (case / "summary.json").write_text(json.dumps({
        "cell_m": cell, "dims": "2d", "cells": 4280, "np": 1, "wall_time_s": 60.0, "timings_s": {"interFoam": 58.0},
        "plan": {"max_courant": 0.2}, "pressure": {"S1": sensor, "S2": sensor | {"rmse_pstar": 0.1}},
        "water_levels": {"H1": {"rmse_hstar_mean": 0.03}}, "front": {"arrival_T": 2.4},
        "volume": {"max_rel_error": 1e-7}}))
    table = bench.mesh_study(tmp_path, cells=[cell], progress=False)
    assert table.loc[0, "peak_pstar_S1"] == 2.7 and table.loc[0, "rmse_pstar_mean"] == pytest.approx(0.15)
    assert (tmp_path / "dambreak_mesh_study.csv").exists() and (tmp_path / "dambreak_mesh_study.png").exists()


@pytest.mark.engine
@needs_openfoam
@pytest.mark.cores(2)
def test_fluid_only_scene_starts_no_dem(coarse_run):
    """Only OpenFOAM's tools ran: no LIGGGHTS input, log or dump in the case."""
    _, _, result = coarse_run
    names = {p.name for p in result.path.rglob("*")}
    assert "log.interFoam" in names or any(n.startswith("log.interFoam") for n in names)
    assert not any(n.startswith(("in.settle", "in.release", "log.settle", "log.release")) for n in names)
    assert not (result.path / "snapshots").exists() and not (result.path / "restart").exists()


def test_mesh_recommendation_is_the_cheapest_inside_the_band():
    import pandas as pd

    from cfdemrun.studies.bench.dambreak import recommend

    t = pd.DataFrame({"cell_m": [0.015, 0.01, 0.005], "wall_time_s": [60, 300, 3000],
                      "peak_in_band": [False, True, True], "peak_pstar_S1": [1.5, 2.6, 2.7]})
    assert recommend(t)["cell_m"] == 0.01
    assert recommend(t.assign(peak_in_band=False)) is None
