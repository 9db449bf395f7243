"""The impulse wave of grains running into water: water levels at the gauges, the leading wave at
each, and the grains' front Froude number it is compared by (docs/physics.md, landslide waves).

The gauges are OpenFOAM probes on every cell centre of a mesh column (case controlDict,
waveGauges); the water's depth there is sum(alpha dz), alpha being water per fluid volume, so the
level is the free surface's whether or not grains lie under it.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.io import foam as foamio
from cfdemrun.io.dumps import frame_step, frames, read_frame
from cfdemrun.physics import G
from cfdemrun.post import reference
from cfdemrun.post.impulse import slide_impulse_wave

from .fluid_case import CFD_DIR
from .impact import slide_at_impact
from .plan import Plan
from .scene import Scene

# The leading wave has arrived at a gauge once the level there is this far above still water (of
# the depth): far above the ripple of the VOF surface before the wave (at most 2.4e-4 h0 over T = 0-2.5,
# the preset at 2.5 cm of water).
ARRIVAL_FRACTION = 0.02


def gauge_levels(scene: Scene, plan: Plan, out: Path) -> pd.DataFrame:
    """t, T and, per gauge k, eta_k: the free surface above the still-water level [m]."""
    t, alpha, _ = foamio.read_probes(out / CFD_DIR, "waveGauges", "alpha.water")
    table = pd.DataFrame({"t": t, "T": t / plan.time_unit})
    start, cell, h0 = 0, plan.fluid.cell, scene.fluid.water_depth
    for k, gauge in enumerate(plan.fluid.gauges):
        n = len(gauge["points"])
        depth = np.clip(alpha[:, start:start + n], 0.0, 1.0).sum(axis=1) * cell
        table[f"eta_{k}"] = gauge["floor"] + depth - h0
        start += n
    return table


def leading_wave(t: np.ndarray, eta: np.ndarray, h0: float, window_s: float) -> dict:
    """The first crest at one gauge: its arrival (the level first above ARRIVAL_FRACTION h0), its
    height A and time, and how long the level stays above still water (up- to down-crossing);
    within window_s of the arrival, before the wave's reflection from the end wall can return."""
    rise = np.nonzero(eta > ARRIVAL_FRACTION * h0)[0]
    if rise.size == 0:
        return {"arrived": False}
    i0 = int(rise[0])
    inside = np.nonzero((t >= t[i0]) & (t <= t[i0] + window_s))[0]
    below = inside[eta[inside] < 0]
    i1 = int(below[0]) if below.size else int(inside[-1])
    crest = i0 + int(np.argmax(eta[i0:i1 + 1]))
    up = i0 - int(np.argmax(eta[i0::-1] <= 0)) if (eta[:i0 + 1] <= 0).any() else 0
    wave = {"arrived": True, "arrival_s": float(t[i0]), "amplitude_m": float(eta[crest]),
            "crest_s": float(t[crest]),
            "crest_duration_s": float(t[i1] - t[up]) if below.size else math.nan}
    if below.size:  # the trough behind the crest, to the next up-crossing: the wave height H = a + trough
        after = inside[inside >= i1]
        rises = after[eta[after] > 0]
        trough = after[after < rises[0]] if rises.size else after
        wave |= {"trough_m": float(-eta[trough].min()), "height_m": float(eta[crest] - eta[trough].min())}
    return wave


def front_speed(runout: pd.DataFrame, x_from: float, window_s: float) -> float:
    """The grains' front speed v_f [m/s]: the fastest it advances once past x_from (the water's
    edge), each speed the least-squares slope of its position against time over window_s (the
    front pushes the water as a piston; a window of several samples keeps one grain's jump out)."""
    x, t = runout["front_x"].to_numpy(), runout["t"].to_numpy()
    past = np.nonzero(x > x_from)[0]
    if past.size == 0 or len(t) < 3:
        return math.nan
    n = max(3, int(round(window_s / np.median(np.diff(t)))) + 1)  # samples per window
    first = max(int(past[0]) - 1, 0)  # the sample before the front crossed x_from
    slopes = [np.polyfit(t[i:i + n], x[i:i + n], 1)[0] for i in range(first, len(t) - n + 1)]
    return float(max(slopes)) if slopes else math.nan


def water_edge(scene: Scene, plan: Plan) -> float:
    """Where the grains meet the water [m]: the gate, or on a slide's incline the still-water line."""
    g, h0 = scene.geometry, scene.fluid.water_depth
    edge = max(plan.fluid.water_x[0], g.column_length)
    if g.kind == "slide":
        edge = max(edge, (scene.slide_top - h0) / math.tan(math.radians(g.slope_angle_deg)))
    return edge


def wave_summary(scene: Scene, plan: Plan, out: Path, runout: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """The leading wave at every gauge, the front's speed and Froude number, the piston law's
    amplitude; and the gauges' table."""
    f, g = scene.fluid, scene.geometry
    h0 = f.water_depth
    levels = gauge_levels(scene, plan, out)
    t = levels["t"].to_numpy()
    c0 = math.sqrt(G * h0)
    x_entry = water_edge(scene, plan)
    v_f = front_speed(runout, x_entry, reference.FRONT_SPEED_WINDOW_T * plan.time_unit)
    fr = v_f / c0
    gauges = []
    reach = float(runout["front_x"].max())
    for k, gauge in enumerate(plan.fluid.gauges):
        x = gauge["x_cell"]
        window = (2 * (g.tank_length - x)) / c0  # to the end wall and back at the linear speed
        wave = leading_wave(t, levels[f"eta_{k}"].to_numpy(), h0, window)
        row = {"x_m": x, "distance_from_entry_m": x - x_entry, "grains_reached": reach >= x}
        if wave.pop("arrived"):
            row |= wave | {"A_over_h0": wave["amplitude_m"] / h0}
        gauges.append(row)
    speed, arrival_speed = (_speed(gauges, key) for key in ("crest_s", "arrival_s"))
    for row in gauges:
        if "crest_duration_s" in row and math.isfinite(speed):
            row["crest_length_m"] = speed * row["crest_duration_s"]
    clear = clear_of_grains(gauges)
    head = clear[0] if clear else None
    summary = {
        "water_depth_m": h0,
        "front_speed_m_s": v_f,
        "front_speed_over": f"the fastest advance of the front past x = {x_entry:.4g} m over "
                            f"{reference.FRONT_SPEED_WINDOW_T:g} T",
        "froude_front": fr,
        "gauges": gauges,
        "crest_speed_m_s": speed,
        "arrival_speed_m_s": arrival_speed,
        "crest_speed_shallow_water_m_s": math.sqrt(G * (h0 + head["amplitude_m"])) if head else math.nan,
        "headline_gauge_x_m": head["x_m"] if head else None,
        "A_over_h0": head["A_over_h0"] if head else math.nan,
        "wave_kind": reference.leading_wave_kind(head["A_over_h0"]) if head else None,
        "A_over_h0_piston_bore": reference.piston_bore_amplitude(fr) if math.isfinite(fr) else math.nan,
    }
    if g.kind == "slide":
        summary["impulse_product"] = impulse_product(scene, plan, out, runout, x_entry, gauges)
    return summary, levels


def impulse_product(scene: Scene, plan: Plan, out: Path, runout: pd.DataFrame, x_entry: float,
                    gauges: list[dict]) -> dict:
    """The slide's state at impact (impact.py: as its centroid comes down to the still-water level), the
    impulse product laws on it (post/impulse.py) and on the state at the front's arrival, and the largest
    leading crest and height of the gauges the grains never reach beside the law's; the laws' x is from the
    still-water line on the incline. The front is the runout table's, read from the same front dumps."""
    g, m, h0 = scene.geometry, scene.material, scene.fluid.water_depth
    paths = frames(out / "front")
    front_at = dict(zip(np.round(runout["t"].to_numpy() / plan.timestep).astype(int), runout["front_x"]))
    steps = [frame_step(p) for p in paths]
    state = slide_at_impact(np.array(steps) * plan.timestep, np.array([front_at[s] for s in steps]),
                            lambda i: read_frame(paths[i])[1], m.diameter, m.density, g.slope_angle_deg,
                            scene.slide_top, g.slope_toe, x_entry, z_water=h0)
    if not state["impact"]:
        return state

    def law_on(at: dict):
        return slide_impulse_wave(at["velocity_m_s"], at["thickness_m"], at["mass_kg"], g.width, g.slope_angle_deg,
                                  h0, scene.fluid.water_density)

    law = law_on(state)
    seen = clear_of_grains(gauges)
    crest = max(seen, key=lambda r: r["amplitude_m"]) if seen else None
    measured = {"x_m": crest["x_m"], "crest_over_h": crest["amplitude_m"] / h0,
                "at_x_over_h": (crest["x_m"] - x_entry) / h0, "over_law": crest["amplitude_m"] / h0 / law.crest,
                "of": "the gauges the grains never reach"} if crest else None
    heights = [r for r in seen if "height_m" in r]
    if heights:
        high = max(heights, key=lambda r: r["height_m"])
        measured |= {"height_over_h": high["height_m"] / h0, "height_at_x_over_h": (high["x_m"] - x_entry) / h0,
                     "height_over_law": high["height_m"] / h0 / law.height}
    front = {"law_at_front_arrival": law_on(state["front_arrival"]).as_dict()} if "front_arrival" in state else {}
    return {"slide_at_impact": state, "law": law.as_dict(), **front, "largest_gauge_crest": measured,
            "gauges_span_x_over_h": [(r["x_m"] - x_entry) / h0 for r in (gauges[0], gauges[-1])] if gauges else None}


def clear_of_grains(gauges: list[dict]) -> list[dict]:
    """The gauges whose leading wave arrived and that the grains never reach, the only ones the headline A/h0
    and the impulse record read: where the grains do reach a gauge its level counts the water over and beside
    them, and it falls to the floor as they push the water out (bench impulse_slides, Dec 25)."""
    return [r for r in gauges if "amplitude_m" in r and not r["grains_reached"]]


def _speed(gauges: list[dict], key: str) -> float:
    """The wave's speed from the times `key` at the gauges: least squares of x against time."""
    seen = [(r["x_m"], r[key]) for r in gauges if key in r]
    if len(seen) < 2:
        return math.nan
    return float(np.polyfit([s[1] for s in seen], [s[0] for s in seen], 1)[0])


def waves_plot(path: Path, levels: pd.DataFrame, summary: dict, t_unit: float, title: str) -> None:
    from cfdemrun.post.plots import finish_time_series, plt

    h0 = summary["water_depth_m"]
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    for k, gauge in enumerate(summary["gauges"]):
        line, = ax.plot(levels["T"], levels[f"eta_{k}"] / h0, lw=1.2,
                        label=f"x = {gauge['x_m']:.3g} m" + (" (grains reached it)" if gauge["grains_reached"] else ""))
        if "crest_s" in gauge:
            ax.plot(gauge["crest_s"] / t_unit, gauge["A_over_h0"], "v",
                    color=line.get_color(), ms=6)
    finish_time_series(fig, ax, path, r"$\eta / h_0$ (water level above still water)", title,
                       xlabel=r"$T = t / \sqrt{H_0 / g}$ (column height)", legend_loc="upper right")
