"""The three regimes of a granular front (acceleration, steady flow, deceleration) from its runout curve.

The front's speed between samples is fitted, by least squares, with a trapezoid: rising linearly
from rest to a peak speed, held there, falling linearly to rest. Its corners are the regime
boundaries: the acceleration ends at T1, the deceleration starts at T2 (T2 = T1 where the front
never holds a steady speed) and the front stops at T3. A fit of the whole curve, so no level of
"steady" or "stopped" has to be chosen.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class Regimes:
    accel_end_T: float
    decel_start_T: float
    stop_T: float
    peak_speed: float     # d(runout)/dT at the plateau
    rms_speed: float      # RMS misfit of the front speed

    def as_dict(self) -> dict:
        return asdict(self)


def _shape(T: np.ndarray, t1: float, t2: float, t3: float) -> np.ndarray:
    return np.interp(T, [0.0, t1, t2, t3], [0.0, 1.0, 1.0, 0.0], right=0.0)


def fit_regimes(T, runout, grid: int = 60) -> Regimes:
    """The trapezoid fit of the front speed d(runout)/dT. For given corners the best peak speed is
    a linear least-squares solution, so the corners are searched exhaustively on a grid over the
    run (no local minima), then refined on a grid one cell wide around the best."""
    T, x = np.asarray(T, float), np.asarray(runout, float)
    if len(T) < 5:
        raise ValueError(f"a regime fit needs at least 5 runout samples, got {len(T)}")
    mid, speed = 0.5 * (T[1:] + T[:-1]), np.diff(x) / np.diff(T)
    lo, hi = np.zeros(3), np.full(3, T[-1])
    for _ in range(3):
        axes = [np.linspace(a, b, grid) for a, b in zip(lo, hi)]
        best = (np.inf, None)
        for t1 in axes[0]:
            t2s = axes[1][axes[1] >= t1]
            for t2 in t2s:
                t3s = axes[2][axes[2] > t2]
                if not len(t3s):
                    continue
                shapes = np.array([_shape(mid, t1, t2, t3) for t3 in t3s])
                ss, sv = (shapes ** 2).sum(1), shapes @ speed
                cost = -np.where(ss > 0, sv ** 2 / np.maximum(ss, 1e-300), 0.0)
                k = int(np.argmin(cost))
                if cost[k] < best[0]:
                    best = (cost[k], (t1, t2, t3s[k], sv[k] / ss[k]))
        t1, t2, t3, v = best[1]
        step = (hi - lo) / (grid - 1)
        lo, hi = np.maximum(np.array([t1, t2, t3]) - step, 0.0), np.minimum(np.array([t1, t2, t3]) + step, T[-1])
    misfit = v * _shape(mid, t1, t2, t3) - speed
    return Regimes(float(t1), float(t2), float(t3), float(v), float(np.sqrt(np.mean(misfit ** 2))))


def fitted_speed(regimes: Regimes, T) -> np.ndarray:
    """The fitted trapezoid at T (for plots)."""
    r = regimes
    return r.peak_speed * _shape(np.asarray(T, float), r.accel_end_T, r.decel_start_T, r.stop_T)
