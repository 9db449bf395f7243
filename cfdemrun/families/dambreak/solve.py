"""Runs the OpenFOAM chain of the dam break: blockMesh, setFields, [decomposePar], interFoam, [reconstructPar].

Each step goes through cfdemrun.engines.openfoam (log.<application> per step). interFoam's log has
no LIGGGHTS thermo lines, so its progress and divergence checks come from FoamLogWatch,
fed every log line.
"""
from __future__ import annotations

from pathlib import Path

from cfdemrun.engines import openfoam
from cfdemrun.engines.process import mpi_command
from cfdemrun.errors import RunError

from .plan import Plan


def mesh_and_fill(plan: Plan, case: Path) -> dict[str, float]:
    """blockMesh, setFields and (np > 1) decomposePar; wall times in s."""
    return openfoam.mesh_and_fill(case, plan.np)


def solve(plan: Plan, case: Path, show_progress: bool = True) -> float:
    """interFoam to the end time (from the latest written time); wall time in s."""
    argv = mpi_command(plan.np, ["interFoam", "-parallel"]) if plan.np > 1 else ["interFoam"]
    log = case / "log.interFoam"
    if log.exists():
        n = len(list(case.glob("log.interFoam.*"))) + 1
        log.rename(case / f"log.interFoam.{n}")
    wall, reached = openfoam.run_solver(argv, case, log, f"interFoam ({plan.n_cells} cells, np {plan.np})",
                                        plan.end_time, show_progress)
    if reached < plan.end_time * (1 - 1e-6):
        raise RunError(f"interFoam: ended at t = {reached:.6g} s before the end time {plan.end_time:.6g} s; log: {log}")
    return wall


def reconstruct(plan: Plan, case: Path) -> float:
    return openfoam.utility(case, ["reconstructPar", "-newTimes"]) if plan.np > 1 else 0.0
