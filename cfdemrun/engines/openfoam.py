"""OpenFOAM's applications as the scenes run them: a utility or a solver in a case, each writing
log.<application> there; and the cell centres a reader needs."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from cfdemrun.io.foam import read_internal_vector

from .process import run_engine
from .watch import FoamLogWatch


def utility(case: Path, argv: list[str]) -> float:
    """One OpenFOAM utility in case, logged to log.<utility>; its wall time [s]."""
    return run_engine(argv, case, case / f"log.{argv[0]}", argv[0], 1, show_progress=False)


def mesh_and_fill(case: Path, nranks: int) -> dict[str, float]:
    """blockMesh, setFields and (more than one rank) decomposePar; wall times [s]."""
    walls = {"blockMesh": utility(case, ["blockMesh"]), "setFields": utility(case, ["setFields"])}
    if nranks > 1:
        walls["decomposePar"] = utility(case, ["decomposePar", "-force"])
    return walls


def run_solver(argv: list[str], case: Path, log: Path, label: str, end_time: float,
               progress: bool) -> tuple[float, float]:
    """A solver whose log FoamLogWatch follows (progress; NaN, FOAM FATAL or a runaway Courant
    number stop it within one step): (wall time [s], the last time it reached [s])."""
    watch = FoamLogWatch(end_time, label, progress)
    try:
        wall = run_engine(argv, case, log, label, 1, on_line=watch.check, show_progress=False)
    finally:
        watch.close()
    return wall, watch.time


def cell_centres(case: Path) -> np.ndarray:
    """[n, 3] cell centres, written once into 0/C by OpenFOAM's own function object."""
    c_file = case / "0" / "C"
    if not c_file.exists():
        run_engine(["postProcess", "-func", "writeCellCentres", "-time", "0"], case,
                   case / "log.writeCellCentres", "writeCellCentres", 1, show_progress=False)
    return read_internal_vector(c_file)
