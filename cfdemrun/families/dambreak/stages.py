"""``run(scene) -> Result`` for the dam break: validate, plan, render, run OpenFOAM, post, report.

The run directory follows cfdemrun.rundir's rules (prepare_directory: never overwritten
without --force; --resume continues interFoam from its latest written time).
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from cfdemrun.rundir import Result, load_status, prepare_directory, running, save_status

from . import case as render
from . import solve
from .plan import Plan, make_plan
from .report import report
from .scene import DamBreakScene

def run(scene: DamBreakScene, out: str | Path, np: int = 1, force: bool = False, resume: bool = False,
        progress: bool = True) -> Result:
    out = Path(out).resolve()
    plan = make_plan(scene, np)
    with running(out, plan.output_size()):  # held, and checked for room, from here to the report
        return _run(scene, plan, out, force, resume, progress)


def _run(scene: DamBreakScene, plan: Plan, out: Path, force: bool, resume: bool, progress: bool) -> Result:
    prepare_directory(scene, out, force, resume)
    status = load_status(out) if resume else {}
    status.setdefault("wall_time_s", {})
    (out / "plan.json").write_text(json.dumps(plan.to_dict(), indent=2))
    if not status.get("meshed"):
        render.render_case(scene, plan, out)
        status["wall_time_s"].update(solve.mesh_and_fill(plan, out))
        status["meshed"] = True
        save_status(out, status)
    if not status.get("solved"):
        status["state"] = "solving"
        save_status(out, status)
        wall = solve.solve(plan, out, progress)
        status["wall_time_s"]["interFoam"] = status["wall_time_s"].get("interFoam", 0.0) + wall
        status["wall_time_s"]["reconstructPar"] = solve.reconstruct(plan, out)
        status["solved"] = True
        save_status(out, status)
    t0 = time.monotonic()
    summary, tables = report(scene, plan, out)
    status["wall_time_s"]["post"] = time.monotonic() - t0
    status["state"] = "done"
    save_status(out, status)
    summary["timings_s"] = status["wall_time_s"]
    summary["wall_time_s"] = sum(status["wall_time_s"].values())
    summary["plan"] = {k: plan.to_dict()[k] for k in ("n_cells", "decomposition", "max_courant", "max_delta_t",
                                                       "estimated_steps", "end_time", "time_unit")}
    summary["warnings"] = plan.warnings
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return Result(out, summary, tables)
