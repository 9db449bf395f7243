"""A slide's state where it enters the water, as the impulse product method takes it (post/impulse.py):
the grains' centroid velocity, the slide's thickness normal to the incline and its mass, at the first
front dump in which the front of the connected mass (the runout table's, so that a grain flying
ahead does not set the impact) has reached the still-water line.

Heller (2007) measured the centroid velocity and the thickness at impact; the exact instant and where
along the slide the thickness was read could not be checked here (only the laws were read), so ours
are stated: the impact is the front's arrival at the water, the velocity the centroid's central
difference over the dumps on either side, the thickness the largest over the slide, each bin of
BIN_DIAMETERS along the incline taking its highest grain's top.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from cfdemrun.physics import sphere_volume

BIN_DIAMETERS = 2.0


def slide_at_impact(times: np.ndarray, fronts: np.ndarray, frame: Callable[[int], dict], diameter: float,
                    density: float, slope_deg: float, slide_top: float, toe: float, x_water: float) -> dict:
    """times [s] of the front dumps in time order and the mass's front [m] in each; frame(i) the
    grains (id, x, z arrays) of dump i, read only for the impact and the dumps on either side; the
    incline runs from (0, slide_top) down to (toe, 0) at slope_deg; x_water where the still-water
    line meets it. Returns the impact's time, the centroid velocity (its size v_s and components),
    the thickness s, the mass m_s, or {"impact": None, "why": ...} when the dumps do not hold an
    impact with a dump on either side."""
    reached = np.nonzero(np.asarray(fronts) >= x_water)[0]
    if not reached.size:
        return {"impact": None, "why": f"the front never reached the water at x = {x_water:.4g} m"}
    i = int(reached[0])
    if i == 0 or i == len(times) - 1:
        return {"impact": None, "why": "the front reached the water in the first or the last dump: no dump on "
                                       "either side to take the velocity from"}
    before, frame_i, after = frame(i - 1), frame(i), frame(i + 1)
    common = np.intersect1d(before["id"], after["id"])
    c0, c1 = (np.array([f[k][np.isin(f["id"], common)].mean() for k in ("x", "z")]) for f in (before, after))
    vx, vz = (c1 - c0) / (times[i + 1] - times[i - 1])
    alpha = math.radians(slope_deg)
    x, z = frame_i["x"], frame_i["z"]
    on = x < toe
    # height above the incline, normal to it, of each grain's top; binned along the incline
    top = (z[on] - slide_top * (1 - x[on] / toe)) * math.cos(alpha) + diameter / 2
    along = x[on] / math.cos(alpha)
    bins = np.floor(along / (BIN_DIAMETERS * diameter)).astype(int)
    thickness = max((top[bins == b].max() for b in np.unique(bins)), default=0.0)
    return {"impact": True, "t_s": float(times[i]), "front_x_m": float(fronts[i]),
            "velocity_m_s": float(math.hypot(vx, vz)), "velocity_x_m_s": float(vx), "velocity_z_m_s": float(vz),
            "thickness_m": float(thickness),
            "mass_kg": float(len(frame_i["id"]) * density * sphere_volume(diameter)), "angle_deg": slope_deg}
