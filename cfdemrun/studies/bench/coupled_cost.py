"""What each coupled preset's fluid costs: every preset that runs cfdemSolverVOF, on 2 ranks (the bead
scenes on 1, as the CLI runs them) to a short end, the solver's own phase times (postProcessing/timing.dat)
against its DEM's: the solver's time over its DEM phase, the fluid's own phases (alpha, U, p) and
the coupling's (locate, void fraction, forces, exchange, smoothing) as shares of the solver's time, and
the headline numbers at that end. `cost_row` reads any run directory, so that runs of older code (whose
timing.dat has no smoothing phase: it was inside forces and void fraction) go in the same table.
Results: coupled_cost.csv, coupled_cost.json.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cfdemrun.families.bead import stages as bead
from cfdemrun.families.bead.scene import build_scene as build_bead_scene
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.io.logs import read_timing
from cfdemrun.rundir import load_status
from cfdemrun.scenefile import apply_sets

RANKS = 2
# Each granular preset to a short end [T]: a slide takes about a minute and a half to T = 0.5 on 2 cores and
# longer per T as its mass spreads (the slide into water 68 min to T = 9), a collapse to T = 2 a minute; the
# collapse into water to its own end.
GRANULAR_END_T = {"collapse_submerged": 2.0, "slide_submerged": 0.5, "collapse_into_water": 7.0,
                  "slide_into_water": 0.5}
BEAD_PRESETS = ("settle", "suspension")
# No pictures, fields or maps: what is timed is the run.
QUIET = ["outputs.plots=false", "outputs.vtk=false", "outputs.profiles_T=[]", "outputs.velocity_T=[]",
         "outputs.forces_T=[]"]
COUPLING = ("locate", "voidFraction", "forces", "exchange", "smoothing")
FLUID = ("alpha", "U", "p")


def cost_row(preset: str, run: Path) -> dict:
    """One run's costs and headline numbers from its directory (status.json, summary.json, timing.dat)."""
    wall = load_status(run)["wall_time_s"]
    summary = json.loads((run / "summary.json").read_text())
    case = run / "cfd" if (run / "cfd").is_dir() else run
    timing = read_timing(case)
    total = timing["total_s"]
    row = {"preset": preset, "solver_wall_s": wall.get("release", wall.get("cfdemSolverVOF")),
           "solver_s": total, "DEM_s": timing["DEM_s"], "solver_over_DEM": total / timing["DEM_s"],
           "coupling_pct": 100 * sum(timing.get(f"{k}_s", 0.0) for k in COUPLING) / total,
           "smoothing_pct": 100 * timing["smoothing_s"] / total if "smoothing_s" in timing else None,
           "fluid_pct": 100 * sum(timing[f"{k}_s"] for k in FLUID) / total, "p_pct": 100 * timing["p_s"] / total}
    if "final_runout" in summary:
        row |= {"grains": summary["particles"]["final"], "cells": summary["fluid"]["cells"],
                "end_T": summary["end_T"], "runout_at_end": summary["final_runout"],
                "water_volume_departure": summary["fluid"]["water_volume"]["max_relative_departure"]}
        if "waves" in summary:
            row["A_over_h0"] = [g.get("A_over_h0") for g in summary["waves"]["gauges"]]
    else:  # a bead scene: its headline, its beads and its water
        for key in ("terminal_velocity_rel_error", "particles_last", "water_volume_max_rel_dev"):
            if key in summary:
                row[key] = summary[key]
    return row


def bench_coupled_cost(out: Path, echo=print) -> tuple[pd.DataFrame, dict]:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for preset, end_T in GRANULAR_END_T.items():
        echo(f"  {preset} to T = {end_T:g} on {RANKS} ranks")
        scene = build_scene(apply_sets(load_preset(preset), [f"end_T={end_T}", *QUIET]))
        granular.run(scene, out / preset, np=RANKS, force=True, progress=False)
        rows.append(cost_row(preset, out / preset))
    for preset in BEAD_PRESETS:
        echo(f"  {preset}")
        scene = build_bead_scene({"name": preset})
        bead.run(scene, out / preset, np=1, force=True, progress=False)
        rows.append(cost_row(preset, out / preset))
    table = pd.DataFrame(rows)
    table.to_csv(out / "coupled_cost.csv", index=False)
    info = {"ranks": {"granular": RANKS, "bead": 1}, "granular_end_T": GRANULAR_END_T, "rows": rows}
    (out / "coupled_cost.json").write_text(json.dumps(info, indent=2))
    return table, info
