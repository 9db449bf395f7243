"""Minimal VTK PolyData (.vtp) writer for particles, readable by ParaView and pyvista."""
from __future__ import annotations

import base64
from pathlib import Path

import numpy as np


def _array(name: str, values: np.ndarray, components: int) -> str:
    data = np.ascontiguousarray(values, dtype="<f8").tobytes()
    header = np.array([len(data)], dtype="<u8").tobytes()
    payload = base64.b64encode(header + data).decode()
    return (f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{components}" '
            f'format="binary">{payload}</DataArray>')


def write_particles(path: Path, frame: dict) -> None:
    """Points at particle centres, with radius, velocity and id as point data."""
    n = len(frame["x"])
    pts = np.column_stack([frame["x"], frame["y"], frame["z"]])
    vel = np.column_stack([frame["vx"], frame["vy"], frame["vz"]])
    conn = np.arange(n, dtype="<i8")
    def int_array(name, values):
        data = np.ascontiguousarray(values, dtype="<i8").tobytes()
        payload = base64.b64encode(np.array([len(data)], dtype="<u8").tobytes() + data).decode()
        return f'<DataArray type="Int64" Name="{name}" format="binary">{payload}</DataArray>'
    xml = f"""<?xml version="1.0"?>
<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<PolyData>
<Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">
<PointData Scalars="radius" Vectors="velocity">
{_array("radius", frame["radius"], 1)}
{_array("velocity", vel, 3)}
{_array("id", frame["id"], 1)}
</PointData>
<Points>
{_array("Points", pts, 3)}
</Points>
<Verts>
{int_array("connectivity", conn)}
{int_array("offsets", conn + 1)}
</Verts>
</Piece>
</PolyData>
</VTKFile>
"""
    Path(path).write_text(xml)
