"""The stress map's classification: refused / stable / diverged, and the false accepts."""
import math

import pandas as pd
import pytest
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.errors import RunError
from cfdemrun.engines.process import Thermo, Watch
from cfdemrun.studies.stress import classify, criterion, stress_collapse, stress_points, tiny_collapse
from cfdemrun.studies.sweep import Point, resolve

from small_scenes import needs_liggghts


def run_error(reason: str) -> str:
    """The message the runner raises for a watch criterion (as in run_engine)."""
    return str(RunError(f"release (DEM): stopped, {reason}; log: /x/log.release"))


def test_criterion_names_each_watch_failure():
    assert criterion(run_error(Watch(1.0).check(Thermo(10, 5, math.nan)))) == "NaN"
    assert criterion(run_error(Watch(1.0).check(Thermo(10, 5, 2.0)))) == "kinetic energy"
    assert criterion(run_error(Watch(1.0, atoms=5).check(Thermo(10, 4, 0.1)))) == "lost particles"
    lost = "settle (DEM): engine failed (exit 1): ERROR: Lost atoms: original 7 current 7 (./src/thermo.cpp:445)"
    assert criterion(lost) == "lost particles"
    assert criterion("release (DEM): engine failed (exit 139): Segmentation fault") == "engine error"


def test_classify_outcomes():
    refused = Point({"numerics.rayleigh_fraction": 3.0}, None, "k", problems=["numerics.rayleigh_fraction: too big"])
    assert classify(refused, {})["outcome"] == "refused"
    ok = Point({}, None, "k")
    assert classify(ok, {"state": "done", "summary": {"final_runout": 0.3},
                         "particles": {"initial": 9, "final": 9, "conserved": True}})["outcome"] == "stable"
    leak = classify(ok, {"state": "done", "particles": {"initial": 9, "final": 8, "conserved": False}})
    assert (leak["outcome"], leak["criterion"]) == ("diverged", "lost particles")
    nan = classify(ok, {"state": "done", "summary": {"final_runout": math.nan}})
    assert (nan["outcome"], nan["criterion"]) == ("diverged", "NaN")
    failed = classify(ok, {"state": "failed", "error": run_error("kinetic energy is nan at step 3 (numerical blow-up)")})
    assert (failed["outcome"], failed["criterion"]) == ("diverged", "NaN")


def test_classify_coupled_outcomes():
    from cfdemrun.engines.watch import FoamLogWatch

    ok = Point({}, None, "k")
    done = {"state": "done", "summary": {"final_runout": 0.3}, "particles": {"conserved": True}}
    clipped = classify(ok, done | {"fluid": {"void_fraction_floor_clipped_steps": 12}})
    assert (clipped["outcome"], clipped["criterion"]) == ("diverged", "void fraction floor")
    leak = classify(ok, done | {"fluid": {"water_volume": {"relative_change": 3e-4}}})
    assert (leak["outcome"], leak["criterion"]) == ("diverged", "water volume")
    assert classify(ok, done | {"fluid": {"water_volume": {"relative_change": 1e-12}}})["outcome"] == "stable"
    w = FoamLogWatch(1.0, "t", show_progress=False)
    assert criterion(run_error(w.check("Courant Number mean: 0.1 max: 35"))) == "Courant blow-up"
    assert criterion(run_error(w.check("Courant Number mean: nan max: nan"))) == "NaN"


def test_coupled_stress_grid_spans_both_sides_of_the_preflight():
    from cfdemrun.studies.stress_coupled import coupled_stress_points, tiny_submerged

    spec = coupled_stress_points()
    assert len(spec) >= 20
    points = resolve(tiny_submerged(), [p[3] for p in spec], 1)
    refused = {label for (_, label, _, _), p in zip(spec, points) if p.problems}
    # Courant over the limit, cells finer than the grain, exchange over the relaxation time
    assert {"coupling_interval=400", "exchanges_per_cfd_step=16", "cell=0.625 mm", "water_viscosity=0.1",
            "centre, cell 1.25 mm"} <= refused
    assert len(spec) - len(refused) >= 5  # and enough accepted ones to test the verdict


def test_stress_grid_covers_the_breaking_settings():
    base = tiny_collapse()
    spec = stress_points(base)
    assert len(spec) >= 20
    families = {s[0] for s in spec}
    assert {"rayleigh_fraction", "timestep/t_R", "restitution", "friction", "youngs_modulus"} <= families
    points = resolve(base, [s[3] for s in spec], 1)
    refused = {s[1] for s, p in zip(spec, points) if p.problems}
    # beyond the Rayleigh limit the preflight refuses, whichever way the step is given
    assert {"rayleigh_fraction=1.5", "rayleigh_fraction=3.0", "timestep=1.05 t_R", "timestep=2.0 t_R"} <= refused
    assert "rayleigh_fraction=0.3" not in refused


@needs_liggghts
@pytest.mark.engine
def test_real_tiny_runs_classified(tmp_path):
    """rayleigh_fraction = 1 passes the preflight's Rayleigh limit and loses beads while settling;
    3 is refused before launch; 0.5 stays stable."""
    spec = [("rayleigh_fraction", f"rayleigh_fraction={rf}", rf, {"numerics.rayleigh_fraction": rf})
            for rf in (0.5, 1.0, 3.0)]
    table = stress_collapse(tmp_path / "s", jobs=1, points=spec, echo=lambda *_: None).set_index("value")
    assert table.loc[3.0, "outcome"] == "refused" and table.loc[3.0, "preflight"] == "refused"
    stable = table.loc[0.5]
    assert stable["outcome"] == "stable" and not stable["false_accept"], stable["detail"]
    at_limit = table.loc[1.0]
    if at_limit["preflight"] == "refused":  # the preflight was tightened: then it must not run
        assert at_limit["outcome"] == "refused" and pd.isna(at_limit["wall_time_s"])
    else:
        assert (at_limit["outcome"], at_limit["criterion"]) == ("diverged", "lost particles"), at_limit["detail"]
        assert at_limit["false_accept"]
    csv = pd.read_csv(tmp_path / "s" / "stress.csv")
    assert len(csv) == 3 and (tmp_path / "s" / "stress.png").stat().st_size > 10_000


def test_stress_cli_refuses_unknown_scene():
    res = CliRunner().invoke(main, ["stress", "dambreak"])
    assert res.exit_code == 2
