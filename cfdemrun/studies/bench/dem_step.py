"""The DEM step: does the result converge as it shrinks, in each rolling resistance model? Three small
scenes to rest - the dry collapse (3 x 1.5 cm), the dry slide (2 cm on the 45 degree incline) and
the small submerged collapse (under 2.5 cm of water) - in `cdt` and `epsd`, at 0.4, 0.2 (the presets'),
0.1 and 0.05 Rayleigh times, SEEDS insertion seeds each, one rank a point, two at a time. The
submerged collapse exchanges with the fluid at the preset's interval in time at every DEM step (its
exchange every 10 steps at 0.2 becomes every 20 at 0.1), so that only the DEM step changes.

Per scene, model and step: the mean +- sd over the seeds of the final runout, the runout at T = 4,
8 and 12, the time of rest, the deposit's flank, the grains' mean speed at the end (what is left moving
once at rest) and the release's wall time. Per scene and model, the preset's step halved: the mean
runout's change at T = 8, 12 and at rest against max(2 sd, 3 %) (the sd pooled over both steps'
seeds), issue 40's criterion. Results: points.csv (every run), dem_step.csv (the tables of docs/physics.md),
halving.csv, dem_step.png.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from cfdemrun.errors import SceneError
from cfdemrun.families.granular.fluid_plan import AUTO_COUPLING_INTERVAL
from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import apply_sets

from ..sweep import RUN, resolve, run_points
from ..validate import checks
from ..validate.checks import _pyplot, _save
from ..validate.loose_dense import runout_at

QUIET_OUTPUTS = {"profiles_T": [0.0, 4.0], "velocity_T": [2.0], "forces_T": [2.0], "vtk": False, "plots": False}
SMALL_COLUMN = apply_sets({}, checks.SMALL_COLUMN)  # validate's small column as a sweep base's fields
# Each scene as a sweep's base (a preset and what differs from it), to rest.
SCENES = {
    "collapse": {"preset": "collapse", **SMALL_COLUMN, "outputs": QUIET_OUTPUTS, "end_T": "auto"},
    "slide": {"preset": "slide", "geometry": {"column_length": 0.02, "slope_toe": 0.05, "tank_length": 0.3},
              "numerics": {"settle_time": 0.12}, "outputs": {"vtk": False, "plots": False}, "end_T": "auto"},
    "collapse_submerged": {"preset": "collapse_submerged", **SMALL_COLUMN,
                           "fluid": {"tank_height": 0.04, "water_depth": 0.025}, "outputs": QUIET_OUTPUTS,
                           "end_T": "auto"},
}
ROLLING_MODELS = ("cdt", "epsd")
RAYLEIGH_FRACTIONS = (0.4, 0.2, 0.1, 0.05)
PRESET_FRACTION = 0.2
SEEDS = (5731, 1234, 98765)
RUNOUT_T = (4.0, 8.0, 12.0)
HALVED = ("runout_T8", "runout_T12", "final_runout")
COLUMNS = ["final_runout", "runout_T4", "runout_T8", "runout_T12", "time_of_rest_T", "deposit_angle_deg",
           "final_mean_speed_m_s", "release_wall_s"]


def points_params(scene: str) -> list[dict]:
    """Every point of one scene: model x step x seed; a coupled scene's exchange interval in DEM steps
    scaled with the step so that the exchange's interval in time stays the preset's."""
    interval = load_preset(SCENES[scene]["preset"]).get("fluid", {}).get("coupling_interval")
    if interval == "auto":  # in water: the DEM steps it comes to, scaled below as a number
        interval = AUTO_COUPLING_INTERVAL
    return [{"material.rolling_model": model, "numerics.seed": seed, "numerics.rayleigh_fraction": fraction}
            | ({"fluid.coupling_interval": round(interval * PRESET_FRACTION / fraction)} if interval else {})
            for model in ROLLING_MODELS for seed in SEEDS for fraction in RAYLEIGH_FRACTIONS]


def bench_dem_step(out: Path, jobs: int = 2, echo=print) -> tuple[pd.DataFrame, pd.DataFrame]:
    resolved = {scene: resolve(base, points_params(scene), 1) for scene, base in SCENES.items()}
    refused = [f"{scene} {p.label()}: {problem}" for scene, points in resolved.items() for p in points
               for problem in p.problems]
    if refused:
        raise SceneError(refused)
    records = []
    for scene, points in resolved.items():
        (out / scene).mkdir(parents=True, exist_ok=True)
        echo(f"{scene}: {len(points)} points")
        for p, status in zip(points, run_points(points, out / scene, 1, jobs, echo)):
            if status.get("state") not in ("done", "stale"):
                echo(f"  {scene} {p.label()}: {status.get('state')} ({status.get('error', '')})")
                continue
            records.append(point_row(scene, p.params, out / scene / p.key / RUN) | {"point": f"{scene}/{p.key}"})
    table = pd.DataFrame(records)
    table.to_csv(out / "points.csv", index=False)
    steps, halving = by_step(table), halved(table)
    steps.to_csv(out / "dem_step.csv", index=False)
    halving.to_csv(out / "halving.csv", index=False)
    _plot(out / "dem_step.png", steps)
    return steps, halving


def point_row(scene: str, params: dict, run: Path) -> dict:
    summary = json.loads((run / "summary.json").read_text())
    runout = pd.read_csv(run / "runout.csv")
    rest = summary["rest"]
    return {"scene": scene, "rolling_model": params["material.rolling_model"],
            "rayleigh_fraction": params["numerics.rayleigh_fraction"], "seed": params["numerics.seed"],
            "final_runout": summary["final_runout"],
            **{f"runout_T{T:g}": runout_at(runout, T) if runout["T"].iloc[-1] >= T else math.nan for T in RUNOUT_T},
            "at_rest": rest["at_rest"], "time_of_rest_T": rest["time_of_rest_T"] if rest["at_rest"] else math.nan,
            "deposit_angle_deg": summary["deposit_angle_deg"], "final_mean_speed_m_s": summary["final_mean_speed_m_s"],
            "release_wall_s": summary["timings_s"]["release"]}


def by_step(table: pd.DataFrame) -> pd.DataFrame:
    """One row per scene, model and step: each column's mean and sd over the seeds."""
    rows = []
    for (scene, model, fraction), runs in table.groupby(["scene", "rolling_model", "rayleigh_fraction"], sort=False):
        row = {"scene": scene, "rolling_model": model, "rayleigh_fraction": fraction, "seeds": len(runs),
               "at_rest": int(runs["at_rest"].sum())}
        for column in COLUMNS:
            row[column], row[f"{column}_sd"] = runs[column].mean(), runs[column].std()
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["scene", "rolling_model", "rayleigh_fraction"],
                                         ascending=[True, True, False])


def halved(table: pd.DataFrame) -> pd.DataFrame:
    """Per scene, model and HALVED quantity: the preset's step halved, the mean's change against
    max(2 sd, 3 %) of the preset's mean, the sd pooled over both steps' seeds (a quantity some run
    stopped before, at rest, is left out)."""
    rows = []
    for (scene, model), runs in table.groupby(["scene", "rolling_model"], sort=False):
        for quantity in HALVED:
            preset = runs[runs["rayleigh_fraction"] == PRESET_FRACTION][quantity]
            half = runs[runs["rayleigh_fraction"] == PRESET_FRACTION / 2][quantity]
            if preset.empty or half.empty or preset.isna().any() or half.isna().any():
                continue
            pooled = math.sqrt((preset.var() + half.var()) / 2)
            change = half.mean() - preset.mean()
            allowed = max(2 * pooled, 0.03 * preset.mean())
            rows.append({"scene": scene, "rolling_model": model, "quantity": quantity, "preset_mean": preset.mean(),
                         "halved_mean": half.mean(), "change": change, "change_pct": 100 * change / preset.mean(),
                         "pooled_sd": pooled, "allowed": allowed, "converged": abs(change) <= allowed})
    return pd.DataFrame(rows)


def _plot(path: Path, steps: pd.DataFrame) -> None:
    plt = _pyplot()
    scenes = list(SCENES)
    fig, axes = plt.subplots(1, len(scenes), figsize=(4 * len(scenes), 3.4))
    for ax, scene in zip(axes, scenes):
        for k, model in enumerate(ROLLING_MODELS):
            mine = steps[(steps["scene"] == scene) & (steps["rolling_model"] == model)]
            # the models side by side at each step, so that their bars do not cover each other
            ax.errorbar(mine["rayleigh_fraction"] * (0.96 + 0.08 * k), mine["final_runout"],
                        yerr=mine["final_runout_sd"], fmt="o-", color=f"C{k}", capsize=2, label=model)
        ax.axvline(PRESET_FRACTION, color="k", lw=0.5, ls=":")
        ax.set_xscale("log")
        ax.set_xticks(RAYLEIGH_FRACTIONS, [f"{f:g}" for f in RAYLEIGH_FRACTIONS])
        ax.minorticks_off()
        ax.set_xlabel("DEM step / Rayleigh time")
        ax.set_title(scene.replace("_", " "), fontsize=9)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("final runout (L - l0) / l0")
    _save(plt, fig, path)
