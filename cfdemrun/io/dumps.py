"""Readers of LIGGGHTS text output: dumps (custom and local, one frame per file) and 'fix print'
files, as numpy arrays."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from cfdemrun.errors import RunError


def read_frame(path: Path) -> tuple[int, dict[str, np.ndarray]]:
    """(timestep, {column: values}) of a one-frame dump written by dump/write_dump."""
    with open(path) as f:
        step, columns, n = None, None, 0
        while True:
            line = f.readline()
            if not line:
                raise ValueError(f"{path}: no ATOMS/ENTRIES section")
            if line.startswith("ITEM: TIMESTEP"):
                step = int(f.readline())
            elif line.startswith(("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ENTRIES")):
                n = int(f.readline())
            elif line.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")):
                columns = line.split()[2:]
                break
        data = np.loadtxt(f, ndmin=2) if n else np.zeros((0, len(columns)))
    if data.shape[0] != n:
        raise ValueError(f"{path}: expected {n} rows, found {data.shape[0]} (truncated file?)")
    return step, {c: data[:, i] for i, c in enumerate(columns)}


def frame_step(path: Path) -> int:
    """The timestep in a dump file's name (front_1200.txt: 1200; -1 if it has none)."""
    m = re.findall(r"\d+", path.stem)
    return int(m[-1]) if m else -1


def frames(directory: Path, pattern: str = "*.txt") -> list[Path]:
    """Dump files sorted by the integer timestep in their names (not as strings)."""
    return sorted(Path(directory).glob(pattern), key=frame_step)


def positions_at(directory: Path, step: int) -> np.ndarray:
    """The x, y, z columns of the newest dump in directory written at or before step."""
    path = [p for p in frames(directory) if frame_step(p) <= step][-1]
    _, cols = read_frame(path)
    return np.column_stack([cols["x"], cols["y"], cols["z"]])


def read_print_file(path: Path, what: str) -> np.ndarray:
    """The rows of a LIGGGHTS 'fix print' file ('#' header), one per step: a resumed or restarted
    print repeats steps, so the first row of each step is kept."""
    if not path.exists():
        raise RunError(f"no {what} at {path}; see {path.parent / 'log.liggghts'}")
    data = np.loadtxt(path, comments="#", ndmin=2)
    _, keep = np.unique(data[:, 0], return_index=True)
    return data[np.sort(keep)]
