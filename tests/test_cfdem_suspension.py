"""cfdemSolverVOF, many particles (issue 4): 200 glass beads (d = 0.2 mm) inserted as a
suspension in a closed water column (2 x 2 mm, 3 mm of water under 1 mm of air) settle to
a bed. A real run of 0.3 s (~40 s on one core): the water volume sum(eps alpha1 V) must
hold to 1e-6, no particle may be lost, and the water above the settled bed must be back
at rest (below 1 % of the single-bead terminal velocity).
"""
import shutil

import numpy as np
import pytest

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.bead.report import read_water_volume
from cfdemrun.families.bead.scene import SuspensionScene
from cfdemrun.families.bead.stages import run as run_bead

pytestmark = [
    pytest.mark.skipif(not solver_path().exists(), reason="build/bin/cfdemSolverVOF missing (scripts/build_solver.sh)"),
    pytest.mark.skipif(shutil.which("mpirun") is None, reason="mpirun not installed"),
]

CASE = SuspensionScene(end_time=0.3, write_interval=0.1)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("suspension") / "run"
    return out, run_bead(CASE, out, np=1, progress=False).summary


def test_particle_count_is_constant(run):
    _, s = run
    assert s["particles_first"] == CASE.n_particles, s
    assert s["particles_min"] == s["particles_max"] == s["particles_last"] == CASE.n_particles


def test_water_volume_is_conserved(run):
    out, s = run
    vol = read_water_volume(out)
    assert len(vol) > CASE.end_time / CASE.dt_cfd      # a value after every alpha solve
    assert abs(s["water_volume_rel_change"]) <= 1e-6, s
    assert s["water_volume_max_rel_dev"] <= 1e-6, s
    # The void fraction at t = 0 already holds the beads: water = column - beads
    assert s["water_volume_start_m3"] == pytest.approx(s["water_volume_nominal_m3"], rel=1e-9)


def test_suspension_settled_to_a_bed(run):
    _, s = run
    assert s["particle_z_mean_start_m"] > 1.5e-3
    # 200 beads on 2 x 2 mm make about two layers
    assert s["bed_top_m"] < 0.8e-3, s
    # The bed as a whole at rest: its mean height still (a settling suspension sinks at
    # ~0.5 v_t). A lone bead may still slide over the top layer: where, is chaotic (round-off
    # in the sums sends it elsewhere); in 16 runs, 7 insertion seeds, it was at most 0.18 v_t
    # at 0.3 s, and the mean height moved by at most 2.4e-4 v_t over the last 0.02 s.
    v_t = s["terminal_velocity_m_s"]
    assert abs(s["particle_z_mean_rate_end_m_s"]) < 1e-3 * v_t, s
    assert s["particle_speed_max_end_m_s"] < 0.25 * v_t, s


def test_fluid_at_rest_over_the_settled_bed(run):
    _, s = run
    assert s["fluid_time_s"] == pytest.approx(CASE.end_time)
    assert s["fluid_cells_above_bed"] > 100
    # Measured 0.36 % of v_t (75 um/s) at 0.3 s; with nOuterCorrectors 1 the alpha1
    # drift in the water (1e-3) drives a slowly decaying current of ~4 % instead
    assert s["fluid_max_U_above_bed_over_v_t"] < 0.01, s


def test_timing_breakdown(run):
    _, s = run
    t = s["timing"]
    phases = ["DEM", "locate", "voidFraction", "forces", "exchange", "smoothing", "alpha", "U", "p"]
    assert sum(t[f"{p}_pct"] for p in phases) == pytest.approx(100, abs=0.5)
    assert t["time"] == pytest.approx(CASE.end_time)
    assert np.isfinite(t["total_s"]) and t["total_s"] > 0
