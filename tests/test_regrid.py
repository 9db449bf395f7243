"""A dry release run in segments between its restarts, each on the processor grid that shares the
grains best where they are then (families/granular/balance.py)."""
import json

import numpy as np
import pytest

from cfdemrun.families.granular import balance
from cfdemrun.families.granular import stages as api
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.io.logs import rest_state
from cfdemrun.scenefile import apply_sets

from small_scenes import SMALL_COLLAPSE, SMALL_SUBMERGED_COLLAPSE, needs_liggghts


def test_a_grid_is_changed_only_for_one_that_unloads_the_busiest_rank_by_the_margin():
    current = (2, 1, 1)
    slightly = {current: 100.0, (1, 1, 2): 100.0 * (1 - balance.REGRID_GAIN) + 1}
    clearly = {current: 100.0, (1, 1, 2): 100.0 * (1 - balance.REGRID_GAIN) - 1}
    assert balance.choose(slightly, current) == current
    assert balance.choose(clearly, current) == (1, 1, 2)


def test_a_mass_gone_to_one_end_of_the_box_is_cut_across_it():
    rng = np.random.default_rng(3)
    xyz = rng.uniform((0.8, 0, 0), (1.0, 0.015, 0.5), (5_000, 3))  # all of it in the last fifth along x
    # a slab too thin to cut across its width: (4, 1, 1), (2, 1, 2) or (1, 1, 4)
    grid, bound, kept = balance.regrid(xyz, (0, 0, 0), (1, 0.015, 1), (4, 1, 1), 0.01)
    assert kept == pytest.approx(1.0, rel=0.01)  # one rank of the four holds it all
    assert grid == (1, 1, 4) and bound > 1.9  # cut along z instead: two of the four cells hold it


def test_the_rest_check_goes_on_from_the_last_check_at_or_before_the_restart(tmp_path):
    (tmp_path / "log.release.until_300").write_text(
        "cfdemrun: rest check at step 100: quiet 0 seen 0 front 0.05\n"
        "cfdemrun: rest check at step 200: quiet 1 seen 0 front 0.0612345678901234\n"
        "cfdemrun: rest check at step 400: quiet 3 seen 0 front 0.07\n")  # after the restart: lost work
    (tmp_path / "log.release").write_text("cfdemrun: rest check at step 400: quiet 2 seen 0 front 0.07\n")
    log = tmp_path / "log.release"
    assert rest_state(log, 300) == {"quiet": 1, "seen": 0, "front": "0.0612345678901234"}
    assert rest_state(log, 400)["quiet"] == 2  # the check the resumed part did again
    assert rest_state(log, 50) is None


def test_a_dry_release_is_regridded_from_four_ranks_and_a_coupled_one_never():
    dry = build_scene(apply_sets(load_preset("collapse"), SMALL_COLLAPSE))
    wet = build_scene(apply_sets(load_preset("collapse"), SMALL_SUBMERGED_COLLAPSE))
    assert [make_plan(dry, n).regrid for n in (1, 2, 4, 8)] == [False, False, True, True]
    assert not make_plan(wet, 4).regrid and not make_plan(wet, 4, regrid=True).regrid
    assert make_plan(dry, 2, regrid=True).regrid and not make_plan(dry, 8, regrid=False).regrid


@needs_liggghts
@pytest.mark.engine
@pytest.mark.cores(2)
def test_a_release_run_in_segments_on_one_grid_is_the_release_run_whole_to_the_bit(tmp_path, monkeypatch):
    """Each segment is a fresh LIGGGHTS from the last restart; the rest check's window goes on
    across it (the small collapse's opens at T ~ 5.4 and closes at 6.4, past the restart at 6)."""
    scene = build_scene(apply_sets(load_preset("collapse"), SMALL_COLLAPSE + ["end_T=auto", "rest.max_T=14"]))
    whole = api.run(scene, tmp_path / "whole", np=2, progress=False, regrid=False)
    monkeypatch.setattr(balance, "REGRID_GAIN", 1.0)  # no grid is ever better: the plan's stays
    cut = api.run(scene, tmp_path / "cut", np=2, progress=False, regrid=True)
    segments = json.loads((tmp_path / "cut" / "status.json").read_text())["segments"]
    assert len(segments) >= 5 and {s["grid"] for s in segments} == {balance.grid_name(make_plan(scene, 2).stages[1].grid)}
    assert whole.summary["rest"]["stopped_at_rest"] and 5 < whole.summary["rest"]["detected_T"] < 8
    # the mass's front over the quiet window: within the criterion's 0.5 d per T
    assert 0 <= whole.summary["rest"]["front_creep_d_per_T"] < scene.rest.front_diameters_per_T
    assert cut.summary["rest"]["detected_T"] == whole.summary["rest"]["detected_T"]
    assert (tmp_path / "cut" / "runout.csv").read_bytes() == (tmp_path / "whole" / "runout.csv").read_bytes()
