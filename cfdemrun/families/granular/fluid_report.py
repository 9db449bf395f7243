"""The fluid's share of a submerged run's results: water surface, fluid velocity, water volume.

Reads the reconstructed ASCII fields of <run>/cfd; the mesh is one cell thick in y, so every
field is an x-z image. Cell centres come from OpenFOAM's writeCellCentres function.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.engines.openfoam import cell_centres
from cfdemrun.io.foam import field_file, read_internal_scalar, read_internal_vector
from cfdemrun.io.logs import rank_timing, read_timing
from cfdemrun.post import plots

from .fluid_case import CFD_DIR, clipped_steps, grains_outside, water_volumes, written_times
from .shape import floor_height

WET = 0.5  # alpha.water above this: the cell counts as water for the velocity field


class FluidFrames:
    """The written fluid fields of a run on their x-z grid."""

    def __init__(self, case: Path, cell: float):
        self.case, self.cell = case, cell  # cell: the size in z (and in x up to fluid.far_cell's growth)
        self.centres = cell_centres(case)
        self.x_columns, self.ix = np.unique(np.round(self.centres[:, 0], 12), return_inverse=True)
        self.iz = np.floor(self.centres[:, 2] / cell).astype(int)
        self.times = written_times(case)

    def nearest(self, t: float) -> float:
        return min(self.times, key=lambda s: abs(s - t))

    def scalar(self, t: float, name: str) -> np.ndarray:
        path = self.times[t] / name
        return read_internal_scalar(path, len(self.centres)) if field_file(path).exists() else np.ones(len(self.centres))

    def vector(self, t: float, name: str) -> np.ndarray:
        return read_internal_vector(self.times[t] / name, len(self.centres))

    def water_surface(self, t: float) -> pd.DataFrame:
        """Free-surface height per mesh column: the column's floor plus its water depth
        sum(alpha dz) (alpha is water per fluid volume, so grains do not count as water)."""
        alpha = self.scalar(t, "alpha.water")
        nx = len(self.x_columns)
        depth = np.bincount(self.ix, weights=alpha * self.cell, minlength=nx)
        floor = np.full(nx, np.inf)
        np.minimum.at(floor, self.ix, self.iz * self.cell)
        return pd.DataFrame({"x": self.x_columns, "z_surface": floor + depth})

    def velocity(self, t: float) -> pd.DataFrame:
        """Interstitial fluid velocity of the water cells."""
        alpha = self.scalar(t, "alpha.water")
        eps = self.scalar(t, "voidfraction")
        u = self.vector(t, "U")
        wet = alpha > WET
        c = self.centres[wet]
        return pd.DataFrame({"x": c[:, 0], "z": c[:, 2], "ux": u[wet, 0], "uz": u[wet, 2],
                             "speed": np.hypot(u[wet, 0], u[wet, 2]), "alpha": alpha[wet],
                             "voidfraction": eps[wet]})


def water_volume_change(out: Path) -> dict:
    """First and last sum(eps alpha V) of the run and the largest relative departure."""
    v = np.array(water_volumes(out))
    if v.size == 0:
        return {}
    return {"initial_m3": float(v[0]), "final_m3": float(v[-1]),
            "relative_change": float((v[-1] - v[0]) / v[0]),
            "max_relative_departure": float(np.abs(v - v[0]).max() / v[0])}


def mesh_summary(plan, runout: pd.DataFrame) -> dict:
    """The mesh along x and whether the grains stayed on the cells of fluid.cell, which the void
    fraction model and the averaging length were planned for."""
    blocks = plan.fluid.x_blocks
    fine_until = blocks[0][1]
    furthest = float(runout["front_x"].max())
    return {"x_blocks": [{"from_m": b[0], "to_m": b[1], "cells": b[2], "last_over_first": b[3]} for b in blocks],
            "fine_until_m": fine_until, "grains_furthest_m": furthest,
            "grains_stayed_on_fine_cells": furthest < fine_until}


def report_fluid(scene, plan, out: Path, summary: dict, profiles: pd.DataFrame,
                 runout: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Water surfaces and fluid velocity tables, plots and the fluid's headline numbers."""
    case = out / CFD_DIR
    frames = FluidFrames(case, plan.fluid.cell)
    t_unit = plan.time_unit
    T_final = summary["end_T"]
    surf_rows, vel_rows = [], []
    for T in sorted({*scene.outputs.profiles_T, T_final}):
        t = frames.nearest(T * t_unit)
        s = frames.water_surface(t)
        s.insert(0, "T", round(t / t_unit, 2))
        s.insert(0, "label", "final" if T == T_final else f"T = {T:g}")
        surf_rows.append(s)
    for T in sorted({*scene.outputs.velocity_T, T_final}):
        t = frames.nearest(T * t_unit)
        v = frames.velocity(t)
        v.insert(0, "T", T)
        vel_rows.append(v)
    surfaces = pd.concat(surf_rows, ignore_index=True)
    velocity = pd.concat(vel_rows, ignore_index=True)
    surfaces.to_csv(out / "water_surface.csv", index=False)
    velocity.to_csv(out / "fluid_velocity.csv", index=False)

    timing = read_timing(case) if (case / "postProcessing" / "timing.dat").exists() else {}
    summary["fluid"] = {
        "models": plan.fluid.models,
        "cell_m": plan.fluid.cell,
        "cells": int(len(frames.centres)),
        "mesh": mesh_summary(plan, runout),
        "cfd_timestep_s": plan.fluid.dt,
        "coupling_interval": plan.fluid.coupling_interval,
        "exchanges_per_cfd_step": plan.fluid.exchanges_per_cfd_step,
        "courant_estimate": plan.fluid.courant,
        "water_depth_m": scene.fluid.water_depth,
        "water_volume": water_volume_change(out),
        "void_fraction_floor_clipped_steps": clipped_steps(out),
        "grains_outside_fluid": grains_outside(out) | {"of": summary["particles"]["initial"]},
        "max_fluid_speed_m_s": {f"T{T:g}": float(g["speed"].max()) for T, g in velocity.groupby("T")},
        "solver_timing": timing,
        "solver_timing_over_ranks": rank_timing(out / "log.release"),
    }
    if scene.outputs.plots:
        xs = np.linspace(0, scene.geometry.tank_length, 200)
        plots.surfaces_plot(out / "surfaces.png", profiles, surfaces, (xs, floor_height(scene, xs)))
        for T, g in velocity.groupby("T"):
            grains = profiles[profiles["label"] == ("final" if T == T_final else f"T = {T:g}")]
            plots.fluid_velocity_plot(out / f"fluid_velocity_T{T:g}.png", g, plan.fluid.cell, grains,
                                      f"{scene.name}: water velocity at T = {T:g}")
    return {"water_surface": surfaces, "fluid_velocity": velocity}
