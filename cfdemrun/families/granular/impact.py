"""A slide's state where it enters the water, as the impulse product method takes it (post/impulse.py):
the grains' centroid velocity, the slide's thickness normal to the incline and its mass, at the first
front dump in which the grains' centroid has come down to the still-water level.

The instant is VAW 254's (Eq. 3.5 in shared/refdata/impulse_wave_laws.csv): its estimate of v_s takes
the centroid's drop to the still-water line, so v_s is the centroid's velocity as the centroid itself
reaches the water. The state at the front's arrival (the first dump in which the front of the connected
mass, the runout table's, has reached the still-water line) is kept beside it: a slide released just
above the water is still piling up at it then, and at its centroid's instant it was 3-86 % thicker and
its P 9-28 % larger (five of the six slides of the bench impulse_slides, Dec 25). The velocity is the centroid's central difference over the dumps on either
side, the thickness the largest over the slide, each bin of BIN_DIAMETERS along the incline taking its
highest grain's top. Heller (2007) measured v_s and s at impact; where along the slide he read the
thickness could not be checked here (only the laws were read).
"""
from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from cfdemrun.physics import sphere_volume

BIN_DIAMETERS = 2.0


def slide_at_impact(times: np.ndarray, fronts: np.ndarray, frame: Callable[[int], dict], diameter: float,
                    density: float, slope_deg: float, slide_top: float, toe: float, x_water: float,
                    z_water: float | None = None) -> dict:
    """times [s] of the front dumps in time order and the mass's front [m] in each; frame(i) the
    grains (id, x, z arrays) of dump i, read only from the front's arrival on; the incline runs from
    (0, slide_top) down to (toe, 0) at slope_deg; x_water where the still-water line meets it, z_water
    the still-water level [m] (None: the impact is the front's arrival). Returns the impact's time,
    the centroid velocity (its size v_s and components), the thickness s, the mass m_s, and at the
    centroid's impact the same at the front's arrival (front_arrival); or {"impact": None, "why": ...}
    when the dumps do not hold an impact with a dump on either side."""
    reached = np.nonzero(np.asarray(fronts) >= x_water)[0]
    if not reached.size:
        return {"impact": None, "why": f"the front never reached the water at x = {x_water:.4g} m"}
    first = int(reached[0])
    read = functools.cache(frame)  # each dump read once
    i = first
    if z_water is not None:
        while i < len(times) and read(i)["z"].mean() > z_water:
            i += 1
        if i == len(times):
            return {"impact": None, "why": f"the grains' centroid never came down to the water at z = {z_water:.4g} m"}
    if i == 0 or i == len(times) - 1 or first == 0:
        return {"impact": None, "why": "the slide reached the water in the first or the last dump: no dump on "
                                       "either side to take the velocity from"}
    state = _state(times, read, i, diameter, density, slope_deg, slide_top, toe) | {"front_x_m": float(fronts[i])}
    if i != first:
        state["front_arrival"] = _state(times, read, first, diameter, density, slope_deg, slide_top, toe) \
            | {"front_x_m": float(fronts[first])}
    return state


def _state(times: np.ndarray, read: Callable[[int], dict], i: int, diameter: float, density: float, slope_deg: float,
           slide_top: float, toe: float) -> dict:
    """The slide at dump i: the centroid velocity over the dumps on either side, thickness and mass."""
    before, frame_i, after = read(i - 1), read(i), read(i + 1)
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
    return {"impact": True, "t_s": float(times[i]), "centroid_z_m": float(z.mean()),
            "velocity_m_s": float(math.hypot(vx, vz)), "velocity_x_m_s": float(vx), "velocity_z_m_s": float(vz),
            "thickness_m": float(thickness),
            "mass_kg": float(len(frame_i["id"]) * density * sphere_volume(diameter)), "angle_deg": slope_deg}
