"""The load-balance bench: grains binned onto processor grids, owned plus ghosts per rank."""
import numpy as np
import pytest

from cfdemrun.families.granular.balance import grids, rank_loads


def test_a_rank_owns_its_cell_and_copies_the_grains_within_the_cutoff_beyond_it():
    rng = np.random.default_rng(1)
    xyz = rng.uniform(0, 1, (20_000, 3))
    lo, hi = (0, 0, 0), (1, 1, 1)
    # no cut, not periodic: one rank holds every grain, no ghost
    assert rank_loads(xyz, lo, hi, (1, 1, 1), 0.05, periodic=(False, False, False)).tolist() == [20_000]
    # two halves along x: each owns half and copies the 0.05 beyond its cut face
    loads = rank_loads(xyz, lo, hi, (2, 1, 1), 0.05, periodic=(False, False, False))
    assert loads == pytest.approx([20_000 * 0.55] * 2, rel=0.03)
    # periodic along y: a single rank also copies the images within the cutoff of both faces
    assert rank_loads(xyz, lo, hi, (1, 1, 1), 0.05)[0] == pytest.approx(20_000 * 1.1, rel=0.01)


def test_a_mass_in_one_end_of_the_box_loads_one_rank_of_a_cut_along_it():
    rng = np.random.default_rng(2)
    xyz = rng.uniform((0, 0, 0), (0.2, 1, 1), (10_000, 3))  # the mass fills x < 0.2 only
    lo, hi = (0, 0, 0), (1, 1, 1)
    along_x = rank_loads(xyz, lo, hi, (4, 1, 1), 0.01, periodic=(False, False, False))
    along_z = rank_loads(xyz, lo, hi, (1, 1, 4), 0.01, periodic=(False, False, False))
    assert along_x.max() == 10_000 and along_z.max() == pytest.approx(10_000 * 0.26, rel=0.05)


def test_grids_have_every_factorisation_with_cells_no_thinner_than_the_cutoff():
    assert set(grids(4, (0, 0, 0), (1, 0.1, 1), 0.06)) == {(4, 1, 1), (1, 1, 4), (2, 1, 2)}


@pytest.mark.cores(2)
def test_no_scheme_beats_the_best_grid_of_each_moment_nor_its_ranks_and_the_segments_are_tabled(tmp_path):
    from cfdemrun.studies.bench.balance import bench_balance
    from tests.small_scenes import SMALL_SLIDE

    table, info, segments = bench_balance(tmp_path, echo=lambda *_: None, sets=tuple(SMALL_SLIDE), ranks=(2, 4))
    assert len(set(table["T"])) >= 32  # four samples per unit of T over T = 0-8
    for scheme in ("plan", "regrid"):
        assert (table["best_speedup"] >= table[f"{scheme}_speedup"] - 1e-12).all()
    assert (table["best_speedup"] <= table["ranks"]).all() and (table["plan_speedup"] > 0).all()
    # the slide's front moves down the incline: the mass a fixed grid was chosen on is gone
    assert table["front_x"].iloc[-1] > 2 * table["front_x"].iloc[0]
    assert set(info["mean_speedup"]) == {2, 4}
    # the run itself: one segment per restart (every T), each with the grains LIGGGHTS counted per rank
    assert len(segments) == 8 and segments["to_T"].iloc[-1] == pytest.approx(8, abs=0.01)
    assert (segments["owned_max_over_mean"].between(1, 2)).all()
