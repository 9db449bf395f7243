"""Turns a finished dam-break case into CSV tables, PNG plots and the summary numbers."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import plots
from . import post
from . import reference
from .plan import Plan
from .scene import DamBreakScene


def _num(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def pressure_summary(sim: pd.DataFrame, scene: DamBreakScene, measured, band) -> dict:
    T = sim["T"].to_numpy()
    out = {}
    for k in range(len(scene.sensors.pressure_heights)):
        p = sim[f"pstar_S{k + 1}"].to_numpy()
        pk, Tk = reference.peak(T, p)
        row = {"height_m": scene.sensors.pressure_heights[k], "peak_pstar": pk, "peak_T": Tk,
               "onset_T": _num(reference.onset_T(T, p))}
        if band is not None and k < len(band):
            lo, hi = float(band.iloc[k]["pstar_2.5pct"]), float(band.iloc[k]["pstar_97.5pct"])
            row |= {"band_2.5_97.5": [lo, hi], "band_median": float(band.iloc[k]["pstar_median"]),
                    "peak_in_band": lo <= pk <= hi}
        if measured is not None and k < len(reference.SENSOR_COLUMNS):
            Tm, pm = measured["T"].to_numpy(), measured[reference.SENSOR_COLUMNS[k]].to_numpy()
            mpk, mTk = reference.peak(Tm, pm)
            m_on = reference.onset_T(Tm, pm)
            row |= {"measured_peak_pstar": mpk, "measured_peak_T": mTk, "measured_onset_T": _num(m_on),
                    "peak_T_minus_measured_onset": _num(Tk - m_on),
                    "onset_T_minus_measured_onset": _num((row["onset_T"] or math.nan) - m_on),
                    "rmse_pstar": _num(reference.rmse(Tm, pm, T, p, scene.outputs.rmse_window_T))}
        out[f"S{k + 1}"] = row
    return out


def levels_summary(sim: pd.DataFrame, scene: DamBreakScene, measured) -> dict:
    out = {}
    for k, x in enumerate(scene.sensors.wave_probe_x):
        h = sim[f"hstar_H{k + 1}"].to_numpy()
        row = {"x_m": x, "max_hstar": float(h.max()),
               "arrival_T": _num(reference.onset_T(sim["T"].to_numpy(), h, reference.ARRIVAL_HSTAR))}
        if measured is not None:
            arrivals = [reference.onset_T(measured["T"].to_numpy(), measured[c].to_numpy(), reference.ARRIVAL_HSTAR)
                        for c in reference.level_columns(measured, k + 1)]
            row["measured_arrival_T"] = _num(float(np.mean(arrivals)))
            errs = {reference.campaign(c): _num(reference.rmse(
                measured["T"], measured[c], sim["T"], sim[f"hstar_H{k + 1}"], scene.outputs.rmse_window_T))
                for c in reference.level_columns(measured, k + 1)}
            row["rmse_hstar"] = errs
            vals = [v for v in errs.values() if v is not None]
            row["rmse_hstar_mean"] = float(np.mean(vals)) if vals else None
        out[f"H{k + 1}"] = row
    return out


def report(scene: DamBreakScene, plan: Plan, case: Path) -> tuple[dict, dict[str, pd.DataFrame]]:
    """Writes pressure/water_levels/front/volume/profiles CSVs and PNGs; returns (summary, tables)."""
    label = f"interFoam {scene.tank.dims}, cell {scene.mesh.cell * 1e3:g} mm"
    tables = {
        "pressure": post.pressure(case, plan),
        "water_levels": post.water_levels(case, plan),
        "front": post.surge_front(case, plan),
        "volume": post.water_volume(case, plan),
        "profiles": post.profiles(case, scene, plan),
    }
    for name, df in tables.items():
        df.to_csv(case / f"{name}.csv", index=False)
    measured_p, band, measured_h = reference.measured_pressure(), reference.peak_band(), reference.measured_levels()
    vol = tables["volume"]
    H = plan.height_scale
    summary = {
        "scene": scene.name,
        "cells": plan.n_cells,
        "cell_m": scene.mesh.cell,
        "dims": scene.tank.dims,
        "np": plan.np,
        "end_T": scene.end_T,
        "rho_g_H_Pa": plan.rho_g_H,
        "refdata": str(reference.REFDATA.resolve()) if measured_p is not None else None,
        "rmse_window_T": list(scene.outputs.rmse_window_T),
        "pressure": pressure_summary(tables["pressure"], scene, measured_p, band),
        "water_levels": levels_summary(tables["water_levels"], scene, measured_h),
        "front": {"gate_x_m": scene.tank.column_length, "wall_x_m": scene.tank.length, "H_m": H,
                  "arrival_T": _num(post.arrival_T(tables["front"], plan)),
                  "ritter_arrival_T": (scene.tank.length - scene.tank.column_length) / H / 2.0},
        "volume": {"initial_m3": plan.water_volume,
                   "max_rel_error": float(np.abs(vol["rel_error"]).max()),
                   "final_rel_error": float(vol["rel_error"].iloc[-1]),
                   "drift_rel": float((vol["volume"].iloc[-1] - vol["volume"].iloc[0]) / vol["volume"].iloc[0])},
    }
    if scene.outputs.plots:
        plots.pressure_plot(case / "pressure.png", tables["pressure"], scene.sensors.pressure_heights,
                            measured_p, band, label)
        plots.levels_plot(case / "water_levels.png", tables["water_levels"], scene.sensors.wave_probe_x,
                          measured_h, label)
        plots.front_plot(case / "front.png", tables["front"], scene.tank.column_length / H, scene.tank.length / H, label)
        plots.profiles_plot(case / "profiles.png", tables["profiles"], scene.tank.length, scene.tank.height)
        plots.volume_plot(case / "volume.png", vol)
    return summary, tables
