"""cfdemSolverVOF, water pushed up through a bed of beads (Gidaspow drag: Ergun in the packed bed).
A 3 x 3 mm column (15 diameters, cells of 1.25 d; the validation's fluidisation case is a
bed 26 d high on cells of 3.75 d): ~1,200 beads of
0.2 mm settle onto a grid, then the water enters through the floor at 0.4 mm/s (packed, half of
u_mf) and at 5 mm/s (fluidised), ~2 min on one core.
"""
import shutil

import pytest

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.bead.scene import FluidisedBedScene
from cfdemrun.families.bead.stages import run as run_bead
from cfdemrun.studies.validate import ergun

pytestmark = [
    pytest.mark.skipif(not solver_path().exists(), reason="build/bin/cfdemSolverVOF missing (scripts/build_solver.sh)"),
    pytest.mark.skipif(shutil.which("mpirun") is None, reason="mpirun not installed"),
]

# The bed is only ~5 diameters high on cells of 1.25 d: a kernel wider than a diameter or two spreads
# its solid into the grid region and the clear water (fluidised pressure drop / weight at 5 mm/s with
# Di Felice: 0.939, 0.960, 0.986, 1.009 for radii 0.75, 0.5, 0.4, 0.3 mm), so 0.3 mm, 1.2 cells.
# Fluidised on cells this small the face form opens channels a cell wide (0.95 of the weight when
# held 0.2 s); they grow from about 0.1 s into the step, and the steps here are 0.08 s. The 2 %
# check is the validation's tall bed on cells of 3.75 d.
CASE = FluidisedBedScene(box=(3e-3, 3e-3, 6e-3), cell=0.25e-3, water_depth=6e-3, n_particles=1300,
                         drag_model="Gidaspow", fill_z=(1.25e-3, 3.25e-3), settle_time=0.4,
                         probe_z=(0.125e-3, 4.625e-3), smoothing_radius=0.3e-3,
                         velocities=(4e-4, 5e-3), step_time=0.08, end_time=0.56)


@pytest.fixture(scope="module")
def steps(tmp_path_factory):
    s = run_bead(CASE, tmp_path_factory.mktemp("fluidise") / "run", np=1, progress=False).summary
    return {round(row["u_m_s"], 6): row for row in s["steps"]}, s["bed_buoyant_weight_Pa"]


def test_a_packed_bed_resists_the_flow_as_ergun_says(steps):
    rows, _ = steps
    packed = rows[4e-4]
    expected = ergun(4e-4, packed["bed_void_fraction"], packed["bed_height_m"], CASE.diameter, CASE.water)
    # The drag at the faces (face_drag, the default); the cell form gave 0.83
    assert 0.9 * expected < packed["dp_Pa"] < 1.1 * expected


def test_a_packed_bed_resists_the_flow_as_its_own_void_fraction_field_does(steps):
    # The face form cell for cell: the Darcy flow through the bed's own void fraction field (its
    # looser layer along the walls included), the water's inertia and wall shear left out (darcy.py).
    # Before the faces kept their own flux's inertia the 22 d column read 1.012-1.026 of it
    rows, _ = steps
    packed = rows[4e-4]
    assert packed["dp_Pa"] == pytest.approx(packed["darcy_dp_Pa"], rel=0.02)


def test_the_beads_feel_the_force_the_fluid_loses(steps):
    # Momentum: the fluid's force on the beads (less their buoyancy) is the pressure drop times
    # the area, packed and fluidised (a face form whose drag and velocity disagreed gave 0.83)
    rows, _ = steps
    for row in rows.values():
        assert row["fluid_force_Pa"] == pytest.approx(row["dp_Pa"], rel=0.05), row


def test_a_fluidised_bed_is_carried_by_the_pressure_drop(steps):
    rows, weight = steps
    assert rows[5e-3]["dp_Pa"] == pytest.approx(weight, rel=0.05)
