"""Granular slides into still water against the impulse product laws (Heller 2007, Heller & Hager 2010):
the preset slide_impulse over water depth, slide mass and drop height, six slides that span the
impulse product parameter P by more than 3 inside the laws' range; and, each at one of them, 2 mm beads
(the grain size's effect), cells of half the size (the mesh's, at two slides) and no surface tension
(the capillary part at this small scale). Per slide: its F, S, M and P at impact
(families/granular/impact.py), the laws' crest a_M / h, height H_M / h, location x_M / h and wave type,
the largest crest and height of the gauges the grains never reach (at x / h 2 to 15 from the still-water
line) and where, the largest crest before the grains of every gauge (the impact zone's), and the share of
the slide's kinetic energy at impact that passes the largest crest's gauge in the wave train. Results:
impulse_slides.csv, .json, .png. Two slides at a time on 1 rank each (the wall times are of shared
cores), each a sweep point (its own hash directory, resumable).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.families.granular.waves import clear_of_grains, impulse_product, water_edge
from cfdemrun.physics import G
from cfdemrun.post import impulse

from ..sweep import RUN, refuse_bad, resolve, run_points, summary_row

# Our band about the laws' a_M and H_M: the fit's own scatter could not be read from the sources
BAND = 0.30
# Gauges at these multiples of the depth beyond the still-water line: the near field of the laws (x_M = 5.5 P^0.5 h
# lies at 3-8 h for P 0.3-2) and its decay
GAUGES_X_OVER_H = (2, 3, 4.5, 6, 8, 10, 12.5, 15)
# s: the slide's drop to the water, then 21 sqrt(h / g) for the leading crest to pass the gauge at 15 h
IMPACT_S, PASS_SQRT_H_G = 0.1, 21.0

# (triangle base = mass height L, incline toe = the top of the mass, still-water depth h): the foot of the mass
# lies L + its drop above the floor
SLIDES = (
    (0.02, 0.055, 0.010),   # shallow: the largest P
    (0.02, 0.060, 0.015),
    (0.02, 0.070, 0.025),   # slide_impulse
    (0.02, 0.080, 0.035),   # deep: the smallest P
    (0.03, 0.080, 0.025),   # the preset's depth, 2.25 times the mass
    (0.02, 0.090, 0.025),   # the preset's depth and mass, 2 cm more drop
)
PRESET, HEAVY = 2, 4
# m: the cells of the checks, and the preset's, twice as large. Halving the preset's cells raised its crest by 19 %
# and the second slide's by 11 % (Dec 25); cells under the grains' 0.8 mm are refused by the void fraction model
FINE, COARSE = 0.00125, 0.0025
# what each run other than the checks' changes, and the fields that make it the same slide
VARIANTS = {"material.diameter": "2 mm beads", "fluid.surface_tension": "no surface tension"}
SAME_SLIDE = ["geometry.column_length", "geometry.slope_toe", "fluid.water_depth"]


def runs() -> list[dict]:
    """The six slides on the fine cells (the checks) and on the preset's (the mesh's effect); on the preset's
    cells also the heavier slide in 2 mm beads (the grain size's effect) and the preset without surface
    tension (the capillary part of the wave at this small scale: Weber number rho g h^2 / sigma 88 at 2.5 cm
    of water, where Heller et al. 2008 found the scale effects negligible above 5,000)."""
    return ([point(*s, 0.0008, FINE) for s in SLIDES] + [point(*s, 0.0008, COARSE) for s in SLIDES]
            + [point(*SLIDES[HEAVY], 0.002, COARSE),
               point(*SLIDES[PRESET], 0.0008, COARSE) | {"fluid.surface_tension": 0.0}])


def point(length: float, toe: float, depth: float, diameter: float, cell: float) -> dict:
    """A slide's fields: its geometry, the tank (17 depths beyond the still-water line and 5 cm, 1 cm
    of air over the mass), gauges at GAUGES_X_OVER_H depths and the end once the crest passed the last."""
    entry = toe - depth  # the still-water line on the 45 degree incline
    params = {"geometry.column_length": length, "geometry.slope_toe": toe, "fluid.water_depth": depth,
              "geometry.tank_length": round(math.ceil((entry + 17 * depth + 0.05) / cell - 1e-9) * cell, 6),
              "fluid.tank_height": round(toe + 0.01, 6),
              "fluid.gauges_x": [round(entry + k * depth, 6) for k in GAUGES_X_OVER_H],
              "end_T": float(math.ceil((IMPACT_S + PASS_SQRT_H_G * math.sqrt(depth / G)) / math.sqrt(length / G)))}
    if cell != COARSE:  # the preset's
        params["fluid.cell"] = cell
    if diameter != 0.0008:
        # the slab 3 grains wide, the kernel as wide in metres as the 0.8 mm beads' 4.5 d, and the void fraction
        # filter at the longest the preflight allows (0.2 T): the plan's own, twice the pore water's relaxation
        # time in a packed bed of 2 mm beads (20 ms), would let the fluid see the grains too late on this small mass
        params |= {"material.diameter": diameter, "geometry.width": 3 * diameter,
                   "fluid.averaging_length": round(4.5 * 0.0008 / diameter, 6),
                   "fluid.void_fraction_relaxation_time": math.floor(0.2 * math.sqrt(length / G) * 1e4) / 1e4}
    return params


def bench_impulse_slides(out: Path, jobs: int = 2, echo=print) -> tuple[pd.DataFrame, dict]:
    base = load_preset("slide_impulse") | {"outputs": {**load_preset("slide_impulse")["outputs"], "vtk": False,
                                                        "profiles_T": []}}
    points = resolve(base, runs(), 1)
    refuse_bad(points)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(points, out, 1, jobs, echo)
    rows = [summary_row(p, out / p.key, st) | _wave_row(out / p.key / RUN) for p, st in zip(points, statuses)]
    table = pd.DataFrame(rows)
    table.to_csv(out / "impulse_slides.csv", index=False)
    info = _verdicts(table)
    (out / "impulse_slides.json").write_text(json.dumps(info, indent=2))
    impulse_plot(out / "impulse_slides.png", table)
    return table, info


def _wave_row(run: Path) -> dict:
    """The law's inputs and outputs at impact and what the gauges measured, from one finished run."""
    summary_file = run / "summary.json"
    if not summary_file.exists():
        return {}
    s = json.loads(summary_file.read_text())
    w = s.get("waves") or {}
    # read again with today's definition of the impact (impact.py), whenever the run was made
    scene = build_scene(yaml.safe_load((run / "scene.yaml").read_text()))
    plan = make_plan(scene, 1)
    runout = pd.read_csv(run / "runout.csv")
    entry = water_edge(scene, plan)  # the still-water line
    ip = impulse_product(scene, plan, run, runout, entry, w["gauges"])
    law, state = ip.get("law"), ip.get("slide_at_impact")
    if not law or not state:
        return {"impact": False}
    h0 = w["water_depth_m"]
    # the measured crest and height are summary.json's, of the gauges the grains never reach (waves.py); the
    # largest crest of every gauge before the grains reach it is kept beside: the impact zone's, where the slide's
    # front pushes the water up
    measured = ip["largest_gauge_crest"]
    arrived = [g | {"X": (g["x_m"] - entry) / h0} for g in w["gauges"] if "amplitude_m" in g]
    crest = next(g for g in arrived if g["x_m"] == measured["x_m"])
    near = max((g for g in arrived if np.interp(g["crest_s"], runout["t"], runout["front_x"]) < g["x_m"]),
               key=lambda g: g["amplitude_m"])
    seen = clear_of_grains(arrived)
    far = [g["amplitude_m"] / h0 / impulse.crest_decay(law["P"], g["X"]) for g in seen if 10 <= g["X"] <= 59]
    energy = _wave_energy(run, w, crest, scene)
    kinetic = 0.5 * state["mass_kg"] * state["velocity_m_s"] ** 2
    front = ip.get("law_at_front_arrival") or law
    return {"F": law["F"], "S": law["S"], "M": law["M"], "P": law["P"], "outside_range": "; ".join(law["outside"]),
            "P_at_front_arrival": front["P"],
            "law_crest": law["crest"], "law_height": law["height"], "law_location": law["location"],
            "law_wave_type": law["wave_type"],
            "crest_over_h": measured["crest_over_h"], "crest_at_x_over_h": measured["at_x_over_h"],
            "crest_over_law": measured["over_law"],
            "impact_zone_crest_over_law": near["amplitude_m"] / h0 / law["crest"], "impact_zone_crest_at_x_over_h": near["X"],
            "gauges_reached_by_grains": sum(g["grains_reached"] for g in w["gauges"]),
            "height_over_h": measured.get("height_over_h", math.nan),
            "height_over_law": measured.get("height_over_law", math.nan),
            "crest_share_of_height": crest["amplitude_m"] / crest["height_m"] if "height_m" in crest else math.nan,
            "decay_over_law": float(np.mean(far)) if far else math.nan,
            "crests_over_h": " ".join(f"{g['X']:g}:{g['amplitude_m'] / h0:.3f}" for g in seen),
            "slide_kinetic_energy_J": kinetic, "wave_energy_J": energy,
            "wave_energy_share": energy / kinetic if kinetic > 0 else math.nan,
            "froude_front": w.get("froude_front"),
            "water_volume_max_departure": ((s.get("fluid") or {}).get("water_volume") or {}).get("max_relative_departure")}


def _wave_energy(run: Path, w: dict, crest: dict, scene) -> float:
    """The energy of the wave train passing the gauge of the largest crest [J], from the leading wave's
    arrival to the time its reflection from the end wall can be back, at the crests' measured speed."""
    levels = pd.read_csv(run / "waves.csv")
    k = next(i for i, g in enumerate(w["gauges"]) if g["x_m"] == crest["x_m"])
    geometry, fluid = scene.geometry, scene.fluid
    speed = w.get("crest_speed_m_s")
    if not isinstance(speed, (int, float)) or not math.isfinite(speed):
        speed = math.sqrt(G * (w["water_depth_m"] + crest["amplitude_m"]))
    t, eta = levels["t"].to_numpy(), levels[f"eta_{k}"].to_numpy()
    inside = (t >= crest["arrival_s"]) & (t <= crest["arrival_s"] + 2 * (geometry.tank_length - crest["x_m"])
                                          / math.sqrt(G * w["water_depth_m"]))
    return impulse.wave_train_energy(t[inside], eta[inside], speed, fluid.water_density, geometry.width)


def variant(r) -> str:
    """What a run changes against the checks' slides: '' (none), 'cells of 2.5 mm' or a VARIANTS name."""
    for key, name in VARIANTS.items():
        if key in r and pd.notna(r[key]):
            return name
    return "" if "fluid.cell" in r and r["fluid.cell"] == FINE else f"cells of {1e3 * COARSE:g} mm"


def main_points(table: pd.DataFrame) -> pd.Series:
    """The slides of the checks: 0.8 mm beads in water on the fine cells."""
    return table.apply(variant, axis=1) == "" if len(table) else pd.Series(dtype=bool)


def _verdicts(table: pd.DataFrame) -> dict:
    done = table[(table["state"] == "done") & table["P"].notna()] if "P" in table else table.iloc[0:0]
    kinds = done.apply(variant, axis=1) if len(done) else pd.Series(dtype=str)
    plain = done[kinds == ""]
    inside = plain[plain["outside_range"].fillna("") == ""]
    coarse = done[kinds == f"cells of {1e3 * COARSE:g} mm"]
    variants = []
    for (_, r), kind in zip(done.iterrows(), kinds):
        if kind == "":
            continue
        against = plain if kind.startswith("cells") else coarse  # the fine cells' slide, or the same on the preset's
        twin = against[(against[SAME_SLIDE] == r[SAME_SLIDE]).all(axis=1)]
        if len(twin):
            t = twin.iloc[0]
            variants.append({"change": kind, "h_m": float(r["fluid.water_depth"]), "L_m": float(r["geometry.column_length"]),
                             "toe_m": float(r["geometry.slope_toe"])}
                            | {c: [float(t[c]), float(r[c])] for c in
                               ("P", "crest_over_h", "crest_over_law", "height_over_h", "height_over_law")})
    return {
        "points": int(len(plain)), "inside_range": int(len(inside)),
        "P_span": float(inside["P"].max() / inside["P"].min()) if len(inside) > 1 else None,
        "band": BAND,
        "crest_within_band": bool((abs(inside["crest_over_law"] - 1) <= BAND).all()) if len(inside) else None,
        "height_within_band": bool((abs(inside["height_over_law"] - 1) <= BAND).all()) if len(inside) else None,
        "P": [float(v) for v in inside["P"]],
        "crest_over_law": [float(v) for v in inside["crest_over_law"]],
        "height_over_law": [float(v) for v in inside["height_over_law"]],
        "crest_at_x_over_h": [float(v) for v in inside["crest_at_x_over_h"]],
        "law_location": [float(v) for v in inside["law_location"]],
        "wave_energy_share": [float(v) for v in inside["wave_energy_share"]],
        "variants_checked_then_changed": variants,
        "water_volume_max_departure": float(done["water_volume_max_departure"].max()) if len(done) else None,
        "grains_kept": bool(table["particles_conserved"].fillna(False).all()),
    }


def impulse_plot(path: Path, table: pd.DataFrame) -> None:
    from cfdemrun.post.plots import plt

    done = table[(table["state"] == "done")]
    if "P" in done:
        done = done[done["P"].notna()]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    span = np.geomspace(0.1, 4, 60)
    for ax, key, law, ylabel in ((axes[0], "crest_over_h", "crest", r"$a_M / h$ (largest crest)"),
                                 (axes[1], "height_over_h", "height", r"$H_M / h$ (largest crest to trough)")):
        curve = np.array([impulse.near_field(p)[law] for p in span])
        ax.plot(span, curve, "k-", lw=1, label=f"Heller & Hager 2010: {'4/9' if law == 'crest' else '5/9'} P^(4/5)")
        ax.fill_between(span, (1 - BAND) * curve, (1 + BAND) * curve, color="grey", alpha=0.2,
                        label=f"+-{100 * BAND:.0f} % (our band)")
        ax.axvspan(impulse.RANGE["P"][0], impulse.RANGE["P"][1], color="C2", alpha=0.05, label="the laws' range of P")
        if len(done):
            kinds = done.apply(variant, axis=1)
            for kind, (marker, fill) in {"": ("o", None), f"cells of {1e3 * COARSE:g} mm": ("o", "none"),
                                         "2 mm beads": ("s", "none"), "no surface tension": ("D", "none")}.items():
                one = done[kinds == kind]
                ax.plot(one["P"], one[key], marker, mfc=fill, color="C0" if kind == "" else None,
                        label=f"cfdemrun, 0.8 mm beads, {1e3 * FINE:g} mm cells" if kind == ""
                        else f"the same slides, {kind}" + (f" ({1e3 * COARSE:g} mm cells)" if kind in VARIANTS.values()
                                                           else ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"impulse product parameter $P = F S^{1/2} M^{1/4} \cos(6\alpha/7)^{1/2}$")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=6, loc="upper left")
    fig.suptitle("granular slides (45 deg) into still water against the impulse product laws", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
