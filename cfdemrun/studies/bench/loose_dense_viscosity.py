"""The loose / dense contrast from the inertial to the viscous regime: validate's loose_dense pair (the
small submerged column of free-rolling grains settled loose and dense) at 1, 10, 20 and 50 mPa s, SEEDS
insertion seeds each, to T = END_T, one rank a point, two points at a time. The CFD step shrinks with the viscosity so that
the pore pressure coupling number stays near the 0.03 below which the plan does not warn (water keeps
the preset's step).

Per viscosity: the Stokes number; per packing the ratio of the column's Darcy drainage speed to
sqrt(g h0) (summary.json's regime), the mean +- sd over the seeds of the runout at T = 4 and T = END_T
and of the floor's mean excess pore pressure over loose_dense's window; the loose / dense ratios.
Results: points.csv (every run), viscosity.csv (the table of docs/physics.md), viscosity.png.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import apply_sets

from ..sweep import RUN, refuse_bad, resolve, run_points
from ..validate.checks import NO_PICTURES, SMALL_SUBMERGED, _pyplot, _save
from ..validate.loose_dense import END_T, GRAINS, PACKINGS, floor_excess, floor_table, runout_at

# viscosity [Pa s] -> DEM steps per exchange (the CFD step is one exchange or two), the same for both
# packings: loose_dense's 5 at 20 mPa s (a pore pressure coupling number of 0.03 for the dense column)
# and at 10 mPa s, 2 at 50 mPa s (0.03); None: the preset's 'auto' (10 in water). 'auto' in the viscous
# liquids would give each packing its own (dense / loose: 6 / 10, 4 / 7 and 3 / 4 DEM steps).
VISCOSITIES = {0.001: None, 0.01: 5, 0.02: 5, 0.05: 2}
SEEDS = (5731, 1234)  # two: the sixteen runs took 14 min on the 2 cores (Dec 24)
RUNOUT_T = (4.0, END_T)


def bench_loose_dense_viscosity(out: Path, jobs: int = 2, echo=print) -> pd.DataFrame:
    base = apply_sets(load_preset("collapse_submerged"),
                      NO_PICTURES + SMALL_SUBMERGED + [f"end_T={END_T}", "outputs.velocity_T=[]",
                                                       "outputs.forces_T=[]"])
    params = [GRAINS | preparation | {"fluid.water_viscosity": mu, "numerics.seed": seed}
              | ({"fluid.coupling_interval": interval} if interval else {})
              for mu, interval in VISCOSITIES.items() for preparation in PACKINGS.values() for seed in SEEDS]
    points = resolve(base, params, 1)
    refuse_bad(points)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(points, out, 1, jobs, echo)
    kind_of = {preparation["numerics.settle_friction"]: kind for kind, preparation in PACKINGS.items()}
    records = []
    for p, status in zip(points, statuses):
        if status.get("state") not in ("done", "stale"):
            echo(f"  {p.label()}: {status.get('state')} ({status.get('error', '')})")
            continue
        run = out / p.key / RUN
        summary = json.loads((run / "summary.json").read_text())
        runout = pd.read_csv(run / "runout.csv")
        records.append({"viscosity_Pa_s": p.params["fluid.water_viscosity"],
                        "kind": kind_of[p.params["numerics.settle_friction"]], "seed": p.params["numerics.seed"],
                        "packing": summary["initial_packing_fraction"], "St": summary["regime"]["St"],
                        "drainage_over_sqrt_gh0": summary["regime"].get("drainage_over_sqrt_gh0"),
                        **{f"runout_T{T:g}": runout_at(runout, T) for T in RUNOUT_T},
                        "floor_excess_Pa": floor_excess(floor_table(run)), "point": p.key})
    table = pd.DataFrame(records)
    table.to_csv(out / "points.csv", index=False)
    summary = _by_viscosity(table)
    summary.to_csv(out / "viscosity.csv", index=False)
    _plot(out / "viscosity.png", summary)
    return summary


def _by_viscosity(table: pd.DataFrame) -> pd.DataFrame:
    """One row per viscosity: the regime, each packing's mean and sd over the seeds, the ratios."""
    rows = []
    for mu, runs in table.groupby("viscosity_Pa_s"):
        row = {"viscosity_mPa_s": 1e3 * mu, "St": runs["St"].mean(), "seeds": runs["seed"].nunique()}
        for kind in PACKINGS:
            mine = runs[runs["kind"] == kind]
            row[f"{kind}_packing"] = mine["packing"].mean()
            row[f"{kind}_drainage_over_sqrt_gh0"] = mine["drainage_over_sqrt_gh0"].mean()
            for column in [f"runout_T{T:g}" for T in RUNOUT_T] + ["floor_excess_Pa"]:
                row[f"{kind}_{column}"] = mine[column].mean()
                row[f"{kind}_{column}_sd"] = mine[column].std()
        for T in RUNOUT_T:
            row[f"ratio_T{T:g}"] = row[f"loose_runout_T{T:g}"] / row[f"dense_runout_T{T:g}"]
        rows.append(row)
    return pd.DataFrame(rows)


def _plot(path: Path, summary: pd.DataFrame) -> None:
    plt = _pyplot()
    fig, (ratio_ax, pore_ax) = plt.subplots(1, 2, figsize=(9, 3.6))
    for T in RUNOUT_T:
        ratio_ax.plot(summary["viscosity_mPa_s"], summary[f"ratio_T{T:g}"], "o-", label=f"T = {T:g}")
    ratio_ax.axhline(1, color="k", lw=0.6)
    ratio_ax.set_xscale("log")
    ratio_ax.set_xlabel("liquid viscosity [mPa s]")
    ratio_ax.set_ylabel("runout, loose / dense")
    ratio_ax.legend(fontsize=7)
    for k, kind in enumerate(PACKINGS):
        pore_ax.errorbar(summary["viscosity_mPa_s"], summary[f"{kind}_floor_excess_Pa"],
                         yerr=summary[f"{kind}_floor_excess_Pa_sd"], fmt="o-", color=f"C{k}", label=kind, capsize=2)
    pore_ax.axhline(0, color="k", lw=0.6)
    pore_ax.set_xscale("log")
    pore_ax.set_xlabel("liquid viscosity [mPa s]")
    pore_ax.set_ylabel("floor's excess pore pressure, T = 0-3 [Pa]")
    pore_ax.legend(fontsize=7)
    _save(plt, fig, path)
