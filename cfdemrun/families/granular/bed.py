"""How still a granular bed is: grain speeds in every snapshot of a run and, under water, the
water's speed inside the bed (cells whose void fraction says they are packed)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.io.dumps import frames, read_frame

from .fluid_report import FluidFrames

# A cell counts as inside the bed below this void fraction (settled beds: 0.36 - 0.42).
BED_VOID_FRACTION = 0.5


def bed_motion(run: Path) -> pd.DataFrame:
    """One row per DEM snapshot: T, mean / 99th percentile / largest grain speed [m/s], and for a
    submerged run the largest and mean water speed in the bed's cells from the fluid fields
    written nearest in time (within half a unit of T; NaN otherwise)."""
    run = Path(run)
    plan = json.loads((run / "plan.json").read_text())
    t_unit, dt = plan["time_unit"], plan["timestep"]
    fluid = _fluid_frames(run, plan)
    rows = []
    for path in frames(run / "snapshots"):
        step, fr = read_frame(path)
        speed = np.sqrt(fr["vx"] ** 2 + fr["vy"] ** 2 + fr["vz"] ** 2)
        t = step * dt
        row = {"T": t / t_unit, "particles": len(speed), "mean_speed_m_s": float(speed.mean()),
               "p99_speed_m_s": float(np.percentile(speed, 99)), "max_speed_m_s": float(speed.max()),
               "fluid_max_in_bed_m_s": np.nan, "fluid_mean_in_bed_m_s": np.nan}
        if fluid is not None and fluid.times:
            near = fluid.nearest(t)
            if abs(near - t) <= 0.5 * t_unit:
                eps = fluid.scalar(near, "voidfraction")
                bed = eps < BED_VOID_FRACTION
                if bed.any():
                    water = np.linalg.norm(fluid.vector(near, "U")[bed], axis=1)
                    row["fluid_max_in_bed_m_s"] = float(water.max())
                    row["fluid_mean_in_bed_m_s"] = float(water.mean())
        rows.append(row)
    return pd.DataFrame(rows)


def _fluid_frames(run: Path, plan: dict):
    if not plan.get("fluid"):
        return None
    return FluidFrames(run / "cfd", plan["fluid"]["cell"])
