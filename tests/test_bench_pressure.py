"""The pressure tolerance bench measures a serial and a 2-rank release as the suite's
test_serial_and_two_ranks_agree does."""
import pandas as pd
import pytest

from cfdemrun.studies.bench.pressure_tolerance import pair_measures


def test_a_pair_is_measured_by_its_last_front_and_its_whole_curve_against_the_serial_one():
    serial = pd.DataFrame({"T": [0.0, 1.0, 2.0], "front_x": [0.030, 0.040, 0.050], "runout": [0.0, 0.2, 0.4]})
    # two ranks: sampled at other times, 2 % further at the end, the curve 0.02 above from T = 1 on
    parallel = pd.DataFrame({"T": [0.0, 0.5, 1.5, 2.0], "front_x": [0.030, 0.035, 0.046, 0.051],
                             "runout": [0.0, 0.11, 0.33, 0.42]})
    m = pair_measures(serial, parallel)
    assert m["front_difference"] == pytest.approx(0.02)
    assert m["curve_rms"] == pytest.approx((2 * 0.02**2 / 3) ** 0.5 / 0.4)
    assert (m["serial_final_runout"], m["parallel_final_runout"]) == (0.4, 0.42)
