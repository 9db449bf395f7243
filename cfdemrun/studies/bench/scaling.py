"""What a coupled step costs against the particle count: the submerged collapse at three sizes -
the bench's small column, the preset, and the preset four times as wide (about 2.5e3, 2.6e4 and
1.1e5 beads) - on 1 and 2 ranks, one run after the other, each released to T = SCALING_T.

A row is one run: the solver's seconds per phase (postProcessing/timing.dat) divided by the
exchanges it made, so the DEM's share is per exchange of couplingInterval DEM steps too, and the
ranks' peak resident memory (the solver's last lines). The cost growth is the slope of log(time
per exchange) against log(particles) between the sizes. Results: scaling.csv, scaling.json,
scaling.png. The solver is the one CFDEMRUN_SOLVER names, if set (to set builds side by side).
"""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pandas as pd

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.fluid_case import CFD_DIR
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.io.logs import peak_memory, read_timing
from cfdemrun.claim import claim
from cfdemrun.rundir import clear, load_status, save_status
from cfdemrun.scenefile import apply_sets, deep_merge

from .budget import SMALL

SCALING_T = 0.5
RANKS = (1, 2)
COUPLING_PHASES = ["locate", "voidFraction", "forces", "exchange", "smoothing"]
PHASES = ["DEM", *COUPLING_PHASES, "alpha", "U", "p"]
OUTPUTS = {"outputs": {"vtk": False, "plots": False, "profiles_T": [0.0], "velocity_T": [], "forces_T": []}}
# the preset's slab is 3 grains wide (periodic); 12 grains give four times the beads on the same mesh
SIZES = {
    "small": deep_merge(SMALL["collapse_submerged"], OUTPUTS),
    "default": OUTPUTS,
    "wide": deep_merge(OUTPUTS, {"geometry": {"width": 0.0096}}),
}


def scaling_scenes() -> dict:
    """name -> Scene, released to SCALING_T."""
    base = load_preset("collapse_submerged")
    return {name: build_scene(apply_sets(deep_merge(base, over), [f"end_T={SCALING_T:g}"]))
            for name, over in SIZES.items()}


def per_exchange(timing: dict, exchanges: int) -> dict:
    """Milliseconds per exchange of each solver phase and of the whole step."""
    row = {f"{p}_ms": 1e3 * timing[f"{p}_s"] / exchanges for p in PHASES}
    row["total_ms"] = 1e3 * timing["total_s"] / exchanges
    row["coupling_pct"] = sum(timing[f"{p}_pct"] for p in COUPLING_PHASES)
    return row


def growth(table: pd.DataFrame) -> dict:
    """Slope of log(total per exchange) over log(particles), between each pair of sizes, per rank count."""
    out = {}
    for n, sub in table.groupby("ranks"):
        sub = sub.sort_values("particles")
        slopes = [math.log(b.total_ms / a.total_ms) / math.log(b.particles / a.particles)
                  for a, b in zip(sub.itertuples(), sub.iloc[1:].itertuples())]
        out[int(n)] = slopes
    return out


def share_settled_column(settled: Path, run: Path) -> None:
    """Start `run` from the column `settled` settled, run with the same scene and rank count (the
    settle restart holds the release box, which the rank count shifts to balance the ranks)."""
    if run.exists():
        clear(run)  # all but the claim of this bench on it
    (run / "restart").mkdir(parents=True)
    shutil.copy2(settled / "scene.yaml", run / "scene.yaml")
    shutil.copy2(settled / "restart" / "settle.restart", run / "restart" / "settle.restart")
    wall = load_status(settled)["wall_time_s"]["settle"]
    save_status(run, {"wall_time_s": {"settle": wall}, "settle_done": True, "settled_in": str(settled)})


def bench_scaling(out: Path, echo=print, settled_from: Path | None = None) -> tuple[pd.DataFrame, dict]:
    """The runs and their table; with settled_from (an earlier bench's directory, e.g. of
    another solver build), every run starts from that bench's settled column of the same size
    and rank count (the wide column takes ~10 min to settle on one core)."""
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, scene in scaling_scenes().items():
        for n in RANKS:
            run = out / f"{name}_np{n}"
            plan = make_plan(scene, n)
            exchanges = plan.stages[1].steps // plan.fluid.coupling_interval
            echo(f"  {name}: submerged collapse to T = {SCALING_T:g} on {n} rank(s), {exchanges} exchanges")
            with claim(run):  # from before the shared column replaces what run holds
                if settled_from:
                    share_settled_column(settled_from / run.name, run)
                result = granular.run(scene, run, np=n, force=not settled_from, resume=bool(settled_from),
                                      progress=False)
            rows.append({"size": name, "ranks": n, "particles": result.summary["particles"]["final"],
                         "cells": int(math.prod(plan.fluid.cells)), "exchanges": exchanges,
                         "exchanges_per_cfd_step": plan.fluid.exchanges_per_cfd_step}
                        | per_exchange(read_timing(run / CFD_DIR), exchanges)
                        | peak_memory(run / "log.release"))
    table = pd.DataFrame(rows)
    table.to_csv(out / "scaling.csv", index=False)
    info = {"T": SCALING_T, "solver": str(solver_path()), "growth_exponent": growth(table),
            "speedup_2_ranks": {s: float(g.set_index("ranks").total_ms[1] / g.set_index("ranks").total_ms[2])
                                for s, g in table.groupby("size")},
            "rows": table.to_dict(orient="records")}
    (out / "scaling.json").write_text(json.dumps(info, indent=2))
    _plot(table, out / "scaling.png")
    return table, info


def _plot(table: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(RANKS), figsize=(5 * len(RANKS), 4), sharey=True)
    for ax, (n, sub) in zip(axes, table.groupby("ranks")):
        sub = sub.sort_values("particles")
        for col in ["total"] + PHASES:
            ax.plot(sub["particles"], sub[f"{col}_ms"], "k-o" if col == "total" else "-o", label=col,
                    lw=2 if col == "total" else 1, ms=3)
        ax.set(xscale="log", yscale="log", xlabel="particles", title=f"{n} rank(s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("wall time per exchange [ms]")
    axes[-1].legend(fontsize=7)
    fig.suptitle(f"submerged collapse, T = 0-{SCALING_T:g}: cost of a coupled step by phase")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
