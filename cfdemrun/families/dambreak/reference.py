"""Lobovsky et al. (2014) measurements from shared/refdata and the comparisons made with them.

The repository is checked out next to shared/; CFDEMRUN_REFDATA overrides the location.
Without the files every comparison is skipped (returns None), never an error.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

CHECKOUT = Path(__file__).resolve().parents[3]  # cfdemrun/families/dambreak/ in the source tree
REFDATA = Path(os.environ.get("CFDEMRUN_REFDATA", CHECKOUT.parent / "shared" / "refdata"))
PRESSURE = "lobovsky2014_tnl_sph/lobovsky2014_H300_pressure_single_run.csv"
LEVELS = "lobovsky2014_tnl_sph/lobovsky2014_H300_water_levels.csv"
PEAKS = "lobovsky2014_table2_peak_pressure_H300.csv"
SENSOR_COLUMNS = ["pstar_S1_z3mm", "pstar_S2_z15mm", "pstar_S3_z30mm", "pstar_S4_z80mm"]
ONSET_PSTAR = 0.5  # impact onset: the first time p* at a sensor exceeds this
# The surge front passes a wave probe when the level there first exceeds 1 % of H (3 mm at
# H = 300 mm): above the probes' noise, and a few cells of the thin tongue the front runs on.
ARRIVAL_HSTAR = 0.01


def _read(name: str) -> pd.DataFrame | None:
    path = REFDATA / name
    return pd.read_csv(path, comment="#") if path.exists() else None


def measured_pressure() -> pd.DataFrame | None:
    return _read(PRESSURE)


def measured_levels() -> pd.DataFrame | None:
    return _read(LEVELS)


def peak_band() -> pd.DataFrame | None:
    """Table 2: median and 2.5-97.5 % band of the peak p* over 100 runs, per sensor."""
    return _read(PEAKS)


def level_columns(levels: pd.DataFrame, probe: int) -> list[str]:
    return [c for c in levels.columns if c.startswith(f"h_over_H_H{probe}_")]


def campaign(column: str) -> str:
    """'h_over_H_H2_x0.865_ETSIN_02_fileH2_3' -> 'ETSIN_02' (the measurement series)."""
    parts = column.split("_")
    return "_".join(parts[5:7]) if len(parts) > 6 else column


def onset_T(T: np.ndarray, signal: np.ndarray, threshold: float = ONSET_PSTAR) -> float:
    """The first T at which the signal exceeds the threshold (NaN if it never does)."""
    above = np.nonzero(signal > threshold)[0]
    return float(T[above[0]]) if above.size else float("nan")


def peak(T: np.ndarray, pstar: np.ndarray) -> tuple[float, float]:
    i = int(np.nanargmax(pstar))
    return float(pstar[i]), float(T[i])


def rmse(T_ref, y_ref, T_sim, y_sim, window: tuple[float, float]) -> float:
    """RMSE of the simulation interpolated onto the measured times inside the window
    (and inside the simulated time range)."""
    T_ref, y_ref = np.asarray(T_ref), np.asarray(y_ref)
    keep = (T_ref >= window[0]) & (T_ref <= min(window[1], np.max(T_sim))) & np.isfinite(y_ref)
    if not keep.any():
        return float("nan")
    sim = np.interp(T_ref[keep], T_sim, y_sim)
    return float(np.sqrt(np.mean((sim - y_ref[keep]) ** 2)))
