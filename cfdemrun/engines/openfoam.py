"""OpenFOAM's own utilities where a reader needs them: the cell centres of a case."""
from __future__ import annotations

import re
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
    text = c_file.read_text()
    n = int(re.search(r"internalField\s+nonuniform\s+List<vector>\s*(\d+)", text).group(1))
    return read_internal_vector(c_file, n)
