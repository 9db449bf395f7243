"""The scaling bench's arithmetic and its three sizes (the runs themselves are `make bench`)."""
import pandas as pd
import pytest

import json

from cfdemrun.studies.bench.scaling import COUPLING_PHASES, PHASES, growth, per_exchange, scaling_scenes, share_settled_column
from cfdemrun.families.granular.plan import make_plan


def test_sizes_share_the_mesh_step_and_grow_the_beads():
    scenes = scaling_scenes()
    plans = {k: make_plan(s, 2) for k, s in scenes.items()}
    assert plans["wide"].fluid.cells == plans["default"].fluid.cells  # one cell across any slab width
    assert scenes["wide"].geometry.width == pytest.approx(4 * scenes["default"].geometry.width)
    assert plans["small"].fluid.cells[0] < plans["default"].fluid.cells[0]
    steps = {k: p.stages[1].steps for k, p in plans.items()}
    assert steps["wide"] == steps["default"]


def test_time_per_exchange_and_growth_exponent():
    n = len(PHASES)
    timing = {f"{p}_s": 1.0 for p in PHASES} | {f"{p}_pct": 100 / n for p in PHASES} | {"total_s": float(n)}
    row = per_exchange(timing, 400)
    assert row["DEM_ms"] == pytest.approx(2.5) and row["total_ms"] == pytest.approx(2.5 * n)
    # the smoothing counts as coupling: it is the grains' fields, smoothed for the fluid
    assert "smoothing" in COUPLING_PHASES
    assert row["coupling_pct"] == pytest.approx(100 * len(COUPLING_PHASES) / n)
    # linear in N on 1 rank, N^0.5 on 2
    t = pd.DataFrame({"ranks": [1, 1, 1, 2, 2], "particles": [1e3, 1e4, 1e5, 1e4, 1e6],
                      "total_ms": [1.0, 10.0, 100.0, 2.0, 20.0]})
    g = growth(t)
    assert g[1] == pytest.approx([1.0, 1.0]) and g[2] == pytest.approx([0.5])


def test_a_run_can_start_from_an_earlier_benchs_settled_column(tmp_path):
    first, second = tmp_path / "default_np1", tmp_path / "default_np2"
    (first / "restart").mkdir(parents=True)
    (first / "scene.yaml").write_text("scene")
    (first / "restart" / "settle.restart").write_bytes(b"grains")
    (first / "restart" / "release_348.restart").write_bytes(b"not this one")
    (first / "status.json").write_text(json.dumps({"wall_time_s": {"settle": 12.5}, "settle_done": True}))
    (second / "old").mkdir(parents=True)
    share_settled_column(first, second)
    assert sorted(p.name for p in second.rglob("*")) == ["restart", "scene.yaml", "settle.restart", "status.json"]
    status = json.loads((second / "status.json").read_text())
    assert status["settle_done"] and status["wall_time_s"]["settle"] == 12.5
    assert not status.get("release_started")
