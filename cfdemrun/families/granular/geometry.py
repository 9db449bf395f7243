"""Walls, gate and insertion region of a scene, as LIGGGHTS commands and STL files."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .plan import Plan
from .scene import Scene
from .shape import gate_span, incline_height

def write_stl(path: Path, name: str, quads: list[list[tuple[float, float, float]]], max_edge: float) -> None:
    """ASCII STL of planar quads (corners in order), cut into strips no longer than max_edge.

    Small elements matter: LIGGGHTS bins mesh elements by their size over the whole domain,
    and elements much larger than a thin periodic slab break that binning (an "assertion
    failed" in region_neighbor_list at setup).
    """
    lines = [f"solid {name}"]
    for a, b, c, d in quads:
        a, b, c, d = (np.asarray(p, float) for p in (a, b, c, d))
        n = max(1, int(np.ceil(np.linalg.norm(d - a) / max_edge)))
        for k in range(n):
            s0, s1 = k / n, (k + 1) / n
            p0, p1 = a + s0 * (d - a), b + s0 * (c - b)
            p2, p3 = b + s1 * (c - b), a + s1 * (d - a)
            lines += _facets(p0, p1, p2, p3)
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n")


def _facets(a, b, c, d) -> list[str]:
    lines = []
    for tri in ((a, b, c), (a, c, d)):
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += [f"  vertex {x:.9g} {y:.9g} {z:.9g}" for x, y, z in tri]
        lines += [" endloop", "endfacet"]
    return lines


def _xz_quad(x0, z0, x1, z1, width):
    """A quad spanning the periodic width between the points (x0, z0) and (x1, z1)."""
    return [(x0, 0.0, z0), (x0, width, z0), (x1, width, z1), (x1, 0.0, z1)]


def write_meshes(scene: Scene, plan: Plan, case: Path) -> dict[str, str]:
    """STL files of the gate (and the incline of a slide); returns their paths by role."""
    g = scene.geometry
    w = g.width
    mesh = case / "mesh"
    mesh.mkdir(exist_ok=True)
    x_gate = g.column_length
    z_bottom, z_top = gate_span(scene)
    write_stl(mesh / "gate.stl", "gate", [_xz_quad(x_gate, z_bottom, x_gate, z_top, w)], w)
    lift = plan.gate_lift
    write_stl(mesh / "gate_raised.stl", "gate", [_xz_quad(x_gate, z_bottom + lift, x_gate, z_top + lift, w)], w)
    files = {"gate": "mesh/gate.stl", "gate_raised": "mesh/gate_raised.stl"}
    if g.kind == "slide":
        toe = g.slope_toe
        write_stl(mesh / "incline.stl", "incline", [_xz_quad(0.0, scene.slide_top, toe, 0.0, w)], w)
        # The settling box only reaches the gate: its incline must stay inside it.
        write_stl(mesh / "incline_settle.stl", "incline",
                  [_xz_quad(1e-6, incline_height(scene, 1e-6), x_gate - 1e-6, incline_height(scene, x_gate - 1e-6), w)], w)
        files.update(incline="mesh/incline.stl", incline_settle="mesh/incline_settle.stl")
    return files


def walls(scene: Scene, stage: str) -> list[dict]:
    """Plane walls of a stage (material 2; the closed gate, material 3, is a plane while settling)."""
    g = scene.geometry

    def plane(name, axis, pos, material=2):
        return {"name": name, "plane": axis, "pos": pos, "type": material}

    out = [plane("back", "xplane", 0.0)]
    if stage == "settle":
        if scene.closed_box:
            out.append(plane("end", "xplane", g.tank_length))
        else:
            out.append(plane("gate_closed", "xplane", g.column_length, material=3))
        if g.kind == "collapse":
            out.append(plane("floor", "zplane", 0.0))
        return out
    return out + [plane("floor", "zplane", 0.0), plane("end", "xplane", g.tank_length)]


def static_meshes(scene: Scene, stage: str, meshes: dict[str, str]) -> list[dict]:
    """Fixed mesh walls (the incline of a slide); LIGGGHTS takes all mesh walls in one fix."""
    if scene.geometry.kind != "slide":
        return []
    # Distinct ids per stage: LIGGGHTS restores a mesh from the restart by its fix id and
    # would otherwise keep the short settling incline for the release.
    if stage == "settle":
        return [{"name": "incline_settle_mesh", "stl": meshes["incline_settle"]}]
    return [{"name": "incline_mesh", "stl": meshes["incline"]}]


def fill_region(scene: Scene, plan: Plan) -> list[float]:
    """Block where particles are inserted loosely: above the column's footprint."""
    g, r = scene.geometry, scene.material.diameter / 2
    w = g.width
    if g.kind == "collapse":
        z0 = r
    else:
        z0 = scene.slide_top + r
    return [r * 1.01, g.column_length - r * 1.01, 0.0, w, z0, plan.fill_top]
