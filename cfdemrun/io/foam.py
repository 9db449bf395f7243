"""A small reader of the OpenFOAM outputs the scenes need (ASCII, as the templates write them):
probes and volFieldValue tables, time directories, internal fields.

Probe and volFieldValue files are whitespace tables with '#' headers; a resumed run adds a
directory per start time, so those are joined in time order with overlaps dropped.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_PROBE = re.compile(r"^#\s*Probe\s+\d+\s+\(([^)]*)\)")


def _start_dirs(case: Path, name: str) -> list[Path]:
    root = case / "postProcessing" / name
    if not root.is_dir():
        return []
    return sorted((d for d in root.iterdir() if d.is_dir() and _is_number(d.name)), key=lambda d: float(d.name))


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _table(paths: list[Path]) -> np.ndarray:
    """Rows of numbers from several files, later files replacing the overlapping times."""
    parts = []
    for path in paths:
        rows = [line.split() for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
        if rows:
            parts.append(np.array(rows, dtype=float))
    if not parts:
        return np.empty((0, 0))
    out = parts[0]
    for nxt in parts[1:]:
        out = np.vstack([out[out[:, 0] < nxt[0, 0]], nxt])
    return out


def read_probes(case: Path, name: str, field: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, values[time, probe], locations[probe, 3]) of a scalar probes function object."""
    paths = [d / field for d in _start_dirs(case, name) if (d / field).exists()]
    if not paths:
        raise FileNotFoundError(f"no probe output postProcessing/{name}/*/{field} in {case}")
    locations = [tuple(float(v) for v in m.group(1).split())
                 for line in paths[0].read_text().splitlines() if (m := _PROBE.match(line))]
    data = _table(paths)
    return data[:, 0], data[:, 1:], np.array(locations)


def read_volume(case: Path, name: str = "waterVolume") -> tuple[np.ndarray, np.ndarray]:
    """(times, integral of alpha.water over the mesh [m3])."""
    paths = [d / "volFieldValue.dat" for d in _start_dirs(case, name) if (d / "volFieldValue.dat").exists()]
    data = _table(paths)
    if data.size == 0:
        raise FileNotFoundError(f"no postProcessing/{name}/*/volFieldValue.dat in {case}")
    return data[:, 0], data[:, 1]


def time_dirs(case: Path, field: str) -> dict[float, Path]:
    """Written times holding `field` in the (reconstructed) case."""
    return {float(d.name): d for d in case.iterdir() if d.is_dir() and _is_number(d.name) and (d / field).exists()}


def read_internal_scalar(path: Path, n_cells: int) -> np.ndarray:
    """internalField of an ASCII volScalarField, uniform or nonuniform."""
    text = path.read_text()
    m = re.search(r"internalField\s+uniform\s+([^;\s]+)\s*;", text)
    if m:
        return np.full(n_cells, float(m.group(1)))
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if not m:
        raise ValueError(f"{path}: no ASCII internalField")
    n = int(m.group(1))
    values = np.array(text[m.end():].split(")", 1)[0].split(), dtype=float)
    if n != n_cells or values.size != n:
        raise ValueError(f"{path}: {values.size} values for {n_cells} cells")
    return values


def read_internal_vector(path: Path, n_cells: int) -> np.ndarray:
    """internalField of an ASCII volVectorField [n, 3], uniform or nonuniform."""
    text = path.read_text()
    m = re.search(r"internalField\s+uniform\s+\(([^)]*)\)\s*;", text)
    if m:
        return np.tile(np.array(m.group(1).split(), dtype=float), (n_cells, 1))
    m = re.search(r"internalField\s+nonuniform\s+List<vector>\s*(\d+)\s*\(", text)
    if not m:
        raise ValueError(f"{path}: no ASCII internalField")
    body = text[m.end():].split("\n)", 1)[0]
    values = np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float).reshape(-1, 3)
    if values.shape[0] != n_cells:
        raise ValueError(f"{path}: {values.shape[0]} values for {n_cells} cells")
    return values
