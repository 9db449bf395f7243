"""Real coupled runs (LIGGGHTS + cfdemSolverVOF) of the small submerged collapse, checked
against conservation, the dry collapse with the same beads, and serial vs parallel."""
import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.families.granular import stages as api
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from small_scenes import (SMALL_COLLAPSE, SMALL_SUBMERGED_COLLAPSE, SMALL_SUBMERGED_SLIDE, engines_under,
                          needs_liggghts, start_interruptible, wait_until)

pytestmark = [needs_liggghts, pytest.mark.engine,
              pytest.mark.skipif(not solver_path().exists(), reason="cfdemSolverVOF not built (make setup)")]


def submerged(*sets):
    return build_scene(apply_sets(load_preset("collapse_submerged"), SMALL_SUBMERGED_COLLAPSE + list(sets)))


# The small submerged collapse, serially and on 2 ranks, and the same column dry: each a module's fixture
# made by the first test that asks for it (make test's workers: a test on one rank holds one core).
@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return tmp_path_factory.mktemp("submerged")


@pytest.fixture(scope="module")
def serial(base):
    return api.run(submerged(), base / "np1", np=1, progress=False)


@pytest.fixture(scope="module")
def parallel(base):
    return api.run(submerged(), base / "np2", np=2, progress=False)


@pytest.fixture(scope="module")
def dry(base):
    # Same beads, same friction, dry: the reference the submerged run must be slower than
    scene = build_scene(apply_sets(load_preset("collapse_submerged"), SMALL_COLLAPSE + ["end_T=8"]) | {"fluid": None})
    return api.run(scene, base / "dry", np=2, progress=False)


def test_smoothed_void_fraction_holds_the_grains_volume(serial):
    """The void fraction after the smoothing still accounts for every grain's volume."""
    from cfdemrun.io.foam import read_internal_scalar, time_dirs
    from cfdemrun.physics import sphere_volume
    from cfdemrun.engines.openfoam import cell_centres

    res = serial
    scene = res.path / "scene.yaml"
    assert "averaging_length: 4.5" in scene.read_text()
    case = res.path / "cfd"
    n = len(cell_centres(case))
    cell_volume = 0.0025 * 0.0025 * 0.0024
    times = sorted(t for t in time_dirs(case, "voidfraction") if t > 0)
    grains = res.summary["particles"]["final"] * sphere_volume(8e-4)
    for t in (times[0], times[-1]):
        eps = read_internal_scalar(time_dirs(case, "voidfraction")[t] / "voidfraction", n)
        # to round-off: the smoothing's solve stops at 1e-6, its last step keeps the integral
        assert ((1 - eps) * cell_volume).sum() == pytest.approx(grains, rel=1e-9), t
        assert eps.min() > 0.3  # smoothed: no cell near the floor of 0.2


def test_the_smoothing_is_timed_as_its_own_phase_and_takes_the_steps_its_length_needs(serial):
    """Four fields a CFD step (eps, Ksl, the two solved components of Ksl Us) and one for the
    grains' void fraction at the start, each by the explicit steps its length needs on the cells:
    the fewest n that keep a cell's share to its neighbours, 4 L^2 / (n dx^2) on a 2-D mesh, within
    0.8 (fieldSmoother::MAX_STEP_SHARE)."""
    import json
    import math
    import re

    res = serial
    timing = res.summary["fluid"]["solver_timing"]
    assert timing["smoothing_s"] > 0 and timing["smoothing_pct"] < 50
    log = (res.path / "log.release").read_text()
    steps = len(re.findall(r"^Time = ", log, re.M))
    # reported at each write time: the last is the whole run's
    reports = re.findall(r"^Coupling: smoothing: (\d+) fields, explicit, (\d+) steps each$", log, re.M)
    assert reports, "no smoothing report in the log"
    fields, each = reports[-1]
    assert int(fields) == 4 * steps + 1
    L = json.loads((res.path / "plan.json").read_text())["fluid"]["averaging"]["smoothing_length_m"]
    dx = submerged().fluid.cell
    assert int(each) == math.ceil(4 * L**2 / dx**2 / 0.8) == 5


def test_a_grains_stencil_is_kept_while_its_points_keep_their_cells(serial):
    """Most grains of a packed column barely move in a step, those at the floor and the slab's sides
    too, whose sub-volume points lie outside the mesh: 40 stencils are kept for each rebuilt (a
    margin of 0 outside the mesh once rebuilt one in three on the default submerged collapse)."""
    import re

    log = (serial.path / "log.release").read_text()
    kept, rebuilt = map(int, re.findall(r"^Coupling: stencils kept (\d+), rebuilt (\d+)$", log, re.M)[-1])
    assert kept > 10 * rebuilt > 0


@pytest.mark.cores(2)
def test_no_particle_lost_and_water_volume_conserved(serial, parallel):
    for key, res in (("serial", serial), ("parallel", parallel)):
        s = res.summary
        assert s["particles"]["conserved"] and s["particles"]["initial"] > 1000, key
        volume = s["fluid"]["water_volume"]
        assert abs(volume["relative_change"]) < 1e-6, (key, volume)
        assert volume["max_relative_departure"] < 1e-6, (key, volume)


@pytest.mark.cores(2)
def test_serial_and_two_ranks_agree(serial, parallel):
    # The DEM is chaotic: grains take other paths on other decompositions, so the runout
    # distance L (front from the back wall) is compared, within 5 %, and the whole runout curve
    # within 10 % of its final value (RMS). Round-off alone spreads a pair that far: nine pairs of
    # this column to T = 8 (three seeds, the last pressure solve to 1e-8, 1e-7 and 1e-6, which moved
    # neither measure beyond the seeds' spread; bench pressure_tolerance, Dec 25) differed in L by
    # 0.2-3.2 % (mean 1.2 %) and in their curves by 1.4-6.9 % (mean 3.6 %). The bounds of 3 and 5 %
    # set in cdt would have failed one and two of those nine. One grain is 1.4 % of L here.
    a, b = serial.runout, parallel.runout
    assert b["front_x"].iloc[-1] == pytest.approx(a["front_x"].iloc[-1], rel=0.05)
    b_on_a = np.interp(a["T"], b["T"], b["runout"])
    assert np.sqrt(np.mean((b_on_a - a["runout"]) ** 2)) < 0.10 * a["runout"].iloc[-1]


@pytest.mark.cores(2)
def test_submerged_collapse_is_slower_and_shorter_than_dry(parallel, dry):
    wet = parallel

    def peak_front_speed(result):
        """Largest runout gained per unit of T, over windows of one T."""
        r = result.runout
        gain = np.interp(r["T"] + 1.0, r["T"], r["runout"]) - r["runout"]
        return float(gain[r["T"] <= r["T"].max() - 1].max())

    # the water holds the grains back: the front moves at most half as fast, and stops shorter
    assert peak_front_speed(wet) < 0.5 * peak_front_speed(dry)
    assert wet.summary["final_runout"] < 0.75 * dry.summary["final_runout"]
    # a small loosely packed column (solid fraction 0.56) slumps more under water than dry;
    # the preset column keeps h0 (see the closing notes of issue 5)
    assert wet.summary["final_height_ratio"] > 0.93  # the top stays: h0 within 5 %, one grain is 5 % here


@pytest.mark.cores(2)
def test_regime_numbers_and_fluid_outputs(parallel):
    res = parallel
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
    assert {"DEM_s", "p_s", "U_s", "alpha_s", "total_s"} <= set(timing)
    assert json.loads((out / "plan.json").read_text())["fluid"]["gate"] is not None


@pytest.mark.cores(2)
def test_pore_pressure_under_and_inside_the_column_is_written_with_its_extremes(serial, parallel):
    for key, res in (("serial", serial), ("parallel", parallel)):
        table = pd.read_csv(res.path / "pore_pressure.csv")
        names = ["floor_0.25l0", "floor_0.5l0", "floor_0.75l0", "inside_0.5l0_0.5h0"]
        assert list(table.columns) == ["t", "T", *names], key
        summary = res.summary["pore_pressure"]
        scale = summary["buoyant_weight_Pa"]  # (2500 - 1000) x 9.81 x 0.015 m
        assert scale == pytest.approx(220.7, rel=1e-3)
        # sampled every 0.01 T (at most every CFD step) to the end of the run
        assert table["T"].iloc[-1] == pytest.approx(res.summary["end_T"], abs=0.02)
        assert len(table) > 0.8 * res.summary["end_T"] / 0.0103
        # the water starts at rest: hydrostatic within a few Pa at the first step, as the gate starts to rise.
        # On 2 ranks the column settled in epsd starts at 12 Pa (5.5 %; under 5 % in cdt and serially): it
        # is still moving a little when the release starts (heap_at_rest: 4e-4 m/s over the first 0.2 s
        # after settling, 7 times cdt's)
        assert table[names].iloc[0].abs().max() < 0.08 * scale, (key, table.iloc[0])
        for name in names:
            probe = summary["probes"][name]
            assert probe["extreme_sign"] == ("positive" if probe["extreme_Pa"] > 0 else "negative")
            assert probe["min_Pa"] <= probe["mean_Pa"] <= probe["max_Pa"]
            assert abs(probe["extreme_Pa"]) == max(abs(probe["min_Pa"]), abs(probe["max_Pa"]))
            assert 0 <= probe["extreme_T"] <= res.summary["end_T"] + 0.02
            # the pore pressure of a collapsing column stays a fraction of its buoyant weight
            assert abs(probe["mean_Pa"]) < 0.1 * scale and abs(probe["extreme_Pa"]) < scale, (key, name, probe)


def test_a_dense_column_in_a_viscous_liquid_feels_a_negative_pore_pressure_not_noise(tmp_path):
    """20 mPa s (the viscous regime, St 0.27), packed dense, a CFD step of 5e-5 s, to T = 1: the floor
    under the column reads the negative excess pore pressure of a dense column that dilates as it
    starts (Rondon et al. 2011), and its scatter stays a fraction of the buoyant weight. With the
    void fraction filter at two pore water times (0.16 ms, one contact's length) the same probes
    scattered by 900-2800 Pa (docs/physics.md, the viscous regime)."""
    scene = submerged("end_T=1", "numerics.settle_friction=null", "numerics.packing=0.63",
                      "fluid.water_viscosity=0.02", "fluid.coupling_interval=5", "outputs.profiles_T=[0]",
                      "outputs.velocity_T=[]", "outputs.forces_T=[]", "outputs.vtk=false", "outputs.plots=false")
    res = api.run(scene, tmp_path / "run", np=1, progress=False)
    table = pd.read_csv(res.path / "pore_pressure.csv")
    floor = table[[c for c in table.columns if c.startswith("floor")]]
    scale = res.summary["pore_pressure"]["buoyant_weight_Pa"]
    # measured: means -33 to -58 Pa, scatter 60-73 Pa; with the filter of two pore times (0.12 ms here)
    # means -390 to -480 Pa, scatter 1600-2700 Pa
    assert floor.std().max() < 0.5 * scale, floor.describe()
    assert floor.mean().mean() < -0.05 * scale, floor.describe()


def test_a_killed_coupled_run_leaves_no_engine_and_resumes_from_its_last_restart(tmp_path, serial):
    """SIGKILL of cfdemrun's whole process group: the solver (in a session of its own) is told its
    parent died and ends; --resume goes on from the newest restart to the uninterrupted run's
    result, to the bit (a restart holds the fluid force of the steps after it)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "r"
    cmd = [sys.executable, "-m", "cfdemrun.cli", "collapse", "--submerged", "--out", str(out), "--np", "1",
           *sum((["--set", s] for s in SMALL_SUBMERGED_COLLAPSE), [])]
    proc = start_interruptible(cmd)
    log = out / "cfd" / "log.liggghts"
    deadline = time.time() + 600
    while time.time() < deadline and proc.poll() is None:
        if log.exists() and log.read_text(errors="replace").count("restart written at step") >= 2:
            break
        time.sleep(0.5)
    assert proc.poll() is None, "the run ended before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    wait_until(lambda: engines_under(tmp_path) == [], 10, "the engines' end after SIGKILL")
    res = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["particles"]["conserved"]
    assert abs(summary["fluid"]["water_volume"]["relative_change"]) < 1e-6
    assert list(out.glob("log.release.until_*")), "the release was resumed, not restarted"
    assert "# resumed from" in (out / "cfd" / "in.liggghts").read_text()
    # runout continues where it stopped, as the whole run's did
    pd.testing.assert_frame_equal(pd.read_csv(out / "runout.csv"), pd.read_csv(serial.path / "runout.csv"))


@pytest.mark.cores(2)
def test_submerged_slide_with_k_epsilon_writes_its_end_off_the_write_interval(tmp_path):
    # T = 2.5 with fluid fields every unit of T: the end is written all the same, with the DEM's
    scene = build_scene(apply_sets(load_preset("slide_submerged"),
                                   SMALL_SUBMERGED_SLIDE + ["end_T=2.5", "outputs.profiles_T=[1,2]",
                                                            "fluid.turbulence=kEpsilon"]))
    res = api.run(scene, tmp_path / "slide", np=2, progress=False)
    from cfdemrun.io.foam import time_dirs
    from cfdemrun.families.granular.plan import make_plan

    plan = make_plan(scene, 2)
    last = max(time_dirs(res.path / "cfd", "alpha.water"))
    assert last == pytest.approx(plan.stages[1].steps * plan.timestep, rel=1e-6)
    s = res.summary
    assert s["particles"]["conserved"]
    assert abs(s["fluid"]["water_volume"]["relative_change"]) < 1e-6
    assert s["fluid"]["models"]["turbulence"] == "kEpsilon"
    log = (res.path / "log.release").read_text()
    assert "Selecting RAS turbulence model kEpsilon" in log
    # the mass has left the gate and moves down the incline, under water
    assert s["final_runout"] > 0.2
    # cells under the incline were removed: fewer than the 120 x 32 box
    assert s["fluid"]["cells"] < 120 * 32
    # and on 2.5 mm cells the staircase leaves the lowest grains in cut-out cells, which the summary counts
    # (docs/physics.md, the slide's error budget)
    outside = s["fluid"]["grains_outside_fluid"]
    assert 0 < outside["max"] < 0.1 * outside["of"] and outside["exchanges"] > 0


@pytest.mark.cores(2)
def test_diverging_coupled_run_is_stopped_within_one_coupling_interval(tmp_path, monkeypatch):
    """A real blow-up: the packed bed coupled every 40 DEM steps without smoothing and without
    the void fraction filter, in the cell form, which the stress map saw diverge at T ~ 1 and the
    preflight (bed coupling number) refuses; the check is lifted here. (The face form ran the same
    settings stable to T = 3.)"""
    from cfdemrun.families.granular import fluid_plan
    from cfdemrun.errors import RunError
    from cfdemrun.families.granular.plan import make_plan
    from cfdemrun.engines.process import parse_thermo

    monkeypatch.setattr(fluid_plan, "MAX_BED_COUPLING", 1.0)
    scene = submerged("fluid.coupling_interval=40", "fluid.averaging_length=0", "fluid.void_fraction_relaxation_time=0",
                      "fluid.face_drag=false", "end_T=3", "outputs.profiles_T=[0,2]")
    out = tmp_path / "run"
    with pytest.raises(RunError) as info:
        api.run(scene, out, np=1, progress=False)
    msg, case = str(info.value), out / "cfd"
    assert "kinetic energy" in msg and str(case / "log.liggghts") in msg and str(out / "log.release") in msg
    limit = api._max_kinetic_energy(scene, make_plan(scene, 1))
    thermo = [t for t in map(parse_thermo, (case / "log.liggghts").read_text().splitlines()) if t]
    first_bad = next(t.step for t in thermo if not t.kinetic_energy <= limit)
    # caught at the first coupling step over the limit (LIGGGHTS flushes each thermo line) ...
    assert f"at step {first_bad} exceeds" in msg, (msg, first_bad)
    # ... and stopped within the log reader's poll (0.2 s): a few CFD steps of this small case
    cfd_steps = (out / "log.release").read_text().count("\nTime = ")
    assert cfd_steps <= first_bad // 40 + 10, (cfd_steps, first_bad)
    assert json.loads((out / "status.json").read_text())["state"] != "done"



@pytest.mark.cores(2)
def test_particles_open_in_pyvista_as_a_time_series_beside_the_fluid(parallel, tmp_path):
    """particles.pvd lists every snapshot with its time (seconds after the gate opens, as the
    fluid case's), the grains carry radius, velocity, force and type, and `cfdemrun picture`
    draws them over the water."""
    pv = pytest.importorskip("pyvista")
    res = parallel
    plan = json.loads((res.path / "plan.json").read_text())
    reader = pv.get_reader(res.path / "particles.pvd")
    snapshots = sorted((res.path / "vtk").glob("particles_T*.vtp"))
    assert len(reader.time_values) == len(snapshots) >= 4
    expected = sorted(float(p.stem.split("_T")[1]) * plan["time_unit"] for p in snapshots)
    assert reader.time_values == pytest.approx(expected, abs=0.006 * plan["time_unit"])
    reader.set_active_time_value(reader.time_values[-1])
    grains = reader.read()[0]
    assert {"radius", "velocity", "force", "type"} <= set(grains.point_data)
    assert grains.n_points == res.summary["particles"]["final"]
    # the total force on a grain: at the end most of them lie still, their contacts, weight and
    # the fluid in balance, so the median is well below one grain's weight
    weight = 2500 * np.pi / 6 * (2 * np.median(grains["radius"])) ** 3 * 9.81
    assert np.isfinite(grains["force"]).all() and np.median(np.linalg.norm(grains["force"], axis=1)) < weight
    png = tmp_path / "picture.png"
    res_cli = CliRunner().invoke(main, ["picture", str(res.path), "--T", "2", "--out", str(png)])
    assert res_cli.exit_code == 0, res_cli.output
    assert png.stat().st_size > 10_000
