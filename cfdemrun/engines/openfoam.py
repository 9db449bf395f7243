"""OpenFOAM's own utilities where a reader needs them: the cell centres of a case."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from cfdemrun.io.foam import read_internal_vector

from .process import run_engine


def cell_centres(case: Path) -> np.ndarray:
    """[n, 3] cell centres, written once into 0/C by OpenFOAM's own function object."""
    c_file = case / "0" / "C"
    if not c_file.exists():
        run_engine(["postProcess", "-func", "writeCellCentres", "-time", "0"], case,
                   case / "log.writeCellCentres", "writeCellCentres", 1, show_progress=False)
    return read_internal_vector(c_file)
