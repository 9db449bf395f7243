"""A packed column under still water that is never released stays at rest (real coupled runs of
the small column of cfdemrun.studies.bench.static_bed, T = 8): grains and pore water keep still, as dry."""
import pandas as pd
import pytest

from cfdemrun.families.granular import stages as api
from cfdemrun.studies.bench.static_bed import FROM_T, MAX_MEAN_SPEED, MAX_P99_SPEED, MAX_WATER_SPEED_IN_BED, static_bed_scene, worst_from
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.granular.bed import bed_motion

from small_scenes import needs_liggghts

pytestmark = [needs_liggghts, pytest.mark.engine,
              pytest.mark.skipif(not solver_path().exists(), reason="cfdemSolverVOF not built (make setup)")]


# The presets' mesh, serial and on 2 ranks; the 5 mm cells and the closed box are `validate --full`'s
# (case static_bed), to keep the suite within its time.
# The last unit of T's largest excess pore pressure allowed [Pa]. On 2 ranks the column packs so
# that the cell form's velocity carries a net flow through the closed bed (docs/physics.md, how
# still the cell form holds a bed): its pore pressure grows to 4.5 Pa by T = 8, the Darcy pressure
# of that flow (2.7e-4 m/s over the bed's height: mu u h0 / k ~ 7 Pa). The closed box is still
# settling at T = 2 (8.4 Pa), hydrostatic to 0.003 Pa at T = 8. Serially the bed settled in epsd (the
# presets' rolling resistance since Dec 24) holds a steady 0.22-0.36 Pa from T = 2 to 8, 0.16 % of
# its buoyant weight (220 Pa); in cdt it stayed under 0.1 Pa.
@pytest.mark.parametrize("label,sets,nranks,pore_pa", [
    ("2.5 mm cells", [], 1, 0.5),
    pytest.param("2 ranks", [], 2, 10.0, marks=pytest.mark.cores(2)),
])
def test_packed_bed_under_still_water_stays_at_rest(tmp_path, label, sets, nranks, pore_pa):
    result = api.run(static_bed_scene(*sets), tmp_path / "run", np=nranks, progress=False)
    motion = bed_motion(result.path)
    assert motion["T"].max() == pytest.approx(8, abs=0.01)
    assert len(motion) == 9  # a snapshot at every unit of T
    worst = worst_from(motion, FROM_T)
    assert worst["mean_speed_m_s"] <= MAX_MEAN_SPEED, (label, motion.to_string())
    assert worst["p99_speed_m_s"] <= MAX_P99_SPEED, (label, motion.to_string())
    assert worst["fluid_max_in_bed_m_s"] <= MAX_WATER_SPEED_IN_BED, (label, motion.to_string())
    # and its pore water is hydrostatic: no excess pressure under or inside the column
    pore = pd.read_csv(result.path / "pore_pressure.csv")
    last = pore[pore["T"] >= 7].drop(columns=["t", "T"])
    assert len(last.columns) == 4 and last.abs().to_numpy().max() < pore_pa, (label, last.abs().max())
    assert result.summary["particles"]["conserved"]
    assert abs(result.summary["fluid"]["water_volume"]["relative_change"]) < 1e-9
    # held behind its gate the column keeps its shape
    assert result.summary["final_runout"] == pytest.approx(0, abs=0.02)
    assert result.summary["final_height_ratio"] == pytest.approx(1, abs=0.02)
