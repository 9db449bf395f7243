"""The last pressure solve's tolerance (p_rghFinal) against the two checks of the suite that a looser
one failed (CI of Dec 24, at 1e-6): the packed column held under still water on 2 ranks (bench
static_bed's wet_2_ranks) and the small submerged collapse serially against 2 ranks (the suite's
test_serial_and_two_ranks_agree) at SEEDS insertion seeds, so that a tolerance's effect can be told
from one more draw of the releases' spread at round-off. Every run one after the other.

Per tolerance: the static bed's worst speeds from T = 2 and whether they pass; per seed, the front's
relative difference between 1 and 2 ranks at T = 8, the RMS of the two runout curves' difference over
the serial final runout (the suite's bounds: 5 % and 10 %), the final runouts and the solver's time.
Results: pressure_tolerance.csv (a row per pair), static_bed.csv (a row per tolerance),
pressure_tolerance.json.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.bed import bed_motion
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from ..validate.checks import SMALL_SUBMERGED
from .coupled_cost import QUIET, cost_row
from .static_bed import passes, static_bed_scene, worst_from

TOLERANCES = (1e-8, 1e-7, 1e-6)
SEEDS = (5731, 1234, 4242)
END_T = 8.0  # the suite's small submerged collapse
FRONT_BOUND, CURVE_BOUND = 0.05, 0.10  # the suite's bounds on the serial / 2-rank pair (3 and 5 % until Dec 25)


def bench_pressure_tolerance(out: Path, echo=print) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    out.mkdir(parents=True, exist_ok=True)
    pairs, beds = [], []
    for tolerance in TOLERANCES:
        setting = f"fluid.pressure_tolerance={tolerance}"
        echo(f"  p_rgh's last solve to {tolerance:g}: the static bed on 2 ranks")
        bed = out / f"static_bed_{tolerance:g}"
        granular.run(static_bed_scene(setting), bed, np=2, force=True, progress=False)
        worst = worst_from(bed_motion(bed))
        beds.append({"pressure_tolerance": tolerance, **worst, "passes": passes(worst)})
        for seed in SEEDS:
            runs = {}
            for nranks in (1, 2):
                echo(f"  p_rgh's last solve to {tolerance:g}: the small submerged collapse, seed {seed}, {nranks} rank(s)")
                sets = SMALL_SUBMERGED + QUIET + [f"end_T={END_T}", f"numerics.seed={seed}", setting]
                run = out / f"collapse_{tolerance:g}_{seed}_np{nranks}"
                granular.run(build_scene(apply_sets(load_preset("collapse_submerged"), sets)), run, np=nranks,
                             force=True, progress=False)
                runs[nranks] = run
            pairs.append({"pressure_tolerance": tolerance, "seed": seed, **_pair(runs[1], runs[2])})
    pair_table, bed_table = pd.DataFrame(pairs), pd.DataFrame(beds)
    pair_table.to_csv(out / "pressure_tolerance.csv", index=False)
    bed_table.to_csv(out / "static_bed.csv", index=False)
    means = pair_table.groupby("pressure_tolerance")[["front_difference", "curve_rms", "serial_final_runout",
                                                     "parallel_final_runout"]].agg(["mean", "std"])
    info = {"seeds": SEEDS, "end_T": END_T, "bounds": {"front": FRONT_BOUND, "curve_rms": CURVE_BOUND},
            "pairs": pair_table.to_dict("records"), "static_bed": bed_table.to_dict("records"),
            "means": {f"{k[0]} {k[1]}": v for k, v in means.to_dict().items()}}
    (out / "pressure_tolerance.json").write_text(json.dumps(info, indent=2, default=str))
    return pair_table, bed_table, info


def _pair(serial: Path, parallel: Path) -> dict:
    """The suite's two measures of a serial and a 2-rank release, and each one's solver time."""
    a, b = (pd.read_csv(run / "runout.csv") for run in (serial, parallel))
    return pair_measures(a, b) | {"serial_solver_s": cost_row("collapse_submerged", serial)["solver_s"],
                                  "parallel_solver_s": cost_row("collapse_submerged", parallel)["solver_s"]}


def pair_measures(a: pd.DataFrame, b: pd.DataFrame) -> dict:
    """Of runout tables a (serial) and b (2 ranks): the last front's relative difference, the RMS of b's
    runout curve (interpolated onto a's times) less a's over a's final runout, and both final runouts."""
    b_on_a = np.interp(a["T"], b["T"], b["runout"])
    return {"front_difference": float(b["front_x"].iloc[-1] / a["front_x"].iloc[-1] - 1),
            "curve_rms": float(np.sqrt(np.mean((b_on_a - a["runout"]) ** 2)) / a["runout"].iloc[-1]),
            "serial_final_runout": float(a["runout"].iloc[-1]), "parallel_final_runout": float(b["runout"].iloc[-1])}
