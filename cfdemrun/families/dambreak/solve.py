"""Runs the OpenFOAM chain of the dam break: blockMesh, setFields, [decomposePar], interFoam, [reconstructPar].

Each step goes through cfdemrun.engines.process.run_engine (log file per step). interFoam's log has
no LIGGGHTS thermo lines, so its progress and divergence checks come from FoamLogWatch,
fed every log line.
"""
from __future__ import annotations

from pathlib import Path

from cfdemrun.engines.process import mpi_command, run_engine
from cfdemrun.engines.watch import FoamLogWatch
from cfdemrun.errors import RunError

from .plan import Plan


def _utility(argv: list[str], case: Path, name: str) -> float:
    return run_engine(argv, case, case / f"log.{name}", name, 1, show_progress=False)


def mesh_and_fill(plan: Plan, case: Path) -> dict[str, float]:
    """blockMesh, setFields and (np > 1) decomposePar; wall times in s."""
    walls = {"blockMesh": _utility(["blockMesh"], case, "blockMesh"),
             "setFields": _utility(["setFields"], case, "setFields")}
    if plan.np > 1:
        walls["decomposePar"] = _utility(["decomposePar", "-force"], case, "decomposePar")
    return walls


def solve(plan: Plan, case: Path, show_progress: bool = True) -> float:
    """interFoam to the end time (from the latest written time); wall time in s."""
    argv = mpi_command(plan.np, ["interFoam", "-parallel"]) if plan.np > 1 else ["interFoam"]
    log = case / "log.interFoam"
    if log.exists():
        n = len(list(case.glob("log.interFoam.*"))) + 1
        log.rename(case / f"log.interFoam.{n}")
    watch = FoamLogWatch(plan.end_time, f"interFoam ({plan.n_cells} cells, np {plan.np})", show_progress)
    try:
        wall = run_engine(argv, case, log, "interFoam", 1, on_line=watch.check, show_progress=False)
    finally:
        watch.close()
    if watch.time < plan.end_time * (1 - 1e-6):
        raise RunError(f"interFoam: ended at t = {watch.time:.6g} s before the end time {plan.end_time:.6g} s; log: {log}")
    return wall


def reconstruct(plan: Plan, case: Path) -> float:
    return _utility(["reconstructPar", "-newTimes"], case, "reconstructPar") if plan.np > 1 else 0.0
