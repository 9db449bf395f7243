"""The pore pressure of a submerged collapse: the water's pressure under and inside the column less
its hydrostatic part, at the probes of the plan (fluid_plan.pore_pressure_probes).

The probes record p_rgh = p - rho g z (case controlDict, porePressure). In still water under air
at rest it is uniform, (rho_w - rho_a) g h_w with h_w the still-water depth (p_rgh is 0 at the open
top), whatever grains lie in the water; the excess over that is the pore pressure that the grains'
motion builds: positive where a loose skeleton contracts and loads the water, negative where a dense
one dilates and sucks it in (Rondon et al. 2011).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.io import foam as foamio
from cfdemrun.physics import G

from .fluid_case import CFD_DIR
from .plan import Plan
from .scene import Scene

# The running mean the summary's extremes are taken of [T].
SMOOTHING_T = 0.1


def still_water_p_rgh(scene: Scene) -> float:
    """p_rgh in the water at rest under air at rest [Pa]."""
    f = scene.fluid
    return (f.water_density - f.air_density) * G * f.water_depth


def pore_pressure_table(scene: Scene, plan: Plan, out: Path) -> pd.DataFrame:
    """t, T and the excess pore pressure at each probe [Pa], one column per probe name."""
    t, p_rgh, _ = foamio.read_probes(out / CFD_DIR, "porePressure", "p_rgh")
    table = pd.DataFrame({"t": t, "T": t / plan.time_unit})
    for k, probe in enumerate(plan.fluid.pore_probes):
        table[probe["name"]] = p_rgh[:, k] - still_water_p_rgh(scene)
    return table


def pore_pressure_summary(scene: Scene, plan: Plan, table: pd.DataFrame) -> dict:
    """Per probe: where it is, the extreme of its excess pressure with sign and time, the largest
    and the smallest, all of the running mean over SMOOTHING_T (a single step's value is mostly the
    grains' contact-scale jitter: sd 5-10 Pa on the small collapse), and the mean over the run; the
    scale they compare with is the column's buoyant weight per area."""
    f, m = scene.fluid, scene.material
    scale = (m.density - f.water_density) * G * scene.geometry.column_height
    window = _window(table)
    probes = {}
    for probe in plan.fluid.pore_probes:
        values = _running_mean(table, probe["name"], window).to_numpy()
        hi, lo = int(np.argmax(values)), int(np.argmin(values))
        k = hi if abs(values[hi]) >= abs(values[lo]) else lo
        probes[probe["name"]] = {
            "x_m": probe["point"][0], "z_m": probe["point"][2],
            "extreme_Pa": float(values[k]), "extreme_sign": "positive" if values[k] > 0 else "negative",
            "extreme_T": float(table["T"].iloc[k]),
            "max_Pa": float(values[hi]), "max_T": float(table["T"].iloc[hi]),
            "min_Pa": float(values[lo]), "min_T": float(table["T"].iloc[lo]),
            "mean_Pa": float(table[probe["name"]].mean()),
            "extreme_over_buoyant_weight": float(values[k] / scale),
        }
    return {"still_water_p_rgh_Pa": still_water_p_rgh(scene), "buoyant_weight_Pa": scale,
            "smoothing_T": SMOOTHING_T, "probes": probes}


def _window(table: pd.DataFrame) -> int:
    """SMOOTHING_T in samples."""
    per_T = len(table) / max(float(table["T"].iloc[-1] - table["T"].iloc[0]), 1e-12)
    return max(1, int(round(SMOOTHING_T * per_T)))


def _running_mean(table: pd.DataFrame, name: str, window: int) -> pd.Series:
    return table[name].rolling(window, center=True, min_periods=1).mean()


def pore_pressure_plot(path: Path, table: pd.DataFrame, summary: dict, title: str) -> None:
    from cfdemrun.post.plots import finish_time_series, plt

    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    scale = summary["buoyant_weight_Pa"]
    window = _window(table)
    for name, probe in summary["probes"].items():
        raw, = ax.plot(table["T"], table[name] / scale, lw=0.5, alpha=0.3)
        ax.plot(table["T"], _running_mean(table, name, window) / scale, lw=1.4,
                color=raw.get_color(), label=f"{name} (x = {1e3 * probe['x_m']:.3g} mm, z = {1e3 * probe['z_m']:.3g} mm)")
    title += f"; thick: running mean over {SMOOTHING_T:g} T"
    finish_time_series(fig, ax, path, r"excess pore pressure / $(\rho_p - \rho_w) g H_0$", title)
