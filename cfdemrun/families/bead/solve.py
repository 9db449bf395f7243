"""Runs a bead case: blockMesh, setFields, [decomposePar], cfdemSolverVOF, [reconstructPar].
Each application writes log.<application> in the case; the solver's log is watched line by line
(NaN, FOAM FATAL or a runaway Courant number stop it within one CFD step, exit code 3)."""
from __future__ import annotations

import os
from pathlib import Path

from cfdemrun.engines import openfoam
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.engines.process import mpi_command
from cfdemrun.errors import RunError

from .plan import BeadPlan

SOLVER_LOG = "log.cfdemSolverVOF"


def mesh_and_fill(plan: BeadPlan, case: Path) -> dict[str, float]:
    return openfoam.mesh_and_fill(case, plan.np)


def solve(plan: BeadPlan, case: Path, progress: bool = False) -> float:
    """cfdemSolverVOF from t = 0; its wall time [s]."""
    solver = solver_path()
    if not os.access(solver, os.X_OK):
        raise RunError(f"cfdemSolverVOF not built at {solver}: run 'scripts/build_solver.sh build'")
    argv = mpi_command(plan.np, [str(solver), "-parallel"]) if plan.np > 1 else ["stdbuf", "-oL", str(solver)]
    return openfoam.run_solver(argv, case, case / SOLVER_LOG, "cfdemSolverVOF", plan.end_time, progress)[0]


def reconstruct(plan: BeadPlan, case: Path) -> float:
    return openfoam.utility(case, ["reconstructPar", "-latestTime"]) if plan.np > 1 else 0.0
