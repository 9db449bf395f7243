"""The impulse product method (post/impulse.py) against the worked example its sources print."""
import pytest

from cfdemrun.post.impulse import impulse_wave, near_field, slide_impulse_wave, wave_type

# shared/refdata/impulse_wave_worked_examples.csv: Lake Askja 2014 evaluated with the 2D equations, the
# inputs and the outputs as its source printed them (the suite carries the numbers, not the file).
ASKJA = {"b_m": 550, "s_m": 35.5, "alpha_deg": 10.4, "v_s_m_per_s": 30.1, "m_s_kg": 2.0e10, "h_m": 138,
         "F": 0.82, "S": 0.26, "M": 1.91, "P": 0.49, "H_M_m": 43.3, "x_M_m": 531}


def test_the_worked_example_gives_its_printed_numbers_from_its_rounded_intermediates():
    ex = ASKJA
    wave = impulse_wave(ex["F"], ex["S"], ex["M"], ex["alpha_deg"])
    h = ex["h_m"]
    assert round(wave.P, 2) == ex["P"]
    # the source rounds P to 0.49 before the laws: its H_M and x_M are that P's, to their last digit
    wave = near_field(ex["P"])
    assert round(wave["height"] * h, 1) == ex["H_M_m"]
    assert round(wave["location"] * h) == ex["x_M_m"]


def test_the_worked_example_from_its_dimensional_inputs_lies_within_the_rounding():
    ex = ASKJA
    wave = slide_impulse_wave(velocity=ex["v_s_m_per_s"], thickness=ex["s_m"], mass=ex["m_s_kg"],
                              width=ex["b_m"], alpha_deg=ex["alpha_deg"], depth=ex["h_m"])
    h = ex["h_m"]
    for got, printed, digits in ((wave.F, ex["F"], 2), (wave.S, ex["S"], 2), (wave.M, ex["M"], 2)):
        assert round(got, digits) == printed
    # the unrounded inputs: P 0.485, H_M 43.0 m, x_M 528 m (the refdata file's note)
    assert wave.P == pytest.approx(0.485, abs=0.0005)
    assert wave.height * h == pytest.approx(43.0, abs=0.05)
    assert wave.location * h == pytest.approx(528, abs=0.5)
    assert wave.crest == pytest.approx(4 / 5 * wave.height)


def test_inputs_outside_the_laws_range_are_named_and_the_numbers_still_given():
    ex = ASKJA
    wave = impulse_wave(ex["F"], ex["S"], ex["M"], ex["alpha_deg"])
    assert [o.split(" = ")[0] for o in wave.outside] == ["F", "alpha_deg"]
    assert "0.86-6.83" in wave.outside[0]
    inside = impulse_wave(2.0, 0.5, 1.0, 45)
    assert inside.outside == []


@pytest.mark.parametrize("F, S, M, alpha, kind", [
    (1.0, 0.1, 0.2, 45, "Stokes-like"),     # q = 0.464 * 0.2 * 0.81 = 0.08 < 0.8
    (1.0, 0.5, 5.0, 45, "cnoidal or solitary"),  # q = 3.2 between 0.8 and 11
    (1.0, 1.0, 20.0, 30, "bore"),           # q = 18 > 11
])
def test_the_wave_type_follows_the_criterion_on_q_against_F(F, S, M, alpha, kind):
    assert wave_type(F, S, M, alpha) == kind


def test_a_slide_without_mass_is_refused_naming_the_input():
    with pytest.raises(ValueError, match="^M = 0"):
        impulse_wave(1.0, 0.2, 0.0, 45)


def _block_on_incline(shift: float, d: float = 0.001, layers: int = 4, columns: int = 10, slope_deg: float = 45.0,
                      slide_top: float = 0.2, toe: float = 0.2) -> dict:
    """Grains stacked `layers` deep normal to the incline, `columns` along it, moved `shift` down the slope."""
    import math

    import numpy as np

    a = math.radians(slope_deg)
    along = np.repeat(np.arange(columns) * d, layers) + shift + 0.02
    normal = np.tile((np.arange(layers) + 0.5) * d, columns)
    # a point `along` down the incline from its top, `normal` above it
    x = along * math.cos(a) + normal * math.sin(a)
    z = slide_top - along * math.sin(a) + normal * math.cos(a)
    return {"id": np.arange(1, layers * columns + 1, dtype=float), "x": x, "z": z}


def test_a_rigid_block_enters_the_water_with_its_own_speed_thickness_and_mass():
    import math

    import numpy as np

    from cfdemrun.families.granular.impact import slide_at_impact
    from cfdemrun.physics import sphere_volume

    d, speed, dt = 0.001, 1.5, 0.002
    times = np.arange(6) * dt
    dumps = [_block_on_incline(speed * t) for t in times]
    fronts = np.array([f["x"].max() + d / 2 for f in dumps])
    x_water = 0.5 * (fronts[2] + fronts[3])  # reached in the fourth dump
    state = slide_at_impact(times, fronts, dumps.__getitem__, d, 2500.0, 45.0, 0.2, 0.2, x_water)
    assert state["t_s"] == pytest.approx(times[3])
    assert state["velocity_m_s"] == pytest.approx(speed, rel=1e-9)
    assert state["velocity_x_m_s"] == pytest.approx(speed * math.cos(math.radians(45)), rel=1e-9)
    assert state["thickness_m"] == pytest.approx(4 * d, rel=1e-9)
    assert state["mass_kg"] == pytest.approx(40 * 2500.0 * sphere_volume(d))
    # and the laws on that state name what lies outside their range
    wave = slide_impulse_wave(state["velocity_m_s"], state["thickness_m"], state["mass_kg"], 0.0024, 45.0, 0.1)
    assert wave.F == pytest.approx(speed / math.sqrt(9.81 * 0.1))
    assert "S = 0.04 outside 0.09-1.64" in wave.outside


def test_no_impact_is_said_so_when_the_front_never_reaches_the_water():
    import numpy as np

    from cfdemrun.families.granular.impact import slide_at_impact

    times = np.arange(3) * 0.01
    block = _block_on_incline(0.0)
    state = slide_at_impact(times, np.full(3, block["x"].max() + 0.0005), lambda i: block, 0.001, 2500.0, 45.0,
                            0.2, 0.2, x_water=0.19)
    assert state["impact"] is None and "never reached" in state["why"]


def test_a_solitary_wave_passing_a_gauge_carries_the_energy_of_its_theory():
    import math

    import numpy as np

    from cfdemrun.post.impulse import wave_train_energy

    h, a, b, rho, g = 0.025, 0.006, 0.0024, 1000.0, 9.81
    c = math.sqrt(g * (h + a))
    k = math.sqrt(3 * a / (4 * h ** 3))  # eta = a sech^2(k (x - c t)), at a gauge at x = 0
    t = np.linspace(-1.0, 1.0, 20001)
    eta = a / np.cosh(k * c * t) ** 2
    # Boussinesq's solitary wave: 8 / (3 sqrt 3) rho g b h^(3/2) a^(3/2), its kinetic and potential energy equal
    assert wave_train_energy(t, eta, c, rho, b) == pytest.approx(8 / (3 * math.sqrt(3)) * rho * g * b
                                                                 * (h * a) ** 1.5, rel=1e-6)


def test_the_leading_wave_s_height_runs_from_its_crest_to_the_trough_behind_it():
    import numpy as np

    from cfdemrun.families.granular.waves import leading_wave

    t = np.linspace(0, 3, 3001)
    # still water, a crest of 6 mm about t = 1, a trough of 2 mm about t = 2, then a second crest
    eta = 0.006 * np.exp(-((t - 1) / 0.2) ** 2) - 0.002 * np.exp(-((t - 2) / 0.2) ** 2) \
        + 0.004 * np.exp(-((t - 2.8) / 0.1) ** 2)
    eta[t < 0.3] = 0.0
    wave = leading_wave(t, eta, 0.025, window_s=3.0)
    assert wave["amplitude_m"] == pytest.approx(0.006, rel=1e-4)
    assert wave["trough_m"] == pytest.approx(0.002, rel=1e-3)
    assert wave["height_m"] == pytest.approx(0.008, rel=1e-3)


def test_the_bench_s_slides_are_accepted_with_gauges_from_2_to_15_depths_past_the_still_water_line():
    from cfdemrun.families.granular.scene import load_preset
    from cfdemrun.studies.bench.impulse_slides import COARSE, GAUGES_X_OVER_H, PRESET, SLIDES, point, runs
    from cfdemrun.studies.sweep import resolve

    points = resolve(load_preset("slide_impulse"), runs(), 1)
    assert [p.problems for p in points] == [[]] * len(points)
    for p in points:
        entry, depth = p.scene.geometry.slope_toe - p.scene.fluid.water_depth, p.scene.fluid.water_depth
        gauges = p.scene.fluid.gauges_x
        assert [round((x - entry) / depth, 6) for x in gauges] == list(GAUGES_X_OVER_H)
        assert p.scene.geometry.tank_length > gauges[-1] + 2 * depth
    # the preset is the bench's third slide on the coarse cells, as its file says
    preset, coarse = load_preset("slide_impulse"), point(*SLIDES[PRESET], 0.0008, COARSE)
    assert "fluid.cell" not in coarse and preset["fluid"]["cell"] == COARSE
    assert [coarse[k] for k in ("geometry.tank_length", "fluid.tank_height", "fluid.gauges_x", "end_T")] == [
        preset["geometry"]["tank_length"], preset["fluid"]["tank_height"], preset["fluid"]["gauges_x"], preset["end_T"]]


def test_the_impact_is_taken_as_the_centroid_reaches_the_still_water_level_the_front_s_arrival_kept_beside():
    import math

    import numpy as np

    from cfdemrun.families.granular.impact import slide_at_impact

    d, speed, dt = 0.001, 1.5, 0.002
    times = np.arange(10) * dt
    dumps = [_block_on_incline(speed * t) for t in times]
    fronts = np.array([f["x"].max() + d / 2 for f in dumps])
    x_water = 0.5 * (fronts[2] + fronts[3])  # the front reaches the still-water line in the fourth dump
    centroid_z = np.array([f["z"].mean() for f in dumps])
    z_water = 0.5 * (centroid_z[6] + centroid_z[7])  # the centroid comes down to its level in the eighth
    state = slide_at_impact(times, fronts, dumps.__getitem__, d, 2500.0, 45.0, 0.2, 0.2, x_water, z_water=z_water)
    assert state["t_s"] == pytest.approx(times[7]) and state["centroid_z_m"] <= z_water
    assert state["velocity_m_s"] == pytest.approx(speed, rel=1e-9)
    assert state["velocity_z_m_s"] == pytest.approx(-speed * math.sin(math.radians(45)), rel=1e-9)
    assert state["front_arrival"]["t_s"] == pytest.approx(times[3])
    missed = slide_at_impact(times, fronts, dumps.__getitem__, d, 2500.0, 45.0, 0.2, 0.2, x_water, z_water=0.0)
    assert missed["impact"] is None and "centroid never came down" in missed["why"]
