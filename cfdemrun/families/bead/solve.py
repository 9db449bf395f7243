"""Runs a bead case: blockMesh, setFields, [decomposePar], cfdemSolverVOF, [reconstructPar].
Each application writes log.<application> in the case; the solver's log is watched line by line
(NaN, FOAM FATAL or a runaway Courant number stop it within one CFD step, exit code 3)."""
from __future__ import annotations

import os
from pathlib import Path

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.engines.process import mpi_command, run_engine
from cfdemrun.engines.watch import FoamLogWatch
from cfdemrun.errors import RunError

from .plan import BeadPlan

SOLVER_LOG = "log.cfdemSolverVOF"


def _tool(case: Path, name: str, argv: list[str]) -> float:
    return run_engine(argv, case, case / f"log.{name}", name, 1, show_progress=False)


def mesh_and_fill(plan: BeadPlan, case: Path) -> dict[str, float]:
    walls = {"blockMesh": _tool(case, "blockMesh", ["blockMesh"]), "setFields": _tool(case, "setFields", ["setFields"])}
    if plan.np > 1:
        walls["decomposePar"] = _tool(case, "decomposePar", ["decomposePar", "-force"])
    return walls


def solve(plan: BeadPlan, case: Path, progress: bool = False) -> float:
    """cfdemSolverVOF from t = 0; its wall time [s]."""
    solver = solver_path()
    if not os.access(solver, os.X_OK):
        raise RunError(f"cfdemSolverVOF not built at {solver}: run 'scripts/build_solver.sh build'")
    argv = mpi_command(plan.np, [str(solver), "-parallel"]) if plan.np > 1 else ["stdbuf", "-oL", str(solver)]
    watch = FoamLogWatch(plan.end_time, "cfdemSolverVOF", progress)
    try:
        return run_engine(argv, case, case / SOLVER_LOG, "cfdemSolverVOF", 1, on_line=watch.check,
                          show_progress=False)
    finally:
        watch.close()


def reconstruct(plan: BeadPlan, case: Path) -> float:
    return _tool(case, "reconstructPar", ["reconstructPar", "-latestTime"]) if plan.np > 1 else 0.0
