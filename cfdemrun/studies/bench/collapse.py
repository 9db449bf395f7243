"""Accuracy against cost: a ladder of DEM steps and stiffnesses on the small collapse.

Each point's final runout is compared with the finest point of the ladder (smallest step,
stiffest beads); repeats of one point with other insertion seeds measure the scatter that no
numerical setting can beat. The recommendation is the cheapest point whose error stays within
the stated tolerance (and is not hidden in that scatter). Results: bench.csv, pareto.csv,
pareto.png and bench.json.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import deep_merge

from ..sweep import refuse_bad, resolve, run_points, summary_row

# The small collapse of the tests (a = 0.5, ~2.7 k beads), stopped at T = 4 when it is at rest.
SMALL_COLLAPSE = {
    "geometry": {"column_length": 0.03, "column_height": 0.015, "tank_length": 0.09},
    "numerics": {"settle_time": 0.12},
    "end_T": 4.0,
    "outputs": {"profiles_T": [0.0, 2.0, 4.0], "velocity_T": [1.0, 2.0], "forces_T": [2.0],
                "vtk": False, "plots": False},
}
RAYLEIGH_FRACTIONS = (0.1, 0.2, 0.4, 0.7)
YOUNGS_MODULI = (5e6, 2e7)  # Pa; LIGGGHTS refuses less than 5e6 in SI units
SEEDS = (5731, 1234, 98765)  # repeats of the default point: the seed-to-seed scatter
DEFAULT_POINT = {"numerics.rayleigh_fraction": 0.2, "material.youngs_modulus": 5e6}


def ladder() -> list[dict]:
    pts = [{"numerics.rayleigh_fraction": rf, "material.youngs_modulus": e, "numerics.seed": SEEDS[0]}
           for e in YOUNGS_MODULI for rf in RAYLEIGH_FRACTIONS]
    pts += [{**DEFAULT_POINT, "numerics.seed": s} for s in SEEDS[1:]]
    return pts


def pareto(table: pd.DataFrame, cost: str = "wall_time_s", err: str = "runout_error") -> pd.DataFrame:
    """Points no other point beats on both cost and error, cheapest first."""
    t = table.dropna(subset=[cost, err]).sort_values([cost, err])
    front, best = [], float("inf")
    for idx, row in t.iterrows():
        if row[err] < best:
            front.append(idx)
            best = row[err]
    return t.loc[front]


def recommend(table: pd.DataFrame, tolerance: float) -> dict:
    ok = table[(table["runout_error"] <= tolerance) & (table["state"] == "done")]
    if ok.empty:
        return {"tolerance": tolerance, "point": None}
    row = ok.sort_values("wall_time_s").iloc[0]
    return {"tolerance": tolerance, "point": row["point"],
            "rayleigh_fraction": float(row["numerics.rayleigh_fraction"]),
            "youngs_modulus": float(row["material.youngs_modulus"]),
            "runout_error": float(row["runout_error"]), "wall_time_s": float(row["wall_time_s"])}


def bench_collapse(out: Path, tolerance: float = 0.05, jobs: int = 1, echo=print,
                   points: list[dict] | None = None) -> tuple[pd.DataFrame, dict]:
    """Run the ladder one point at a time (honest timings), then tabulate and plot."""
    base = deep_merge(load_preset("collapse"), SMALL_COLLAPSE)
    resolved = resolve(base, points or ladder(), 1)
    refuse_bad(resolved)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(resolved, out, 1, jobs, echo)
    table = pd.DataFrame([summary_row(p, out / p.key, s) for p, s in zip(resolved, statuses)])
    seed_col = "numerics.seed"
    ladder_rows = table[table[seed_col] == SEEDS[0]] if seed_col in table else table
    done = ladder_rows[ladder_rows["state"] == "done"]
    finest = done.sort_values(["numerics.rayleigh_fraction", "material.youngs_modulus"],
                              ascending=[True, False]).iloc[0]
    ref = float(finest["final_runout"])
    table["runout_error"] = (table["final_runout"] - ref).abs() / ref
    table["height_ratio_diff"] = (table["final_height_ratio"] - float(finest["final_height_ratio"])).abs()
    repeats = table[(table["numerics.rayleigh_fraction"] == DEFAULT_POINT["numerics.rayleigh_fraction"])
                    & (table["material.youngs_modulus"] == DEFAULT_POINT["material.youngs_modulus"])]
    scatter = float(repeats["final_runout"].std(ddof=1) / repeats["final_runout"].mean()) \
        if len(repeats) > 1 else float("nan")
    table.to_csv(out / "bench.csv", index=False)
    front = pareto(table[table[seed_col] == SEEDS[0]] if seed_col in table else table)
    front.to_csv(out / "pareto.csv", index=False)
    info = {"reference": {"point": finest["point"], "rayleigh_fraction": float(finest["numerics.rayleigh_fraction"]),
                          "youngs_modulus": float(finest["material.youngs_modulus"]), "final_runout": ref},
            "seed_scatter_rel": scatter, "seeds": list(SEEDS),
            "recommended": recommend(table[table[seed_col] == SEEDS[0]] if seed_col in table else table,
                                     max(tolerance, scatter if scatter == scatter else 0.0)),
            "tolerance_asked": tolerance}
    (out / "bench.json").write_text(json.dumps(info, indent=2))
    bench_plot(table, front, info, out / "pareto.png")
    return table, info


def bench_plot(table: pd.DataFrame, front: pd.DataFrame, info: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    repeat = table["numerics.seed"] != SEEDS[0]
    ax.scatter(table.loc[repeat, "wall_time_s"], table.loc[repeat, "runout_error"] * 100, facecolors="none",
               edgecolors="k", s=60, zorder=3, label="other insertion seed")
    for e, sub in table.groupby("material.youngs_modulus"):
        ax.scatter(sub["wall_time_s"], sub["runout_error"] * 100, label=f"E = {e:.0e} Pa", zorder=2)
        for _, r in sub.iterrows():
            ax.annotate(f"{r['numerics.rayleigh_fraction']:g}", (r["wall_time_s"], r["runout_error"] * 100),
                        xytext=(3, 3), textcoords="offset points", fontsize=7)
    ax.plot(front["wall_time_s"], front["runout_error"] * 100, "k--", lw=0.8, label="Pareto front")
    if info["seed_scatter_rel"] == info["seed_scatter_rel"]:
        ax.axhspan(0, info["seed_scatter_rel"] * 100, color="0.85", zorder=0,
                   label="seed-to-seed scatter (1 sd)")
    finish_pareto_plot(fig, ax, "small collapse: labels are DEM step / Rayleigh time", path)


def finish_pareto_plot(fig, ax, title: str, path: Path) -> None:
    """Axis labels of a run-time-against-error plot, legend, save and close."""
    import matplotlib.pyplot as plt

    ax.set_xlabel("wall time of the point [s] (1 core)")
    ax.set_ylabel("final runout error vs finest [%]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
