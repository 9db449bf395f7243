"""Several finished runs' runout curves on one plot (dry vs submerged, friction sweeps)."""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cfdemrun.errors import SceneError
from cfdemrun.post.plots import runout_compare_plot


def compare_runs(runs: list[Path], png: Path, labels: list[str]) -> pd.DataFrame:
    """Writes png and a CSV of the curves (label, T, runout); returns one row per run."""
    if labels and len(labels) != len(runs):
        raise SceneError([f"--label: {len(labels)} labels for {len(runs)} runs"])
    curves, rows = [], []
    for k, run in enumerate(runs):
        summary_file, runout_file = run / "summary.json", run / "runout.csv"
        if not summary_file.exists() or not runout_file.exists():
            raise SceneError([f"runs: {run} holds no finished run (summary.json and runout.csv)"])
        summary = json.loads(summary_file.read_text())
        runout = pd.read_csv(runout_file)
        label = labels[k] if labels else summary["scene"]
        curves.append((label, runout))
        rows.append({"label": label, "run": str(run), "final_runout": summary["final_runout"],
                     "end_T": summary["end_T"], "kind": summary["kind"]})
    kinds = {r["kind"] for r in rows}
    ylabel = r"$(L - l_0) / l_0$" if kinds == {"collapse"} else r"$(l - l_g) / l_g$" if kinds == {"slide"} else "runout"
    png.parent.mkdir(parents=True, exist_ok=True)
    runout_compare_plot(png, curves, ylabel)
    pd.concat([c.assign(label=label)[["label", "T", "runout"]] for label, c in curves]).to_csv(
        png.with_suffix(".csv"), index=False)
    return pd.DataFrame(rows)
