"""Accuracy against cost of the coupling: CFD cell and coupling interval on the small
submerged collapse (the tests' scene, ~2.4 k beads, 36 x 16 cells of 2.5 mm).

Every point runs serially, one at a time (honest timings). The error of a point is the RMS
difference of its runout curve from the finest point's (smallest cell, shortest interval)
over the whole run, and the difference of the final runouts; the recommendation is the
cheapest point within the tolerance. Results: bench.csv, pareto.csv, pareto.png, bench.json.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.errors import SceneError
from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import deep_merge

from .bench import finish_pareto_plot, pareto
from .sweep import RUN, resolve, run_points, summary_row

SMALL_SUBMERGED = {
    "geometry": {"column_length": 0.03, "column_height": 0.015, "tank_length": 0.09},
    "numerics": {"settle_time": 0.12},
    "fluid": {"tank_height": 0.04, "water_depth": 0.025},
    "end_T": 8.0,
    "outputs": {"profiles_T": [0.0, 4.0], "velocity_T": [2.0], "forces_T": [2.0], "vtk": False, "plots": False},
}
CELLS = (0.0025, 0.005)           # m: cell / particle 3.1 and 6.3
INTERVALS = (5, 10, 20, 40)       # DEM steps per exchange, one exchange per CFD step: 5e-5 .. 4e-4 s
EXCHANGES = (2, 4, 8)             # exchanges of 10 DEM steps per CFD step on 2.5 mm cells: 2e-4 .. 8e-4 s
KEYS = ["fluid.cell", "fluid.coupling_interval", "fluid.exchanges_per_cfd_step"]
COMPARED_T = (4.0, 8.0)           # runout compared with the finest point at these T, and at the end


def ladder() -> list[dict]:
    points = [{"fluid.cell": c, "fluid.coupling_interval": k, "fluid.exchanges_per_cfd_step": 1}
              for c in CELLS for k in INTERVALS]
    return points + [{"fluid.cell": CELLS[0], "fluid.coupling_interval": 10, "fluid.exchanges_per_cfd_step": e}
                     for e in EXCHANGES]


def _label(row) -> str:
    """DEM steps per exchange, x exchanges per CFD step when more than one."""
    k = int(row["fluid.exchanges_per_cfd_step"])
    return f"{int(row['fluid.coupling_interval'])}" + (f"x{k}" if k > 1 else "")


def curve_error(runout: pd.DataFrame, ref: pd.DataFrame) -> float:
    """RMS difference of two runout curves, on the reference's T samples."""
    return float(np.sqrt(np.mean((np.interp(ref["T"], runout["T"], runout["runout"]) - ref["runout"]) ** 2)))


def bench_submerged(out: Path, tolerance: float = 0.05, echo=print) -> tuple[pd.DataFrame, dict]:
    base = deep_merge(load_preset("collapse_submerged"), SMALL_SUBMERGED)
    points = []
    for p in resolve(base, ladder(), 1):
        if p.problems:  # e.g. the bed coupling number of long intervals on 2.5 mm cells
            echo(f"  {p.label()}: refused by the preflight, not run: {p.problems[0]}")
        else:
            points.append(p)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(points, out, 1, 1, echo)
    table = pd.DataFrame([summary_row(p, out / p.key, s) for p, s in zip(points, statuses)])
    done = table[table["state"] == "done"]
    if done.empty:
        raise SceneError([f"bench: no point finished; see {out}"])
    finest = done.sort_values(KEYS).iloc[0]
    ref_curve = pd.read_csv(out / finest["point"] / RUN / "runout.csv")
    errors, at_T = [], {T: [] for T in COMPARED_T}
    for _, row in table.iterrows():
        path = out / row["point"] / RUN / "runout.csv"
        curve = pd.read_csv(path) if path.exists() else None
        errors.append(curve_error(curve, ref_curve) if curve is not None else np.nan)
        for T in COMPARED_T:
            ref = float(np.interp(T, ref_curve["T"], ref_curve["runout"]))
            at_T[T].append(abs(float(np.interp(T, curve["T"], curve["runout"])) - ref) / ref
                           if curve is not None else np.nan)
    table["runout_curve_rmse"] = errors
    for T in COMPARED_T:
        table[f"runout_error_T{T:g}"] = at_T[T]
    table["runout_error"] = (table["final_runout"] - finest["final_runout"]).abs() / finest["final_runout"]
    table.to_csv(out / "bench.csv", index=False)
    front = pareto(table)
    front.to_csv(out / "pareto.csv", index=False)
    ok = table[(table["runout_error"] <= tolerance) & (table["state"] == "done")].sort_values("wall_time_s")
    info = {"reference": {"point": finest["point"], "cell": float(finest["fluid.cell"]),
                          "coupling_interval": int(finest["fluid.coupling_interval"]),
                          "exchanges_per_cfd_step": int(finest["fluid.exchanges_per_cfd_step"]),
                          "final_runout": float(finest["final_runout"])},
            "tolerance": tolerance,
            "recommended": None if ok.empty else {
                "point": ok.iloc[0]["point"], "cell": float(ok.iloc[0]["fluid.cell"]),
                "coupling_interval": int(ok.iloc[0]["fluid.coupling_interval"]),
                "exchanges_per_cfd_step": int(ok.iloc[0]["fluid.exchanges_per_cfd_step"]),
                "runout_error": float(ok.iloc[0]["runout_error"]), "wall_time_s": float(ok.iloc[0]["wall_time_s"])}}
    (out / "bench.json").write_text(json.dumps(info, indent=2))
    _plot(table, front, out / "pareto.png")
    return table, info


def _plot(table: pd.DataFrame, front: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for cell, sub in table.groupby("fluid.cell"):
        ax.scatter(sub["wall_time_s"], sub["runout_error"] * 100, label=f"cell {cell * 1e3:g} mm")
        for _, r in sub.iterrows():
            ax.annotate(_label(r), (r["wall_time_s"], r["runout_error"] * 100),
                        xytext=(3, 3), textcoords="offset points", fontsize=7)
    ax.plot(front["wall_time_s"], front["runout_error"] * 100, "k--", lw=0.8, label="Pareto front")
    finish_pareto_plot(fig, ax, "small submerged collapse: labels are DEM steps per exchange "
                                "(x exchanges per CFD step)", path)
