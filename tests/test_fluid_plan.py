"""Submerged scenes' plans: mesh, coupling, gate, regime numbers and the up-front refusals."""
import math
from pathlib import Path

import pandas as pd
import pytest

from cfdemrun.errors import SceneError
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets
from cfdemrun.studies.validate.impulse_wave import SMALL_INTO_WATER

REFDATA = Path(__file__).resolve().parents[1].parent / "shared" / "refdata"


def submerged(kind="collapse", *sets):
    return build_scene(apply_sets(load_preset(f"{kind}_submerged"), list(sets)))


def refused(*sets, kind="collapse") -> list[str]:
    with pytest.raises(SceneError) as err:
        make_plan(submerged(kind, *sets), 2)
    return err.value.problems


def test_submerged_collapse_runs_both_engines_on_the_thesis_mesh():
    plan = make_plan(submerged(), 2)
    assert plan.engines == ["dem", "cfd"]
    f = plan.fluid
    assert f.cells == (117, 1, 40)  # 2.5 mm cells: cell / particle = 3.125
    assert f.models["void_fraction"] == "divided" and f.models["turbulence"] == "laminar"
    # 'auto': 4 exchanges of 10 DEM steps per CFD step, the fluid's Courant number 0.16 at the gate speed
    assert (f.coupling_interval, f.exchanges_per_cfd_step) == (10, 4)
    assert f.exchange_dt == pytest.approx(10 * plan.timestep) and f.dt == pytest.approx(4 * f.exchange_dt)
    assert f.courant == pytest.approx(0.161, abs=1e-3)
    assert f.gate == pytest.approx({"x": 0.0975, "z_bottom": 1e-6, "z_top": 0.1, "velocity": 1.0,
                                    "gone_after_s": 0.075 - 1e-6})


def test_dry_scenes_plan_no_cfd():
    plan = make_plan(build_scene(load_preset("collapse")), 2)
    assert plan.engines == ["dem"] and plan.fluid is None


def test_coupled_events_fall_on_cfd_steps_and_restarts_on_cfd_writes():
    plan = make_plan(submerged(), 2)
    k = plan.fluid.coupling_interval * plan.fluid.exchanges_per_cfd_step  # DEM steps per CFD step
    assert plan.stages[1].steps % k == 0
    assert all(ev.step % k == 0 for ev in plan.events)
    restarts = [ev.step for ev in plan.events if "restart" in ev.actions]
    # OpenFOAM writes (writeControl runTime) at the first step n with (n + 1/2) dt >= j interval
    dt, interval = plan.fluid.dt, plan.fluid.write_interval
    writes = [k * math.ceil(j * interval / dt - 0.5) for j in range(1, 100) if j * interval < plan.release_time - 1e-9]
    assert restarts == writes + [plan.stages[1].steps]
    assert any("gate_stop" in ev.actions for ev in plan.events)


def test_coupled_snapshots_at_whole_T_come_with_the_restarts():
    """Unit-T snapshots taken where the restarts are, before the DEM's set-up after the restart
    (a set-up kicks a bed at rest)."""
    plan = make_plan(submerged("collapse", "outputs.velocity_T=[1,2,3,4,5,6,7,8]"), 1)
    restarts = [ev for ev in plan.events if "restart" in ev.actions and ev.time <= 8.01 * plan.time_unit]
    assert len(restarts) == 8
    for ev in restarts:
        assert "snapshot" in ev.actions, ev


@pytest.mark.skipif(not (REFDATA / "granular_fluid_regime_numbers.csv").exists(), reason="shared/refdata not present")
@pytest.mark.parametrize("kind,case", [("collapse", "submerged column collapse"), ("slide", "submerged slide 45deg")])
def test_regime_numbers_match_the_reference_table(kind, case):
    ref = pd.read_csv(REFDATA / "granular_fluid_regime_numbers.csv", comment="#").set_index("case").loc[case]
    regime = make_plan(submerged(kind), 1).fluid.regime
    # the table uses water at 20 C (998.2 kg/m3, 1.002 mPa s); the presets use 1000 and 1.0
    assert regime["St"] == pytest.approx(ref["St"], rel=0.01)
    assert regime["r"] == pytest.approx(ref["r"], rel=0.01)
    assert regime["regime"] == ref["regime"] == "inertial"


def test_slide_mesh_and_gate_on_the_incline():
    plan = make_plan(submerged("slide"), 2)
    assert plan.fluid.cells == (280, 1, 120)
    assert plan.fluid.gate["z_bottom"] == pytest.approx(0.14, abs=1e-5)
    assert plan.fluid.incline == {"top": pytest.approx(0.2), "toe": 0.2}


def test_cells_smaller_than_grains_are_refused():
    line = refused("fluid.cell=0.0005", "fluid.coupling_interval=1")[0]
    assert line.startswith("fluid.cell:") and "cell >= 0.0008 m" in line
    # 'centre' in a moving bed: d / cell 0.16 ran stable in the stress map, 0.32 diverged
    make_plan(submerged("collapse", "fluid.void_fraction_model=centre", "fluid.cell=0.005",
                        "geometry.tank_length=0.295", "geometry.column_length=0.095"), 1)
    lines = refused("fluid.void_fraction_model=centre")
    assert lines == ["fluid.cell: 0.0025 m is too small for particles of 0.0008 m with the 'centre' void fraction "
                     "model (diameter / cell 0.32 must be <= 0.2; cell >= 0.004 m)"]


def test_bed_coupling_number_is_checked_with_the_filter_off_and_void_fraction_floor_always():
    from cfdemrun.families.granular.fluid_plan import MAX_BED_COUPLING, bed_coupling_number

    scene = submerged("collapse")
    plan = make_plan(scene, 1)
    # 150 (0.6)^2 / 0.4^3 x 1e-3 Pa s / 2500 kg/m3 x dt / (2.5 mm)^2
    assert bed_coupling_number(scene, plan.fluid.dt) == pytest.approx(843.75 * 4e-7 * plan.fluid.dt / 2.5e-3**2)
    # with the void fraction filter the preset's 4 exchanges per CFD step (0.022) run: the stress map
    # found no bed coupling divergence with it up to 0.06
    assert bed_coupling_number(scene, plan.fluid.dt) > 2 * MAX_BED_COUPLING
    off = "fluid.void_fraction_relaxation_time=0"
    (line,) = refused("fluid.coupling_interval=20", "fluid.exchanges_per_cfd_step=1", off)  # 0.011
    assert line.startswith("fluid.coupling_interval: the bed coupling number 0.0109") and "<= 14" in line
    (line,) = refused("fluid.exchanges_per_cfd_step=4", off)
    assert line.startswith("fluid.exchanges_per_cfd_step: the bed coupling number 0.0218") and "<= 1," in line
    # 'auto' without the filter stays within the limit: one exchange per CFD step
    assert make_plan(submerged("collapse", off), 1).fluid.exchanges_per_cfd_step == 1
    (line,) = refused("fluid.water_viscosity=0.01", off)
    assert "bed coupling number" in line
    (line,) = refused("fluid.void_fraction_min=0.4")
    assert line == ("fluid.void_fraction_min: 0.4 clips every cell of a settled bed (void fraction down to 0.36); "
                    "allowed (0, 0.36]")


def test_a_viscous_liquid_is_refused_the_cfd_steps_whose_pore_pressure_diverged_and_warned_near_them():
    from cfdemrun.families.granular.fluid_plan import (AUTO_PORE_PRESSURE_COUPLING, CONTACT_TIMES_PER_FILTER,
                                                       contact_time, pore_pressure_coupling_number,
                                                       void_fraction_relaxation_time)

    water, viscous = submerged(), submerged("collapse", "fluid.water_viscosity=0.02")
    # the filter: two pore water times in water, ten contact times in a viscous liquid
    assert void_fraction_relaxation_time(water) > CONTACT_TIMES_PER_FILTER * contact_time(water)
    assert void_fraction_relaxation_time(viscous) == pytest.approx(CONTACT_TIMES_PER_FILTER * contact_time(viscous))
    # not a function of the cell
    fine = submerged("collapse", "fluid.water_viscosity=0.02", "fluid.cell=0.00125")
    assert pore_pressure_coupling_number(fine, 5e-5) == pytest.approx(pore_pressure_coupling_number(viscous, 5e-5))
    # water: the preset's 4 exchanges per CFD step stay within 'auto's limit, with no warning
    plan = make_plan(water, 2)
    assert plan.fluid.exchanges_per_cfd_step == 4 and not any("pore pressure" in w for w in plan.warnings)
    assert pore_pressure_coupling_number(water, plan.fluid.dt) < AUTO_PORE_PRESSURE_COUPLING
    # 10 mPa s at the presets' exchange of 10 DEM steps: one exchange per CFD step is still above 'auto's
    # limit: a warning, not a refusal, naming the remedy
    plan = make_plan(submerged("collapse", "fluid.water_viscosity=0.01", "fluid.coupling_interval=10"), 2)
    assert plan.fluid.exchanges_per_cfd_step == 1
    (line,) = [w for w in plan.warnings if w.startswith("fluid.coupling_interval: the pore pressure coupling number")]
    assert "number 0.05 " in line and line.endswith("fluid.coupling_interval=auto and fluid.exchanges_per_cfd_step=auto "
                                                    "keep within it")
    # ... and its rest check stops a creeping column: the plan says so, unless the end is a time
    assert any(w.startswith("end_T: 'auto' in the viscous regime (St 0.54)") for w in plan.warnings)
    assert not any(w.startswith("end_T") for w in make_plan(submerged("collapse", "fluid.water_viscosity=0.01",
                                                                       "end_T=20"), 2).warnings)
    assert not any(w.startswith("end_T") for w in make_plan(water, 2).warnings)
    # 50 mPa s at an exchange of 10 DEM steps runs (P 0.22 on the small column), two exchanges not
    ten = "fluid.coupling_interval=10"
    assert "0.25" in make_plan(submerged("collapse", "fluid.water_viscosity=0.05", ten), 2).warnings[-1]
    (line,) = refused("fluid.water_viscosity=0.05", "fluid.exchanges_per_cfd_step=2", ten)
    assert line.startswith("fluid.exchanges_per_cfd_step: the pore pressure coupling number 0.946") and "<= 1 " in line
    (line,) = refused("fluid.water_viscosity=0.01", "fluid.exchanges_per_cfd_step=4", ten)
    assert line.startswith("fluid.exchanges_per_cfd_step: the pore pressure coupling number 0.689") and "<= 3 " in line


def test_auto_coupling_interval_keeps_a_viscous_liquids_cfd_step_within_the_pore_pressure_limit():
    from cfdemrun.families.granular.fluid_plan import (AUTO_COUPLING_INTERVAL, AUTO_PORE_PRESSURE_COUPLING,
                                                       pore_pressure_coupling_number)

    # water: the presets' 10 DEM steps, as before 'auto' (the error budget's)
    for kind in ("collapse", "slide"):
        assert make_plan(submerged(kind), 1).fluid.coupling_interval == AUTO_COUPLING_INTERVAL
    # viscous: the longest exchange whose CFD step keeps P within 0.03, and no warning
    for mu, steps in ((0.01, 7), (0.02, 5), (0.05, 3)):
        scene = submerged("collapse", f"fluid.water_viscosity={mu}")
        plan = make_plan(scene, 1)
        f = plan.fluid
        assert (f.coupling_interval, f.exchanges_per_cfd_step) == (steps, 1)
        assert pore_pressure_coupling_number(scene, f.dt) <= AUTO_PORE_PRESSURE_COUPLING
        assert pore_pressure_coupling_number(scene, f.dt * (steps + 1) / steps) > AUTO_PORE_PRESSURE_COUPLING
        assert not any("pore pressure" in w for w in plan.warnings)
        assert f"one every {steps} DEM steps (auto: fewer than 10 in a {mu:g} Pa s liquid, its pore pressure coupling " \
               "number within 0.03" in dict(plan.rows())["CFD step"]
    # with a fixed number of exchanges per CFD step, 'auto' shortens the exchange under it
    fixed = make_plan(submerged("collapse", "fluid.water_viscosity=0.01", "fluid.exchanges_per_cfd_step=2"), 1).fluid
    assert fixed.coupling_interval == 3
    # a liquid so viscous that one DEM step per CFD step is above the limit: the DEM step is the limit, said so
    plan = make_plan(submerged("collapse", "fluid.water_viscosity=0.7", "end_T=20"), 1)
    assert plan.fluid.coupling_interval == 1
    assert any(w.endswith("the DEM step is the limit") for w in plan.warnings)
    # refused as before: neither a number outside [1, 100000] nor another word
    for bad in ("0", "2.5", "fast"):
        assert any(p.startswith("fluid.coupling_interval:") and "'auto' or a whole number in [1, 100000]" in p
                   for p in _build_problems(f"fluid.coupling_interval={bad}"))


def _build_problems(*sets) -> list[str]:
    with pytest.raises(SceneError) as err:
        submerged("collapse", *sets)
    return err.value.problems


def test_auto_exchanges_per_cfd_step_follow_the_fluids_limits():
    from cfdemrun.families.granular.fluid_plan import AUTO_COURANT, AUTO_MAX_EXCHANGES

    slide = make_plan(submerged("slide"), 1).fluid
    assert slide.exchanges_per_cfd_step == 2 and slide.courant <= AUTO_COURANT  # sqrt(2 g h) = 1.98 m/s
    assert make_plan(submerged("collapse", "fluid.max_courant=0.1"), 1).fluid.exchanges_per_cfd_step == 2
    assert make_plan(submerged("collapse", "fluid.coupling_interval=5"), 1).fluid.exchanges_per_cfd_step == \
        AUTO_MAX_EXCHANGES
    fixed = make_plan(submerged("collapse", "fluid.exchanges_per_cfd_step=3"), 1).fluid
    assert fixed.exchanges_per_cfd_step == 3 and fixed.dt == pytest.approx(3 * fixed.exchange_dt)


@pytest.mark.parametrize("value", ["0", "101", "2.5", "true", "many"])
def test_bad_exchanges_per_cfd_step_is_one_line_naming_the_field(value):
    with pytest.raises(SceneError) as err:
        submerged("collapse", f"fluid.exchanges_per_cfd_step={value}")
    (line,) = err.value.problems
    assert line.startswith("fluid.exchanges_per_cfd_step:") and "'auto' or a whole number in [1, 100]" in line


def test_courant_and_tank_multiples_are_refused():
    lines = refused("fluid.coupling_interval=200")
    assert any(p.startswith("fluid.coupling_interval:") and "Courant number" in p for p in lines)
    assert refused("geometry.tank_length=0.291") == [
        "geometry.tank_length: 0.291 m must be a whole number of fluid.cell = 0.0025 m (e.g. 0.29 or 0.2925)"]


def test_water_and_tank_height_are_checked():
    assert refused("fluid.water_depth=0.2")[0].startswith("fluid.water_depth:")
    assert refused("fluid.tank_height=0.05", "fluid.water_depth=0.04")[0].startswith("fluid.tank_height:")
    warn = make_plan(submerged("collapse", "fluid.water_depth=0.04"), 1).warnings
    assert any(w.startswith("fluid.water_depth:") for w in warn)


def test_cfd_cells_follow_the_dem_slabs_so_each_rank_couples_its_own_grains():
    import numpy as np

    from cfdemrun.families.granular.coupled import slab_ranks

    scene = submerged()
    plan = make_plan(scene, 2)
    release = plan.stages[1]
    cut = (release.box.lo[0] + release.box.hi[0]) / 2   # LIGGGHTS' uniform x slabs
    x = (np.arange(plan.fluid.cells[0]) + 0.5) * scene.fluid.cell
    centres = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    ranks = slab_ranks(plan, centres)
    assert list(ranks) == [int(c >= cut) for c in x]
    assert 0 < ranks.sum() < len(x)
    # serial, or a DEM grid that no cell reaches: the template's simple decomposition
    assert slab_ranks(make_plan(scene, 1), centres) is None
    assert slab_ranks(plan, centres[x < cut]) is None


def test_the_far_cells_even_out_the_fluid_and_the_grains_keep_their_rank():
    """The collapse into water's two DEM slabs meet in the column: its second held 8,784 of the
    9,264 cells (13,920 of 14,400 before the far cells grew). The tank's far end goes to the first
    rank, whole layers, until each holds half; the cells the grains reach (to 0.18 m) keep their
    slab."""
    import numpy as np

    from cfdemrun.families.granular.coupled import even_out_far_cells, slab_ranks

    from cfdemrun.families.granular.fluid_plan import x_faces

    scene = build_scene(load_preset("collapse_into_water"))
    plan = make_plan(scene, 2)
    nx, _, nz = plan.fluid.cells
    h = scene.fluid.cell
    faces = x_faces(plan.fluid.x_blocks)
    x, z = np.meshgrid((faces[1:] + faces[:-1]) / 2, (np.arange(nz) + 0.5) * h, indexing="ij")
    centres = np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])
    slabs = slab_ranks(plan, centres)
    ranks = even_out_far_cells(slabs, centres, 0)
    assert list(np.bincount(slabs)) == [480, 8784]
    assert list(np.bincount(ranks)) == [4608, 4656]
    moved = ranks != slabs
    assert centres[moved, 0].min() == pytest.approx(0.26875) and np.all(ranks[centres[:, 0] > 0.268] == 0)
    assert np.all(ranks[centres[:, 0] < 0.2] == slabs[centres[:, 0] < 0.2])
    # slabs already even (four along z, as a tall box might be cut): nothing moves
    even = np.minimum((centres[:, 2] / (nz * h / 4)).astype(int), 3)
    assert np.array_equal(even_out_far_cells(even, centres, 2), even)


def test_submerged_presets_use_the_face_form_and_name_it():
    for kind in ("collapse", "slide"):
        plan = make_plan(submerged(kind), 2)
        assert plan.fluid.models["drag_form"] == "face"
        assert "drag form face" in dict(plan.rows())["models"]
    assert make_plan(submerged("collapse", "fluid.face_drag=false"), 2).fluid.models["drag_form"] == "cell"


def test_averaging_length_is_kept_when_the_mesh_is_refined():
    # 4.5 d on 2.5 mm cells: the 'divided' spread sqrt(cell^2 / 12 + r^2 / 5) = 0.74 mm, the rest smoothing
    coarse = make_plan(submerged(), 2).fluid.averaging
    assert coarse["length_m"] == pytest.approx(4.5 * 8e-4)
    assert coarse["model_spread_m"] == pytest.approx(math.sqrt(0.0025**2 / 12 + 0.0004**2 / 5))
    assert coarse["smoothing_length_m"] == pytest.approx(2.49e-3, abs=1e-5)
    fine = make_plan(submerged("collapse", "fluid.cell=0.00125", "fluid.exchanges_per_cfd_step=1"), 2).fluid.averaging
    assert fine["length_m"] == coarse["length_m"]
    # the finer cells spread less, so the smoothing takes over what they no longer do
    assert fine["smoothing_length_m"] > coarse["smoothing_length_m"]
    for a in (coarse, fine):
        assert 2 * a["smoothing_length_m"] ** 2 + a["model_spread_m"] ** 2 == pytest.approx(a["length_m"] ** 2)
    off = make_plan(submerged("collapse", "fluid.averaging_length=0"), 2).fluid.averaging
    assert off["smoothing_length_m"] == 0 and off["bed_kept_at_half_height"] == 1


def test_smoothing_kernel_variance_on_the_mesh_is_two_L_squared():
    """The averaging length adds 2 L^2 for the solver's smoothing: the discrete (1 - L^2 laplacian) on a
    row of cells spreads a unit source with exactly that second moment (and keeps its integral)."""
    import numpy as np

    n, dx, L = 401, 1.0, 3.7
    lap = (np.diag(np.full(n - 1, 1.0), -1) + np.diag(np.full(n - 1, 1.0), 1) - 2 * np.eye(n)) / dx**2
    lap[0, 0] = lap[-1, -1] = -1 / dx**2  # zero gradient at both ends, as the solver's walls
    source = np.zeros(n)
    source[n // 2] = 1.0
    smoothed = np.linalg.solve(np.eye(n) - L**2 * lap, source)
    x = (np.arange(n) - n // 2) * dx
    assert smoothed.sum() == pytest.approx(1.0, rel=1e-12)
    assert (smoothed * x**2).sum() == pytest.approx(2 * L**2, rel=1e-9)


def test_explicit_smoothing_steps_spread_a_source_by_two_L_squared_and_keep_it_positive():
    """The solver's explicit smoothing (fieldSmoother): n steps f <- f + (1/n) L^2 laplacian f, n the
    fewest that keep each step's share to the neighbours (1/n) 2 L^2 / dx^2 per axis within 0.8. The
    same second moment as the implicit solve, the integral kept, no negative weight, and a
    checkerboard damped at least as much."""
    import numpy as np

    n, dx = 401, 1.0
    lap = (np.diag(np.full(n - 1, 1.0), -1) + np.diag(np.full(n - 1, 1.0), 1) - 2 * np.eye(n)) / dx**2
    lap[0, 0] = lap[-1, -1] = -1 / dx**2
    x = (np.arange(n) - n // 2) * dx
    for L in (0.5, 0.99, 2.2):
        steps = math.ceil(2 * L**2 / dx**2 / 0.8)
        step = np.eye(n) + L**2 / steps * lap
        f = np.zeros(n)
        f[n // 2] = 1.0
        board = (-1.0) ** np.arange(n)
        for _ in range(steps):
            f, board = step @ f, step @ board
        assert f.sum() == pytest.approx(1.0, rel=1e-12)
        assert (f * x**2).sum() == pytest.approx(2 * L**2, rel=1e-9)
        assert f.min() >= 0
        implicit = np.linalg.solve(np.eye(n) - L**2 * lap, (-1.0) ** np.arange(n))
        assert abs(board[n // 2]) <= abs(implicit[n // 2])


def test_averaging_length_outside_what_the_mesh_and_the_mass_allow_is_refused():
    narrow = refused("fluid.averaging_length=0.6")
    assert len(narrow) == 1 and narrow[0].startswith("fluid.averaging_length: 0.6 d is below the spread")
    assert ">= 0.93 d" in narrow[0]
    # finer cells spread less (0.50 d at 1.25 mm): the same 0.6 d is then allowed
    make_plan(submerged("collapse", "fluid.averaging_length=0.6", "fluid.cell=0.00125",
                        "fluid.exchanges_per_cfd_step=1"), 2)
    # the small column (15 mm high): 7 d smears the bed over its own height
    small = ["geometry.column_length=0.03", "geometry.column_height=0.015", "geometry.tank_length=0.09",
             "fluid.tank_height=0.04", "fluid.water_depth=0.025"]
    wide = refused(*small, "fluid.averaging_length=7")
    assert len(wide) == 1 and "half way up, the bed keeps 91.2 %" in wide[0] and "allowed <= 5.77 d" in wide[0]
    make_plan(submerged("collapse", *small, "fluid.averaging_length=5.75"), 2)
    # the implicit kernel (an exponential of the same variance) puts less of the bed beyond h / 2
    wide = refused(*small, "fluid.averaging_length=7", "fluid.smoothing=implicit")
    assert len(wide) == 1 and "half way up, the bed keeps 92.4 %" in wide[0] and "allowed <= 5.81 d" in wide[0]
    make_plan(submerged("collapse", *small, "fluid.averaging_length=5.8", "fluid.smoothing=implicit"), 2)


def test_the_removed_smoothing_length_names_its_replacement():
    from cfdemrun.errors import SceneError as Refused

    with pytest.raises(Refused) as err:
        submerged("collapse", "fluid.smoothing_length=0.0025")
    assert err.value.problems == ["fluid.smoothing_length: replaced by fluid.averaging_length, in grain diameters "
                                  "(4.5 is the former one-cell smoothing of 2.5 mm cells, 0 no smoothing)"]


def test_a_collapse_into_water_grows_its_cells_only_beyond_the_grains_reach_and_the_gauges():
    import numpy as np

    from cfdemrun.families.granular.fluid_plan import (FINE_BEYOND_GAUGE_DEPTHS, MAX_CELL_GROWTH, grains_reach,
                                                       x_faces)

    scene = build_scene(load_preset("collapse_into_water"))
    f = make_plan(scene, 2).fluid
    faces = x_faces(f.x_blocks)
    sizes = np.diff(faces)
    fine = f.x_blocks[0][1]
    assert faces[0] == 0 and faces[-1] == pytest.approx(scene.geometry.tank_length, abs=1e-12)
    assert len(sizes) == f.cells[0] == 193 and f.cells[0] * f.cells[2] == 9264  # 14,400 at 2.5 mm throughout
    assert np.allclose(sizes[faces[:-1] < fine - 1e-9], scene.fluid.cell)
    assert fine >= grains_reach(scene) > 0.15  # the column's furthest grain stops at 0.17-0.18 m
    assert fine >= max(scene.fluid.gauges_x) + FINE_BEYOND_GAUGE_DEPTHS * scene.fluid.water_depth
    assert np.all(sizes[1:] / sizes[:-1] <= MAX_CELL_GROWTH + 1e-9)
    assert sizes.max() <= scene.fluid.far_cell + 1e-12
    assert all(gauge["x_cell"] < fine for gauge in f.gauges)
    # the small column's tank has no room beyond its gauges for the growth to 1 cm: one block
    small = build_scene(apply_sets(load_preset("collapse_into_water"), SMALL_INTO_WATER + ["fluid.far_cell=0.01"]))
    assert make_plan(small, 1).fluid.x_blocks == [(0.0, 0.3, 120, 1.0)]


@pytest.mark.parametrize("sets, words", [
    (["fluid.far_cell=0.02"], "fluid.far_cell: 0.02 m must lie in [fluid.cell, 4 fluid.cell] = [0.0025, 0.01] m"),
    (["fluid.far_cell=0.001"], "fluid.far_cell: 0.001 m must lie in"),
])
def test_far_cells_outside_the_measured_range_are_refused_in_one_line(sets, words):
    with pytest.raises(SceneError) as err:
        make_plan(build_scene(apply_sets(load_preset("collapse_into_water"), sets)), 1)
    assert len(err.value.problems) == 1 and err.value.problems[0].startswith(words)


def test_a_slide_is_refused_far_cells_for_want_of_a_reach_law():
    assert refused("fluid.far_cell=0.005", kind="slide") == [
        "fluid.far_cell: growing far cells are planned for a collapse only (no law here bounds a slide's reach); "
        "unset it"]


def test_darcy_drainage_speed_is_the_flux_the_grains_buoyant_weight_drives_through_the_bed():
    # 0.8 mm glass at 0.6 in 20 mPa s: k = d^2 0.4^3 / (180 0.6^2) = 6.3e-10 m2, the weight of the
    # grains in a unit of bed 0.6 x 1500 x 9.81 N/m3: 0.28 mm/s; ten times slower in a liquid ten times
    # as viscous
    from cfdemrun import physics

    k = 0.0008**2 * 0.4**3 / (180 * 0.6**2)
    u = physics.darcy_drainage_speed(0.0008, 0.6, 2500.0, 1000.0, 0.02)
    assert u == pytest.approx(k * 0.6 * 1500 * 9.81 / 0.02, rel=1e-12) == pytest.approx(2.79e-4, rel=1e-2)
    assert physics.darcy_drainage_speed(0.0008, 0.6, 2500.0, 1000.0, 0.2) == pytest.approx(u / 10)


@pytest.mark.parametrize("sets, lines, named", [
    ([], ["solver          GAMG;", "smoother        DIC;", "tolerance       1e-08;"], "pressure GAMG to 1e-08"),
    (["fluid.pressure_solver=PCG", "fluid.pressure_tolerance=1e-6"],
     ["solver          PCG;", "preconditioner  DIC;", "tolerance       1e-06;"], "pressure PCG to 1e-06"),
])
def test_the_pressure_is_solved_as_the_scene_asks(tmp_path, sets, lines, named):
    from cfdemrun.families.granular.coupled import render_case

    scene = submerged("collapse", *sets)
    plan = make_plan(scene, 2)
    solution = (render_case(scene, plan, tmp_path) / "system" / "fvSolution").read_text()
    p_rgh = solution.split("p_rgh")[1].split("}")[0]
    assert all(line in p_rgh for line in lines), p_rgh
    assert named in dict(plan.rows())["models"]  # --dry-run
    assert "p_rghFinal\n    {\n        $p_rgh;\n        relTol          0;" in solution  # the last solve to the tolerance
