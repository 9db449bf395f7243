"""Minimal VTK writers for particles, readable by ParaView and pyvista: one PolyData (.vtp) per
snapshot, and a ParaView collection (.pvd) that makes them one time series."""
from __future__ import annotations

import base64
import os
import re
from pathlib import Path

import numpy as np


def _payload(values: np.ndarray, dtype: str) -> str:
    data = np.ascontiguousarray(values, dtype=dtype).tobytes()
    return base64.b64encode(np.array([len(data)], dtype="<u8").tobytes() + data).decode()


def _array(name: str, values: np.ndarray, components: int) -> str:
    return (f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{components}" '
            f'format="binary">{_payload(values, "<f8")}</DataArray>')


def _int_array(name: str, values: np.ndarray) -> str:
    return f'<DataArray type="Int64" Name="{name}" format="binary">{_payload(values, "<i8")}</DataArray>'


def write_particles(path: Path, frame: dict) -> None:
    """Points at particle centres, with radius, velocity, id, type and - where the dump has them
    (fx fy fz) - the total force on each particle as point data."""
    n = len(frame["x"])
    pts = np.column_stack([frame["x"], frame["y"], frame["z"]])
    arrays = [_array("radius", frame["radius"], 1),
              _array("velocity", np.column_stack([frame["vx"], frame["vy"], frame["vz"]]), 3),
              _int_array("id", frame["id"])]
    if "type" in frame:
        arrays.append(_int_array("type", frame["type"]))
    if "fx" in frame:
        arrays.append(_array("force", np.column_stack([frame["fx"], frame["fy"], frame["fz"]]), 3))
    conn = np.arange(n)
    newline = "\n"
    xml = f"""<?xml version="1.0"?>
<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<PolyData>
<Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">
<PointData Scalars="radius" Vectors="velocity">
{newline.join(arrays)}
</PointData>
<Points>
{_array("Points", pts, 3)}
</Points>
<Verts>
{_int_array("connectivity", conn)}
{_int_array("offsets", conn + 1)}
</Verts>
</Piece>
</PolyData>
</VTKFile>
"""
    Path(path).write_text(xml)


def write_series(path: Path, snapshots: list[tuple[float, Path]]) -> None:
    """A ParaView collection of the snapshots (time [s], file), in time order; the files are
    named relative to the collection, so the run directory can move."""
    rows = "\n".join(f'<DataSet timestep="{t:.9g}" group="" part="0" file="{os.path.relpath(f, Path(path).parent)}"/>'
                     for t, f in sorted(snapshots))
    Path(path).write_text(f"""<?xml version="1.0"?>
<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
<Collection>
{rows}
</Collection>
</VTKFile>
""")


def read_series(path: Path) -> dict[float, Path]:
    """The snapshots of a collection written by write_series: file by time [s]."""
    rows = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', Path(path).read_text())
    return {float(t): Path(path).parent / f for t, f in rows}
