"""How evenly a fixed processor grid shares a moving mass, and what choosing it again at a restart
would give. The dry slide (its whole mass moves down the incline along x) runs to rest on 2 ranks;
then every front dump of its release (all grains, every runout sample) is binned onto every
uniform grid of the release box for 2-64 ranks, as LIGGGHTS 3.8 would cut it (it has no balancer).

A rank's load is the grains it owns plus the ghosts it copies: grains within the cutoff beyond
its faces, periodic images across the width included (a single rank copies those too). A DEM
step waits for the busiest rank, so a grid's speed-up bound is the serial load (grains and their
periodic images) over the busiest rank's, and its efficiency that over the ranks. Per sample and
rank count: the plan's grid (chosen on the initial mass, kept for the whole release) and the best
grid for that sample (cells no thinner than the cutoff, as the plan allows), i.e. what a release
that re-chose its grid at a restart there would have until the mass moved on. Results:
balance.csv, balance.json.
"""
from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.io.dumps import frames, read_frame
from cfdemrun.scenefile import apply_sets

PRESET = "slide"
RUN_RANKS = 2
RANKS = (2, 4, 8, 16, 32, 64)
EVERY_T = 1.0  # one sample per unit of T


def rank_loads(xyz: np.ndarray, lo, hi, grid, cutoff: float, periodic=(False, True, False)) -> np.ndarray:
    """Grains owned plus ghosts copied, per rank of a uniform grid of the box [lo, hi]."""
    size = np.subtract(hi, lo)
    images = [xyz]
    for a in range(3):  # periodic images within the cutoff of the box's faces
        if periodic[a]:
            shift = np.zeros(3)
            shift[a] = size[a]
            images = [im + s * shift for im in images for s in (-1, 0, 1)]
    pts = np.concatenate(images)
    width = size / np.asarray(grid)
    loads = np.empty(int(np.prod(grid)))
    for k, cell in enumerate(itertools.product(*(range(g) for g in grid))):
        c_lo = np.asarray(lo) + np.asarray(cell) * width
        inside = np.all((pts >= c_lo - cutoff) & (pts < c_lo + width + cutoff), axis=1)
        loads[k] = inside.sum()
    return loads


def grids(n: int, lo, hi, cutoff: float):
    """Every grid of n ranks whose cells are no thinner than the cutoff."""
    size = np.subtract(hi, lo)
    for grid in itertools.product(range(1, n + 1), repeat=3):
        if math.prod(grid) == n and np.all(size / np.asarray(grid) >= cutoff):
            yield grid


def balance_rows(scene, run: Path, ranks=RANKS, every_T: float = EVERY_T) -> list[dict]:
    """One row per front dump every every_T and rank count, of scene's run in run."""
    plan = json.loads((run / "plan.json").read_text())
    box, cutoff, t_unit, dt = plan["stages"][1]["box"], plan["cutoff"], plan["time_unit"], plan["timestep"]
    lo, hi = box["lo"], box["hi"]
    fixed = {n: tuple(make_plan(scene, n).stages[1].grid) for n in ranks}
    rows, next_T = [], 0.0
    for path in frames(run / "front"):
        step, cols = read_frame(path)
        T = step * dt / t_unit
        if T < next_T - 1e-9:
            continue
        next_T = math.floor(T / every_T + 1e-9) * every_T + every_T
        xyz = np.column_stack([cols["x"], cols["y"], cols["z"]])
        serial = rank_loads(xyz, lo, hi, (1, 1, 1), cutoff)[0]
        for n in ranks:
            options = {g: rank_loads(xyz, lo, hi, g, cutoff).max() for g in grids(n, lo, hi, cutoff)}
            best = min(options, key=options.get)
            rows.append({"T": round(T, 3), "grains": len(xyz), "ranks": n,
                         "plan_grid": "x".join(map(str, fixed[n])), "plan_speedup": serial / options[fixed[n]],
                         "best_grid": "x".join(map(str, best)), "best_speedup": serial / options[best],
                         "front_x": float(xyz[:, 0].max()), "back_x": float(xyz[:, 0].min())})
    return rows


def bench_balance(out: Path, echo=print, sets: tuple[str, ...] = (), ranks=RANKS) -> tuple[pd.DataFrame, dict]:
    """sets: --set lines on the slide preset (a smaller mass for a quick look)."""
    out.mkdir(parents=True, exist_ok=True)
    scene = build_scene(apply_sets(load_preset(PRESET), list(sets)))
    run = out / "run"
    echo(f"  {PRESET} to rest on {RUN_RANKS} ranks in {run}")
    granular.run(scene, run, np=RUN_RANKS, resume=(run / "status.json").exists(), progress=True)
    echo(f"  its release binned onto the grids of {', '.join(map(str, ranks))} ranks, every T = {EVERY_T:g}")
    table = pd.DataFrame(balance_rows(scene, run, ranks))
    table["plan_efficiency"] = table["plan_speedup"] / table["ranks"]
    table["best_efficiency"] = table["best_speedup"] / table["ranks"]
    table.to_csv(out / "balance.csv", index=False)
    mean = table.groupby("ranks")[["plan_speedup", "best_speedup"]].mean()
    info = {"preset": PRESET, "sets": list(sets), "run_ranks": RUN_RANKS, "every_T": EVERY_T,
            "mean_speedup": {int(n): r for n, r in mean.to_dict(orient="index").items()},
            "rows": table.to_dict(orient="records")}
    (out / "balance.json").write_text(json.dumps(info, indent=2))
    return table, info
