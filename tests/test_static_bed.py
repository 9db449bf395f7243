"""A packed column under still water that is never released stays at rest (real coupled runs of
the small column of cfdemrun.bench_static, T = 8): grains and pore water keep still, as dry."""
import pytest

from cfdemrun.families.granular import stages as api
from cfdemrun.studies.bench_static import FROM_T, MAX_MEAN_SPEED, MAX_P99_SPEED, MAX_WATER_SPEED_IN_BED, static_bed_scene, worst_from
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.granular.bed import bed_motion

from small_scenes import needs_liggghts

pytestmark = [needs_liggghts, pytest.mark.engine,
              pytest.mark.skipif(not solver_path().exists(), reason="cfdemSolverVOF not built (make setup)")]


@pytest.mark.parametrize("label,sets,nranks", [
    ("2.5 mm cells", [], 1),
    ("5 mm cells", ["fluid.cell=0.005"], 1),
    ("2 ranks", [], 2),
    ("closed box, no gate", ["geometry.tank_length=0.03"], 1),
])
def test_packed_bed_under_still_water_stays_at_rest(tmp_path, label, sets, nranks):
    result = api.run(static_bed_scene(*sets), tmp_path / "run", np=nranks, progress=False)
    motion = bed_motion(result.path)
    assert motion["T"].max() == pytest.approx(8, abs=0.01)
    assert len(motion) == 9  # a snapshot at every unit of T
    worst = worst_from(motion, FROM_T)
    assert worst["mean_speed_m_s"] <= MAX_MEAN_SPEED, (label, motion.to_string())
    assert worst["p99_speed_m_s"] <= MAX_P99_SPEED, (label, motion.to_string())
    assert worst["fluid_max_in_bed_m_s"] <= MAX_WATER_SPEED_IN_BED, (label, motion.to_string())
    assert result.summary["particles"]["conserved"]
    assert abs(result.summary["fluid"]["water_volume"]["relative_change"]) < 1e-9
    # held behind its gate the column keeps its shape
    assert result.summary["final_runout"] == pytest.approx(0, abs=0.02)
    assert result.summary["final_height_ratio"] == pytest.approx(1, abs=0.02)
