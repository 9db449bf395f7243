"""cfdemSolverVOF on scene 4 (one bead from air into water): real runs, serial and 2 ranks.

Shortened to 0.05 s of physical time (entry at ~15 ms, settled after ~40 ms) so the
suite stays around a minute on 2 cores; the box, mesh and bead are the thesis's.
"""
import math
import re
import shutil

import pytest

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.errors import RunError
from cfdemrun.families.bead import analytic, solve
from cfdemrun.families.bead.case import render_case
from cfdemrun.families.bead.plan import make_plan
from cfdemrun.families.bead.scene import SettleScene
from cfdemrun.families.bead.stages import run

pytestmark = [
    pytest.mark.skipif(not solver_path().exists(), reason="build/bin/cfdemSolverVOF missing (scripts/build_solver.sh)"),
    pytest.mark.skipif(shutil.which("mpirun") is None, reason="mpirun not installed"),
]

SHORT = SettleScene(end_time=0.05, write_interval=0.025)


def settle(out, nranks, scene):
    return run(scene, out, np=nranks, progress=False).summary


def render(scene, case_dir):
    """The case meshed and filled, ready for the solver."""
    plan = make_plan(scene, 1)
    render_case(scene, plan, case_dir)
    solve.mesh_and_fill(plan, case_dir)
    return case_dir


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return settle(tmp_path_factory.mktemp("settle1") / "run", 1, SHORT)


@pytest.fixture(scope="module")
def parallel(tmp_path_factory):
    return settle(tmp_path_factory.mktemp("settle2") / "run", 2, SHORT)


def test_reference_terminal_velocity_matches_refdata():
    # Di Felice (eps = 1) for the 0.2 mm bead in nominal water: 21.1 mm/s (shared/refdata)
    v = analytic.terminal_velocity("DiFelice", 2e-4, 2500, analytic.Fluid(1000, 1e-3))
    assert v == pytest.approx(0.0211259, rel=1e-4)


def test_serial_terminal_velocity_within_1_percent(serial):
    # -0.25 % with the drag at the faces; +1.8 % with the cell form, whose cell velocity drifts
    # from the flux around the bead
    assert abs(serial["terminal_velocity_rel_error"]) < 0.01, serial
    # it did fall through air first and entered the water near the free-fall time
    assert serial["entry_time_s"] == pytest.approx(serial["entry_time_analytic_s"], abs=2e-3)


@pytest.mark.cores(2)
def test_two_ranks_agree_with_serial(serial, parallel):
    v1 = serial["terminal_velocity_measured_m_s"]
    v2 = parallel["terminal_velocity_measured_m_s"]
    assert abs(v2 - v1) / v1 < 0.01
    assert abs(parallel["terminal_velocity_rel_error"]) < 0.03


def test_timing_breakdown_covers_every_phase(serial):
    t = serial["timing"]
    phases = ["DEM", "locate", "voidFraction", "forces", "exchange", "smoothing", "alpha", "U", "p", "wait"]
    assert all(f"{p}_s" in t for p in phases)
    assert sum(t[f"{p}_pct"] for p in phases) == pytest.approx(100, abs=0.5)
    assert t["total_s"] > 0


@pytest.mark.cores(2)
def test_each_phase_is_timed_on_every_rank(parallel):
    # the most and the mean over the ranks: apart, the master's shares would hide the others' work
    t = parallel["timing_over_ranks"]
    assert t["ranks"] == 2 and t["DEM"]["most_s"] >= t["DEM"]["mean_s"] > 0 and t["wait"]["most_s"] == 0


@pytest.mark.cores(2)
def test_every_rank_reports_its_peak_memory(serial, parallel):
    # A rank holds its own particles and its stencils' halo; the solver's last lines say
    # what that cost (the bead case: OpenFOAM, LIGGGHTS and one particle, ~100 MB a rank)
    for s in (serial, parallel):
        m = s["memory"]
        assert 20 < m["rss_mean_MB"] <= m["rss_max_MB"] < 2000, m


def _solver_failure(case_dir):
    with pytest.raises(RunError):
        solve.solve(make_plan(SHORT, 1), case_dir)
    return (case_dir / solve.SOLVER_LOG).read_text()


def test_refuses_cfd_step_and_coupling_time_that_are_not_whole_multiples(tmp_path):
    case = render(SettleScene(end_time=0.001), tmp_path)
    props = case / "constant" / "couplingProperties"
    props.write_text(re.sub(r"couplingInterval\s+\d+;", "couplingInterval 15;", props.read_text()))
    log = _solver_failure(case)
    assert "must be whole multiples of one another; their ratio is 1.5" in log


def test_refuses_to_leave_out_the_phase_solve_where_there_is_air(tmp_path):
    # freeSurface no keeps alpha1 at 1 and skips its transport: only for a column full of water
    case = render(SettleScene(end_time=0.001), tmp_path)
    solution = case / "system" / "fvSolution"
    solution.write_text(re.sub(r"freeSurface\s+yes;", "freeSurface no;", solution.read_text()))
    log = _solver_failure(case)
    assert "freeSurface no (fvSolution, PIMPLE) needs water everywhere" in log and "from 0 to 1" in log


def test_several_exchanges_per_cfd_step_keep_the_terminal_velocity(tmp_path, serial):
    # the same CFD step of 1e-4 s holding two exchanges of 5 DEM steps: the fluid's drag is their
    # mean, so the bead must settle as with one exchange of 10 steps
    case = SettleScene(end_time=0.05, write_interval=0.025, coupling_interval=5, exchanges_per_cfd_step=2)
    two = settle(tmp_path / "run", 1, case)
    log = (tmp_path / "run" / solve.SOLVER_LOG).read_text()
    assert "Coupling: 2 exchange(s) of 5e-05 s per 1 CFD step(s) of 0.0001 s" in log
    assert abs(two["terminal_velocity_rel_error"]) < 0.03, two
    v1 = serial["terminal_velocity_measured_m_s"]
    assert two["terminal_velocity_measured_m_s"] == pytest.approx(v1, rel=0.01)


def test_refuses_centre_model_for_a_bead_this_large(tmp_path):
    # d / dx = 0.8: the centre model would put the whole bead in one cell
    case = render(SettleScene(end_time=0.001, void_fraction_model="centre"), tmp_path)
    log = _solver_failure(case)
    assert "'centre' void fraction model is only valid up to" in log


def test_drag_law_is_selected_at_run_time(tmp_path, serial):
    # Schiller-Naumann settles 8 % faster than Di Felice: the dictionary switch must show
    sn = settle(tmp_path / "sn", 1, SettleScene(end_time=0.05, write_interval=0.025,
                                              drag_model="SchillerNaumann"))
    assert abs(sn["terminal_velocity_rel_error"]) < 0.03, sn
    assert sn["terminal_velocity_measured_m_s"] > 1.04 * serial["terminal_velocity_measured_m_s"]


def test_void_fraction_floor_reports_the_clipped_volume(tmp_path):
    # divided model: the bead fills ~27 % of its cell, so a 0.95 floor must clip
    case = render(SettleScene(end_time=0.0005, void_fraction_model="divided", void_fraction_min=0.95), tmp_path)
    solve.solve(make_plan(SHORT, 1), case)
    log = (case / solve.SOLVER_LOG).read_text()
    clipped = [float(m) for m in re.findall(r"void fraction floor 0\.95 clipped (\S+) m3", log)]
    bead = math.pi / 6 * (2e-4) ** 3
    assert clipped and 0 < clipped[-1] < bead


@pytest.mark.parametrize("key, bad, built", [
    ("dragModel", "Stokes", "3(DiFelice Gidaspow SchillerNaumann)"),
    ("voidFractionModel", "voronoi", "3(bigParticle centre divided)"),
])
def test_an_unknown_model_is_refused_with_the_models_built(tmp_path, key, bad, built):
    # the models are chosen by OpenFOAM's run-time selection: the error lists what is registered
    case = render(SettleScene(end_time=0.001), tmp_path)
    props = case / "constant" / "couplingProperties"
    props.write_text(re.sub(rf"^{key}\s+\w+;", f"{key} {bad};", props.read_text(), flags=re.M))
    log = _solver_failure(case)
    assert f"Unknown {key} type {bad}" in log and built in log
