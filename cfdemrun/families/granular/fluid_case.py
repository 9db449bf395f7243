"""Where a submerged run keeps its fluid case (<run>/cfd), and what its time directories and
solver logs hold: written times, water volumes, steps that clipped the void fraction, grains
outside the fluid."""
from __future__ import annotations

import re
from pathlib import Path

from cfdemrun.io import logs
from cfdemrun.io.foam import field_file, time_directories

CFD_DIR = "cfd"
RECONSTRUCTED = "(alpha.water U voidfraction)"


def release_logs(out: Path) -> list[Path]:
    """The solver logs of the release in order: resumed parts first, then the current one."""
    return logs.log_parts(out / "log.release")


def clipped_steps(out: Path) -> int:
    """CFD steps in which the void fraction floor clipped particle volume."""
    return sum(log.read_text(errors="replace").count("Coupling: void fraction floor") for log in release_logs(out))


# The solver's line at every exchange that finds grains lying wholly outside the fluid cells (particleCloud.C:
# none of the void fraction model's points of the grain in a cell)
OUTSIDE_LINE = re.compile(r"Coupling: (\d+) particle\(s\) outside the CFD mesh")


def grains_outside(out: Path) -> dict:
    """Exchanges at which grains lay outside the fluid mesh, and the most at once. A slide's are its
    lowest grains on the incline in cells that the staircase cut out (31 to 58 of the small slide's
    1,062 on 2.5 mm cells, none on 1 mm; docs/physics.md, the slide's error budget): they feel no
    buoyancy and no drag, and the void fraction does not hold their volume."""
    counts = [int(n) for log in release_logs(out) for n in OUTSIDE_LINE.findall(log.read_text(errors="replace"))]
    return {"exchanges": len(counts), "max": max(counts, default=0)}


def water_volumes(out: Path) -> list[float]:
    """sum(eps alpha1 V) of every CFD step the solver reported, in order, over resumed parts."""
    return logs.water_volumes(release_logs(out))


def written_times(case: Path) -> dict[float, Path]:
    """Reconstructed time directories holding the fluid fields, by time [s]."""
    return dict(sorted((t, d) for t, d in time_directories(case).items() if field_file(d / "alpha.water").exists()))
