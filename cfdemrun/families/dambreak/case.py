"""Fills case_templates/openfoam/dambreak into a case directory (the only writer of case files)."""
from __future__ import annotations

from pathlib import Path

from cfdemrun.physics import G
from cfdemrun.templates import TEMPLATES, environment

from .plan import Plan
from .scene import DamBreakScene

TEMPLATE_DIR = "openfoam/dambreak"

# Corner order of a blockMesh hex (x, y, z offsets) and each side's face with an outward normal.
_CORNERS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
_SIDES = {"x-": (0, 4, 7, 3), "x+": (1, 2, 6, 5), "y-": (0, 1, 5, 4), "y+": (3, 7, 6, 2),
          "z-": (0, 3, 2, 1), "z+": (4, 5, 6, 7)}


def mesh_layout(scene: DamBreakScene, plan: Plan) -> dict:
    """Vertices, blocks (one per x-z tile) and the faces of each patch."""
    xs, ys, zs = plan.x.edges, plan.y.edges, plan.z.edges
    nx, ny = len(xs), len(ys)

    def vid(i, j, k):
        return i + nx * (j + ny * k)

    vertices = [(x, y, z) for z in zs for y in ys for x in xs]
    blocks, sides = [], {key: [] for key in _SIDES}
    last_i, last_k = len(xs) - 2, len(zs) - 2
    for k in range(len(zs) - 1):
        for i in range(len(xs) - 1):
            corners = [vid(i + a, b, k + c) for a, b, c in _CORNERS]
            blocks.append({"corners": corners, "cells": (plan.x.cells[i], plan.y.cells[0], plan.z.cells[k])})

            def face(side):
                return [corners[n] for n in _SIDES[side]]

            if i == 0:
                sides["x-"].append(face("x-"))
            if i == last_i:
                sides["x+"].append(face("x+"))
            if k == 0:
                sides["z-"].append(face("z-"))
            if k == last_k:
                sides["z+"].append(face("z+"))
            sides["y-"].append(face("y-"))
            sides["y+"].append(face("y+"))
    two_d = scene.tank.dims == "2d"
    open_top = scene.tank.top == "open"
    walls = sides["x-"] + sides["x+"] + sides["z-"] + ([] if open_top else sides["z+"])
    if not two_d:
        walls += sides["y-"] + sides["y+"]
    patches = [{"name": "walls", "type": "wall", "faces": walls}]
    if open_top:
        patches.append({"name": "atmosphere", "type": "patch", "faces": sides["z+"]})
    if two_d:
        patches.append({"name": "frontAndBack", "type": "empty", "faces": sides["y-"] + sides["y+"]})
    return {"vertices": vertices, "blocks": blocks, "patches": patches}


def context(scene: DamBreakScene, plan: Plan) -> dict:
    t, f, num = scene.tank, scene.fluids, scene.numerics
    return mesh_layout(scene, plan) | {
        "scene_name": scene.name,
        "two_d": t.dims == "2d",
        "open_top": t.top == "open",
        "water_box": [(-1.0, -1.0, -1.0), (t.column_length, plan.thickness + 1.0, t.column_height)],
        "np": plan.np,
        "decomposition": plan.decomposition["n"],
        "n_alpha_subcycles": num.n_alpha_subcycles,
        "n_alpha_corrections": num.n_alpha_corrections,
        "pressure_tolerance": num.pressure_tolerance,
        "c_alpha": num.c_alpha,
        "n_correctors": num.n_correctors,
        "momentum_predictor": num.momentum_predictor,
        "pressure_solver": num.pressure_solver,
        "ref_point": plan.ref_point,
        "end_time": plan.end_time,
        "delta_t0": plan.delta_t0,
        "write_interval": plan.write_interval,
        "max_courant": plan.max_courant,
        "max_alpha_courant": plan.max_alpha_courant,
        "max_delta_t": plan.max_delta_t,
        "sample_interval": plan.sample_interval,
        "pressure_points": plan.pressure_points,
        "level_points": [pt for col in plan.level_columns for pt in col["points"]],
        "floor_points": plan.floor_points,
        "profile_times": plan.profile_times,
        "gravity": (0.0, 0.0, -G),
        "water_nu": f.water_nu,
        "water_density": f.water_density,
        "air_nu": f.air_nu,
        "air_density": f.air_density,
        "sigma": f.surface_tension,
    }


def render_case(scene: DamBreakScene, plan: Plan, case: Path) -> list[Path]:
    """Writes system/, constant/ and 0/ of the case; returns the files written."""
    env = environment()
    ctx = context(scene, plan)
    root = TEMPLATES / TEMPLATE_DIR
    written = []
    for src in sorted(root.rglob("*.j2")):
        rel = src.relative_to(root)
        if rel.name.startswith("_") or (rel.name == "decomposeParDict.j2" and plan.np == 1):
            continue
        dest = case / rel.with_suffix("")
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(env.get_template(f"{TEMPLATE_DIR}/{rel.as_posix()}").render(ctx))
        written.append(dest)
    return written
