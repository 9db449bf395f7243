"""Dam-break post-processing: wall pressure, water levels, surge front, free surface, water volume.

Everything is made dimensionless with the column height H: p* = p / (rho g H),
T = t sqrt(g / H), h* = h / H. Inputs are the probe files and the written alpha.water
fields (read by dambreak.foamio).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.io import foam as foamio

from .plan import Plan
from .scene import DamBreakScene


def pressure(case: Path, plan: Plan) -> pd.DataFrame:
    t, p, _ = foamio.read_probes(case, "wallPressure", "p")
    out = pd.DataFrame({"t": t, "T": t / plan.time_unit})
    for k in range(p.shape[1]):
        out[f"p_S{k + 1}"] = p[:, k]
        out[f"pstar_S{k + 1}"] = p[:, k] / plan.rho_g_H
    return out


def water_levels(case: Path, plan: Plan) -> pd.DataFrame:
    """h = sum(alpha dz) over the cell column under each probe (a probe reads its cell's value)."""
    t, alpha, _ = foamio.read_probes(case, "waterLevels", "alpha.water")
    dz = np.array(plan.z.sizes)
    out = pd.DataFrame({"t": t, "T": t / plan.time_unit})
    for k, col in enumerate(plan.level_columns):
        a = alpha[:, k * dz.size:(k + 1) * dz.size]
        h = np.clip(a, 0, 1) @ dz
        out[f"h_H{k + 1}"] = h
        out[f"hstar_H{k + 1}"] = h / plan.height_scale
    return out


def front_position(alpha_row: np.ndarray, xc: np.ndarray, x_end: float) -> float:
    """Leading edge of the water connected to the reservoir along the floor row (alpha = 0.5)."""
    wet = alpha_row > 0.5
    if wet.all():
        return x_end
    j = int(np.argmin(wet))  # first dry cell from the upstream wall
    if j == 0:
        return 0.0
    a0, a1 = alpha_row[j - 1], alpha_row[j]
    return float(xc[j - 1] + (a0 - 0.5) / (a0 - a1) * (xc[j] - xc[j - 1]))


def surge_front(case: Path, plan: Plan) -> pd.DataFrame:
    t, alpha, loc = foamio.read_probes(case, "floorRow", "alpha.water")
    xc = loc[:, 0]
    x = np.array([front_position(row, xc, plan.x.edges[-1]) for row in alpha])
    return pd.DataFrame({"t": t, "T": t / plan.time_unit, "x_front": x, "front_star": x / plan.height_scale})


# The surge traps an air pocket in the floor-wall corner (1-2 cm at 5 mm cells) that keeps the
# last floor cells below alpha = 0.5 for a while: the front counts as arrived this close to the wall.
ARRIVAL_GAP = 0.02


def arrival_T(front: pd.DataFrame, plan: Plan) -> float:
    """First T at which the front comes within ARRIVAL_GAP plus one cell of the downstream wall."""
    reached = front["x_front"] >= plan.x.edges[-1] - ARRIVAL_GAP - plan.x.sizes[-1]
    return float(front["T"][reached].iloc[0]) if reached.any() else float("nan")


def water_volume(case: Path, plan: Plan) -> pd.DataFrame:
    t, v = foamio.read_volume(case)
    v0 = plan.water_volume
    return pd.DataFrame({"t": t, "T": t / plan.time_unit, "volume": v, "rel_error": (v - v0) / v0})


def profiles(case: Path, scene: DamBreakScene, plan: Plan) -> pd.DataFrame:
    """alpha = 0.5 contour lines at the scene's profile times (nearest written alpha field)."""
    import contourpy

    written = foamio.time_dirs(case, "alpha.water")
    rows = []
    for T in scene.outputs.profiles_T:
        if not written:
            break
        t_have = min(written, key=lambda t: abs(t - T * plan.time_unit))
        alpha = foamio.read_internal_scalar(written[t_have] / "alpha.water", plan.n_cells)
        xc, zc, grid = structured(plan, alpha)
        xs, zs = _padded(plan, xc, zc, grid)
        lines = contourpy.contour_generator(xs, zs, _pad(grid)).lines(0.5)
        for n, line in enumerate(lines):
            for x, z in line:
                rows.append((T, t_have / plan.time_unit, n, x, z))
    return pd.DataFrame(rows, columns=["T", "T_field", "segment", "x", "z"])


def _pad(grid: np.ndarray) -> np.ndarray:
    """Extend a cell field by one row/column of its edge values (zero gradient at the walls)."""
    return np.pad(grid, 1, mode="edge")


def _padded(plan: Plan, xc, zc, grid):
    x = np.concatenate([[plan.x.edges[0]], xc, [plan.x.edges[-1]]])
    z = np.concatenate([[plan.z.edges[0]], zc, [plan.z.edges[-1]]])
    return np.meshgrid(x, z)


# Cell centres follow blockMesh's numbering (block by block, x fastest inside a block), which
# the plan's block layout fixes.
def cell_centres(plan: Plan) -> np.ndarray:
    """Cell centres [n, 3] in blockMesh order for the plan's block layout (k-major tiles)."""
    xs, ys, zs = plan.x, plan.y, plan.z
    out = []
    for k in range(len(zs.cells)):
        zc = _block_centres(zs, k)
        for i in range(len(xs.cells)):
            xc = _block_centres(xs, i)
            yc = _block_centres(ys, 0)
            Z, Y, X = np.meshgrid(zc, yc, xc, indexing="ij")
            out.append(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]))
    return np.vstack(out)


def _block_centres(axis, b: int) -> np.ndarray:
    lo, hi, n = axis.edges[b], axis.edges[b + 1], axis.cells[b]
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def structured(plan: Plan, values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A cell field on the x-z grid of the mid-width cell row: (x centres, z centres, field[z, x])."""
    centres = cell_centres(plan)
    xc, zc = np.array(plan.x.centres), np.array(plan.z.centres)
    y_mid = plan.y.centres[plan.y.cell_of(plan.thickness / 2)]
    row = np.isclose(centres[:, 1], y_mid)
    ix = np.searchsorted(xc, centres[row, 0] - 1e-12)
    iz = np.searchsorted(zc, centres[row, 2] - 1e-12)
    grid = np.full((zc.size, xc.size), np.nan)
    grid[iz, ix] = values[row]
    return xc, zc, grid
