"""Where cfdemSolverVOF is: $CFDEMRUN_SOLVER, else the build of this checkout
(scripts/build_solver.sh build), else the first on PATH (an installed package)."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

CHECKOUT = Path(__file__).resolve().parents[2]  # the source tree, where cfdemrun/engines/ lies in one
CHECKOUT_BUILD = CHECKOUT / "build" / "bin" / "cfdemSolverVOF"


def solver_path() -> Path:
    if "CFDEMRUN_SOLVER" in os.environ:
        return Path(os.environ["CFDEMRUN_SOLVER"])
    if CHECKOUT_BUILD.exists():
        return CHECKOUT_BUILD
    on_path = shutil.which("cfdemSolverVOF")
    return Path(on_path) if on_path else CHECKOUT_BUILD
