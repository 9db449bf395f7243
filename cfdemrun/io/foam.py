"""The OpenFOAM outputs the scenes read: fields of the time directories (by foamlib: ASCII or
binary, plain or compressed), and the probes and volFieldValue tables of postProcessing/.

Those tables are not OpenFOAM dictionaries but whitespace tables with '#' headers (foamlib does
not read them); a resumed run adds a directory per start time, so they are joined in time order
with overlaps dropped.
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile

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


def field_file(path: Path) -> Path:
    """The field file as written: plain, or compressed (writeCompression on)."""
    path = Path(path)
    gz = path.with_name(path.name + ".gz")
    return gz if not path.exists() and gz.exists() else path


def field_roots(case: Path) -> list[Path]:
    """Where time directories live: the case, and each processor directory of a parallel run."""
    return [case, *sorted(case.glob("processor[0-9]*"))]


def time_directories(root: Path) -> dict[float, Path]:
    """The time directories of a case (or of one of its processor directories), by time [s]."""
    return {float(d.name): d for d in (root.iterdir() if root.is_dir() else []) if d.is_dir() and _is_number(d.name)}


def drop_times_after(case: Path, t: float) -> None:
    """Remove every time directory later than t, in the case and in its processor directories."""
    for root in field_roots(case):
        for time, d in time_directories(root).items():
            if time > t:
                shutil.rmtree(d)


def time_dirs(case: Path, field: str) -> dict[float, Path]:
    """Written times holding `field` in the (reconstructed) case."""
    return {t: d for t, d in time_directories(case).items() if field_file(d / field).exists()}


def _internal_field(path: Path, n_cells: int | None, width: int) -> np.ndarray:
    """The internalField of a volField file (ASCII or binary, plain or compressed), one row per cell."""
    path = field_file(path)
    try:
        values = np.asarray(FoamFieldFile(path).internal_field, dtype=float)
    except (OSError, ValueError, KeyError) as exc:
        raise ValueError(f"{path}: no readable internalField ({exc})") from None
    if values.ndim == (0 if width == 1 else 1):  # uniform
        if n_cells is None:
            raise ValueError(f"{path}: a uniform internalField, and the cell count is not known")
        values = np.broadcast_to(values, (n_cells,) if width == 1 else (n_cells, width)).copy()
    if n_cells is not None and values.shape[0] != n_cells:
        raise ValueError(f"{path}: {values.shape[0]} values for {n_cells} cells")
    return values


def read_internal_scalar(path: Path, n_cells: int | None = None) -> np.ndarray:
    """internalField of a volScalarField [n]."""
    return _internal_field(path, n_cells, 1)


def read_internal_vector(path: Path, n_cells: int | None = None) -> np.ndarray:
    """internalField of a volVectorField [n, 3]."""
    return _internal_field(path, n_cells, 3)
