"""A small real slide into water inside the impulse product laws' range (the bench impulse_slides' second
slide, its gauges cut to x/h 3 and 6 and its run to T = 12): the slide's state where its centroid reaches
the still-water level, and the largest crest and height of the gauges the grains never reach against the
laws."""
import pytest

from cfdemrun.families.granular import stages as api
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.studies.bench.impulse_slides import BAND, point
from cfdemrun.studies.sweep import set_dotted

from small_scenes import needs_liggghts

# the still-water line at x = 0.045 m; gauges 3 and 6 depths beyond it, the end wall 0.2 m from the back
SHORT = {"fluid.gauges_x": [0.09, 0.135], "geometry.tank_length": 0.2, "end_T": 12.0,
         "outputs.vtk": False, "outputs.plots": False, "outputs.profiles_T": []}


@pytest.fixture(scope="module")
def slide(tmp_path_factory):
    needs_liggghts()
    scene = build_scene(set_dotted(load_preset("slide_impulse"), point(0.02, 0.06, 0.015, 0.0008, 0.0025) | SHORT))
    return api.run(scene, tmp_path_factory.mktemp("slide_into_water"), np=1, force=True, progress=False).summary


def test_the_slide_enters_as_its_centroid_reaches_the_still_water_level_after_its_front(slide):
    ip = slide["waves"]["impulse_product"]
    state, h = ip["slide_at_impact"], slide["waves"]["water_depth_m"]
    assert state["centroid_z_m"] <= h < ip["slide_at_impact"]["front_arrival"]["centroid_z_m"]
    assert state["front_arrival"]["t_s"] < state["t_s"]
    assert ip["law"]["outside"] == [] and 0.8 < ip["law"]["P"] < 1.3  # the bench's 1.05 on the full tank


def test_its_largest_crest_beyond_the_grains_lies_within_the_band_of_heller_and_hager(slide):
    waves = slide["waves"]
    crest = waves["impulse_product"]["largest_gauge_crest"]
    near, far = waves["gauges"]
    assert near["grains_reached"] and not far["grains_reached"]  # the grains run past x/h 3, not to 6
    assert crest["x_m"] == far["x_m"]
    assert abs(crest["over_law"] - 1) <= BAND  # 1.15 here, 1.10 at x/h 6 on the bench's tank (docs/physics.md)
    assert crest["height_over_h"] > crest["crest_over_h"] > 0.3
    assert slide["fluid"]["water_volume"]["max_relative_departure"] < 1e-9
    assert slide["particles"]["final"] == slide["particles"]["initial"]
