"""How a uniform processor grid shares the grains where they are (LIGGGHTS 3.8 has no balancer),
and the grid a dry release re-chooses at a restart as its mass moves on.

A rank's load is the grains it owns plus the ghosts it copies: grains within the cutoff beyond
its faces, periodic images across the width included (a single rank copies those too). A DEM
step waits for the busiest rank, so a grid's speed-up bound is the serial load over the busiest
rank's. `bench balance` measures what this gives a slide on 2-64 ranks (docs/design.md).
"""
from __future__ import annotations

import itertools
import math

import numpy as np

# A new grid must cut the busiest rank's load by this share to be taken: below it the gain is
# within the model's error (it counts a ghost as a whole grain) and the grid would flicker.
REGRID_GAIN = 0.05


def grid_name(grid) -> str:
    """(1, 2, 4) as "1x2x4", as status.json and the bench tables keep it."""
    return "x".join(map(str, grid))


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


def busiest(xyz: np.ndarray, lo, hi, n: int, cutoff: float) -> dict[tuple[int, int, int], float]:
    """The busiest rank's load on every allowed grid of n ranks."""
    return {g: float(rank_loads(xyz, lo, hi, g, cutoff).max()) for g in grids(n, lo, hi, cutoff)}


def choose(options: dict, current) -> tuple[int, int, int]:
    """Of options (grid -> busiest rank's load), the least loaded, unless it beats the current
    grid by less than REGRID_GAIN."""
    best = min(options, key=options.get)
    return tuple(current) if options[best] > (1 - REGRID_GAIN) * options[tuple(current)] else best


def regrid(xyz: np.ndarray, lo, hi, current, cutoff: float) -> tuple[tuple[int, int, int], float, float]:
    """The grid to go on with from the grains at xyz (choose). Returns (grid, its speed-up bound,
    the current grid's)."""
    options = busiest(xyz, lo, hi, math.prod(current), cutoff)
    serial = rank_loads(xyz, lo, hi, (1, 1, 1), cutoff)[0]
    grid = choose(options, current)
    return grid, serial / options[grid], serial / options[tuple(current)]
