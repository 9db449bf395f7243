"""Scene validation: every problem is one line naming the dotted field and the allowed range."""
import pytest

from cfdemrun.errors import SceneError
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.pipeline import load_scene_file
from cfdemrun.scenefile import apply_sets, changed_fields, coerce_numbers


def problems(*sets, preset="collapse"):
    with pytest.raises(SceneError) as info:
        scene = build_scene(apply_sets(load_preset(preset), list(sets)))
        make_plan(scene, 1)
    return info.value.problems


def test_presets_are_valid_and_match_the_thesis():
    c = build_scene(load_preset("collapse"))
    assert (c.geometry.column_length, c.geometry.column_height) == (0.0975, 0.049)
    assert (c.material.friction_particle, c.material.friction_wall, c.material.friction_gate) == (0.4, 0.4, 0.6)
    assert c.material.diameter == 8e-4 and c.material.density == 2500 and c.gate.speed == 1.0
    s = build_scene(load_preset("slide"))
    assert s.geometry.kind == "slide"
    assert s.slide_mass_height == pytest.approx(0.06)
    assert s.slide_top == pytest.approx(0.2)


@pytest.mark.parametrize("assignment, field", [
    ("material.diameter=-0.001", "material.diameter"),
    ("geometry.column_height=0", "geometry.column_height"),
    ("geometry.width=-1", "geometry.width"),
    ("material.friction_wall=-0.1", "material.friction_wall"),
    ("material.friction_gate=-1", "material.friction_gate"),
    ("material.density=abc", "material.density"),
])
def test_bad_values_name_field_and_range(assignment, field):
    lines = problems(assignment)
    assert len(lines) == 1
    assert lines[0].startswith(field + ":")
    assert "greater than" in lines[0] or "valid number" in lines[0]


def test_unknown_key_is_refused():
    (line,) = problems("material.colour=red")
    assert line.startswith("material.colour:") and "Extra inputs" in line


def test_every_problem_reported_at_once():
    lines = problems("material.diameter=-1", "gate.speed=0", "geometry.tank_lenght=1")
    assert len(lines) == 3
    assert {line.split(":")[0] for line in lines} == {"material.diameter", "gate.speed", "geometry.tank_lenght"}


def test_timestep_above_rayleigh_limit_is_refused():
    (line,) = problems("numerics.timestep=1e-3")
    assert line.startswith("numerics.timestep:") and "Rayleigh" in line


def test_column_longer_than_tank_is_refused():
    (line,) = problems("geometry.column_length=0.5")
    assert line.startswith("geometry.column_length:") and "tank_length" in line


def test_output_time_after_end_is_refused():
    (line,) = problems("end_T=3")
    assert line.startswith("outputs.profiles_T:")


def test_yaml_numbers_are_numbers(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("preset: collapse\nnumerics:\n  timestep: 1e-6\n")
    scene = build_scene(load_scene_file(f)[1])
    assert scene.numerics.timestep == 1e-6
    assert coerce_numbers({"a": ["2e3", "x"]}) == {"a": [2000.0, "x"]}


def test_set_parses_lists_and_numbers():
    data = apply_sets({}, ["outputs.profiles_T=[0, 1.5]", "material.youngs_modulus=1e7", "name=x"])
    assert data == {"outputs": {"profiles_T": [0, 1.5]}, "material": {"youngs_modulus": 1e7}, "name": "x"}
    with pytest.raises(SceneError):
        apply_sets({}, ["novalue"])


def test_changed_fields_name_each_differing_leaf_and_a_field_only_one_side_has():
    old = {"end_T": 8, "fluid": {"cell": 0.0025, "drag": "DiFelice"}, "gone": None}
    new = {"end_T": 8, "fluid": {"cell": 0.002, "drag": "DiFelice", "smoothing": "explicit"}}
    assert changed_fields(old, new) == ["fluid.cell", "fluid.smoothing", "gone"]
    assert changed_fields(new, new) == []


def test_soft_particles_below_liggghts_floor_are_refused():
    (line,) = problems("material.youngs_modulus=1e6")
    assert line.startswith("material.youngs_modulus:") and "5000000" in line


def test_step_that_cannot_resolve_the_fastest_collision_is_refused():
    # below the Rayleigh limit, but a grain landing after the settling fall would be missed
    (line,) = problems("numerics.rayleigh_fraction=0.95")
    assert line.startswith("numerics.rayleigh_fraction:") and "steps" in line
