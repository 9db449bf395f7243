"""``run(scene) -> Result`` for the bead scenes: validate, plan, render, mesh, cfdemSolverVOF,
report, in a run directory that follows cfdemrun.rundir's rules. --resume skips the stages that
finished (status.json); an interrupted solve starts again from t = 0 (a bead case takes seconds
to minutes, and its LIGGGHTS script writes no restart)."""
from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

from cfdemrun.errors import SceneError
from cfdemrun.io.foam import drop_times_after
from cfdemrun.rundir import Result, prepare_directory, running, save_status

from . import solve
from .case import STATS, TRAJECTORY, render_case
from .plan import BeadPlan, make_plan
from .report import report
from .scene import BeadScene


def run(scene: BeadScene, out: str | Path, np: int = 1, force: bool = False, resume: bool = False,
        progress: bool = True) -> Result:
    out = Path(out).resolve()
    plan = make_plan(scene, np)
    with running(out, plan.output_size()):  # held, and checked for room, from here to the report
        return _run(scene, plan, out, np, force, resume, progress)


def _run(scene: BeadScene, plan: BeadPlan, out: Path, np: int, force: bool, resume: bool, progress: bool) -> Result:
    status = prepare_directory(scene, out, force, resume)
    if status and status.get("np", np) != np:
        raise SceneError([f"--resume: this run used --np {status['np']}; resume it with the same"])
    status.setdefault("wall_time_s", {})
    status["np"] = np
    (out / "plan.json").write_text(json.dumps(plan.to_dict(), indent=2))
    if not status.get("meshed"):
        render_case(scene, plan, out)
        status["wall_time_s"].update(solve.mesh_and_fill(plan, out))
        status["meshed"] = True
        save_status(out, status)
    if not status.get("solved"):
        _clear_solution(out)
        status["state"] = "solving"
        save_status(out, status)
        status["wall_time_s"]["cfdemSolverVOF"] = solve.solve(plan, out, progress)
        if scene.name == "suspension":
            status["wall_time_s"]["reconstructPar"] = solve.reconstruct(plan, out)
        status["solved"] = True
        save_status(out, status)
    t0 = time.monotonic()
    summary = report(scene, plan, out)
    status["wall_time_s"]["post"] = time.monotonic() - t0
    summary["wall_s"] = status["wall_time_s"]
    summary["case"] = scene.model_dump(mode="json") | {"dt_cfd": scene.dt_cfd}
    status["state"] = "done"
    save_status(out, status)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return Result(out, summary)


def _clear_solution(case: Path) -> None:
    """What an interrupted solve left: time directories after 0 and the particles' track."""
    drop_times_after(case, 0.0)
    for name in (TRAJECTORY, STATS, "postProcessing"):
        path = case / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
