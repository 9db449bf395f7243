"""The initial packing as a parameter (issue: loose and dense columns under water): a requested
solid fraction becomes the settling friction the calibration gives, the plan names it, a fraction
beyond the preparation's reach is refused, and the settled column's interior is measured."""
import json
import math

import numpy as np
import pytest

from cfdemrun.errors import SceneError
from cfdemrun.families.granular import case as render
from cfdemrun.families.granular import packing
from cfdemrun.families.granular import stages
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from small_scenes import needs_liggghts

SMALL_DRY = ["geometry.column_length=0.03", "geometry.column_height=0.015", "geometry.tank_length=0.09",
             "numerics.settle_time=0.12", "material.friction_wall=0.1", "material.rolling_friction=0.45",
             "end_T=0.1", "outputs.vtk=false", "outputs.plots=false", "outputs.profiles_T=[0]",
             "outputs.velocity_T=[]", "outputs.forces_T=[]"]


def collapse(*sets):
    return build_scene(apply_sets(load_preset("collapse"), list(sets)))


def test_a_requested_packing_settles_at_the_calibrated_friction_and_the_plan_names_it(tmp_path):
    for mu, phi in packing.CALIBRATION:
        assert packing.settle_friction(collapse(f"numerics.packing={phi}")) == pytest.approx(mu, abs=1e-9)
    scene = collapse("numerics.packing=0.6")
    plan = make_plan(scene, 1)
    assert 0.2 < plan.settle_friction < 0.3  # between the calibration's 0.6049 (0.2) and 0.5918 (0.3)
    assert dict(plan.rows())["packing"].startswith(f"settled at sliding friction {plan.settle_friction:.3f} for packing 0.6")
    settle = render.render_settle(scene, plan, tmp_path).read_text()
    assert "coefficientFriction peratomtypepair 3 " + " ".join([f"{plan.settle_friction:g}"] * 9) in settle
    assert dict(make_plan(collapse(), 1).rows())["packing"] == "settled at the material's frictions"


# 0.56: the loosest is 0.5604, so the range is printed to the digit that refuses it
@pytest.mark.parametrize("target", [0.55, 0.56, 0.66])
def test_a_packing_beyond_the_preparations_reach_is_refused_naming_the_range(target):
    with pytest.raises(SceneError) as err:
        make_plan(collapse(f"numerics.packing={target}"), 1)
    assert err.value.problems == [
        f"numerics.packing: {target:g} is beyond what settling reaches with these beads: {packing.LOOSEST:.4f} to "
        f"{packing.DENSEST:.4f} in the interior (sliding friction 1 to 0 while settling)"]


def test_the_interior_fraction_of_a_simple_cubic_lattice_is_pi_over_6():
    scene = collapse("geometry.column_length=0.02", "geometry.column_height=0.012")
    d, w = scene.material.diameter, scene.geometry.width
    xs, ys, zs = (np.arange(d / 2, top, d) for top in (0.02, w, 0.012))
    x, y, z = (a.ravel() for a in np.meshgrid(xs, ys + 0.3 * d, zs, indexing="ij"))  # shifted: wraps across y
    assert packing.interior_fraction(scene, x, y, z, 0.012) == pytest.approx(math.pi / 6, abs=0.003)


@needs_liggghts
@pytest.mark.engine
def test_a_column_settles_to_the_packing_it_was_asked_for(tmp_path):
    """The small column dry, as the calibration's (its rest on the presets' frictions), asked for a
    packing between two of the calibration's frictions: within 0.01."""
    target = 0.61
    scene = collapse(*SMALL_DRY, f"numerics.packing={target}")
    stages.run(scene, tmp_path / "run", progress=False)
    got = json.loads((tmp_path / "run" / "summary.json").read_text())["packing"]
    assert got["requested"] == target and "settled at sliding friction" in got["preparation"]
    assert got["interior"] == pytest.approx(target, abs=0.01)
