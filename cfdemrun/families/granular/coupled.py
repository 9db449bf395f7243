"""Submerged granular scenes (thesis 4.4.2, 4.4.3): the release stage run by cfdemSolverVOF.

The DEM settles the mass dry first (the dry scenes' settle stage, LIGGGHTS alone); then the
OpenFOAM case in <run>/cfd is meshed (blockMesh; for a slide, the cells under the incline are
removed with topoSet + subsetMesh), the water is filled in with setFields, and the coupled
solver runs LIGGGHTS as a library from the settled restart. The DEM writes its dumps into the
run directory exactly as a dry release does, so the dry post-processing applies unchanged.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.engines.openfoam import cell_centres, utility
from cfdemrun.engines.process import ThermoTail, Watch, mpi_command, run_engine
from cfdemrun.engines.watch import FoamLogWatch
from cfdemrun.errors import RunError
from cfdemrun.io.foam import drop_times_after, field_roots, time_directories
from cfdemrun.io.logs import reported_restarts, rest_state
from cfdemrun.physics import G
from cfdemrun.templates import environment, render_templates

from . import case as render
from . import fluid_plan
from .fluid_case import CFD_DIR, RECONSTRUCTED
from .plan import Plan
from .scene import Scene
from .shape import incline_height



def template_dirs(scene: Scene) -> list[str]:
    dirs = ["cfdem/granular"]
    if scene.fluid.turbulence == "kEpsilon":
        dirs.append("cfdem/granular_kepsilon")
    return dirs


def _solid_boxes(scene: Scene, plan: Plan) -> list[tuple[float, float, float]]:
    """One box per mesh column left of the toe, up to the incline at the column's centre:
    a cell whose centre lies under the incline is removed (a staircase of the 45 degree wall)."""
    faces = fluid_plan.x_faces(plan.fluid.x_blocks)
    boxes = []
    for x0, x1 in zip(faces[:-1], faces[1:]):
        x0, x1 = float(x0), float(x1)
        top = incline_height(scene, 0.5 * (x0 + x1))
        if top > 0:
            boxes.append((x0, x1, top))
    return boxes


def _blocks(plan: Plan, width: float, height: float) -> dict:
    """blockMeshDict's vertices, blocks and patch faces for the plan's blocks along x (one cell in
    y, the plan's cells in z). The vertex of edge k at y index j and z index l is 4 k + 2 l + j;
    every face is listed with its normal out of the mesh."""
    f = plan.fluid
    edges = [b[0] for b in f.x_blocks] + [f.x_blocks[-1][1]]
    vertices = [(x, y, z) for x in edges for z in (0.0, height) for y in (0.0, width)]

    def v(k, j, l):
        return 4 * k + 2 * l + j

    blocks, walls, atmosphere, sides = [], [], [], []
    for k, (_, _, n, expansion) in enumerate(f.x_blocks):
        blocks.append({"corners": [v(k, 0, 0), v(k + 1, 0, 0), v(k + 1, 1, 0), v(k, 1, 0),
                                   v(k, 0, 1), v(k + 1, 0, 1), v(k + 1, 1, 1), v(k, 1, 1)],
                       "cells": [n, 1, f.cells[2]], "grading": [expansion, 1, 1]})
        walls.append([v(k, 0, 0), v(k, 1, 0), v(k + 1, 1, 0), v(k + 1, 0, 0)])  # the floor
        atmosphere.append([v(k, 0, 1), v(k + 1, 0, 1), v(k + 1, 1, 1), v(k, 1, 1)])
        sides += [[v(k, 0, 0), v(k + 1, 0, 0), v(k + 1, 0, 1), v(k, 0, 1)],
                  [v(k, 1, 0), v(k, 1, 1), v(k + 1, 1, 1), v(k + 1, 1, 0)]]
    last = len(f.x_blocks)
    walls += [[v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)],  # the back wall, the end wall
              [v(last, 0, 0), v(last, 1, 0), v(last, 1, 1), v(last, 0, 1)]]
    return {"vertices": vertices, "blocks": blocks,
            "patches": [{"name": "walls", "type": "wall", "faces": walls},
                        {"name": "atmosphere", "type": "patch", "faces": atmosphere},
                        {"name": "frontAndBack", "type": "empty", "faces": sides}]}


def context(scene: Scene, plan: Plan) -> dict:
    fl, f, g = scene.fluid, plan.fluid, scene.geometry
    # Turbulence starts from 1 % intensity of the velocity scale, mixing length of a cell.
    k0 = 1.5 * (0.01 * f.velocity_scale) ** 2
    return {
        "mesh": _blocks(plan, g.width, fl.tank_height),
        "cells": list(f.cells),
        "water_depth": fl.water_depth,
        "water_x": list(f.water_x),
        "gauge_points": [pt for gauge in f.gauges for pt in gauge["points"]],
        "gauge_every_steps": f.gauge_every_steps,
        "pore_probe_points": [probe["point"] for probe in f.pore_probes],
        "end_time": f.end_time,
        "dt_cfd": f.dt,
        "write_interval": f.write_interval,
        "nranks": plan.np,
        "cfd_grid": list(f.grid),
        "water": {"rho": fl.water_density, "nu": fl.water_viscosity / fl.water_density},
        "air": {"rho": fl.air_density, "nu": fl.air_viscosity / fl.air_density},
        "sigma": fl.surface_tension,
        "gravity": G,
        "coupling_interval": f.coupling_interval,
        "stop_at_rest": plan.rest["stop"],
        "void_fraction_model": fl.void_fraction_model,
        "smoothing_radius": fluid_plan.BIG_PARTICLE_RADIUS_CELLS * f.cell,
        "drag_model": fl.drag,
        "face_drag": fl.face_drag,
        "pressure_solver": fl.pressure_solver,
        "pressure_tolerance": fl.pressure_tolerance,
        "void_fraction_min": fl.void_fraction_min,
        "smoothing_length": f.averaging["smoothing_length_m"],
        "smoothing_method": f.averaging["smoothing"],
        "void_fraction_relaxation_time": f.void_fraction_relaxation_time,
        "particle_density": scene.material.density,
        "gate": f.gate,
        "turbulence": fl.turbulence,
        "k_init": k0,
        "epsilon_init": 0.09 ** 0.75 * k0 ** 1.5 / f.cell,
        "solid_boxes": _solid_boxes(scene, plan) if g.kind == "slide" else [],
    }


def render_case(scene: Scene, plan: Plan, out: Path) -> Path:
    """The OpenFOAM case, the DEM script and its events in <out>/cfd."""
    case = out / CFD_DIR
    render_templates(template_dirs(scene), context(scene, plan), case)
    render.render_release(scene, plan, out, coupled_dir=case)
    (case / "case.foam").touch()  # ParaView opens the fluid fields from this file
    return case


def mesh_case(scene: Scene, plan: Plan, case: Path) -> dict:
    """blockMesh, (topoSet + subsetMesh), 0.orig -> 0, setFields, (decomposePar)."""
    walls: dict = {}
    walls["blockMesh"] = utility(case, ["blockMesh"])
    if scene.geometry.kind == "slide":
        walls["topoSet"] = utility(case, ["topoSet"])
        walls["subsetMesh"] = utility(case, ["subsetMesh", "fluid", "-patch", "walls", "-overwrite"])
    shutil.rmtree(case / "0", ignore_errors=True)
    shutil.copytree(case / "0.orig", case / "0")
    walls["setFields"] = utility(case, ["setFields"])
    if plan.np > 1:
        _align_decomposition(scene, plan, case)
        walls["decomposePar"] = utility(case, ["decomposePar", "-force"])
    return walls


def slab_ranks(plan: Plan, centres):
    """The DEM rank whose slab holds each cell centre, or None unless the release's DEM grid is
    slabs along one axis and every slab holds cells. LIGGGHTS numbers slabs from the low end,
    as decomposePar numbers processors, so CFD rank p then has the cells of DEM rank p."""
    import numpy as np

    release = plan.stages[1]
    axes = [a for a in range(3) if release.grid[a] > 1]
    if len(axes) != 1:
        return None
    a, n = axes[0], release.grid[axes[0]]
    lo, hi = release.box.lo[a], release.box.hi[a]
    ranks = np.clip(np.floor((centres[:, a] - lo) / ((hi - lo) / n)).astype(int), 0, n - 1)
    return ranks if len(np.unique(ranks)) == n else None


def even_out_far_cells(ranks, centres, axis: int):
    """The slab ranks with the cells at the mesh's two ends handed, whole layers across the slab
    axis, from a rank that holds more than an equal share to those that hold less.

    The DEM's slabs are cut to split the mass, not the tank: the default collapse into water's
    second slab held 13,920 of the 14,400 cells, so that one rank solved the fluid while the
    other waited (the fluid's phases on 2 ranks took as long as on 1). The far ends of a tank are
    where grains go last, if at all; a grain that does reach a handed layer is coupled through the
    particle map, as any grain whose stencil spans two ranks."""
    import numpy as np

    ranks = ranks.copy()
    n = int(ranks.max()) + 1
    target = len(ranks) / n
    coord = np.round(centres[:, axis], 12)
    layers = np.unique(coord)
    for ordered in (layers[::-1], layers):  # from the high end, then from the low end
        counts = np.bincount(ranks, minlength=n)
        donor = int(ranks[coord == ordered[0]][0])
        short = [r for r in range(n) if counts[r] < target]
        for layer in ordered:
            cells = coord == layer
            size = int(cells.sum())
            if not short or np.any(ranks[cells] != donor) or counts[donor] - size < target - size / 2:
                break
            ranks[cells] = short[0]
            counts[donor] -= size
            counts[short[0]] += size
            if counts[short[0]] >= target - size / 2:
                short.pop(0)
    return ranks


def _align_decomposition(scene: Scene, plan: Plan, case: Path) -> None:
    """Give each CFD rank the cells of its DEM slab (constant/cellDecomposition): a particle is
    then located and sampled on the rank that owns it, and the coupling's work is split as the
    DEM's is (by mass). Otherwise (the template's simple slabs of equal cell counts) the rank
    whose cells hold the grains would do all of it. The cells at the mesh's far ends even out the
    fluid's share (even_out_far_cells)."""
    centres = cell_centres(case)
    ranks = slab_ranks(plan, centres)
    if ranks is None:
        return
    ranks = even_out_far_cells(ranks, centres, next(a for a in range(3) if plan.stages[1].grid[a] > 1))
    body = "\n".join(str(r) for r in ranks)
    (case / "constant" / "cellDecomposition").write_text(
        'FoamFile { version 2.0; format ascii; class labelList; object cellDecomposition; }\n'
        f"{len(ranks)}\n(\n{body}\n)\n")
    template = environment().get_template("cfdem/granular/system/decomposeParDict.j2")
    (case / "system" / "decomposeParDict").write_text(
        template.render(context(scene, plan) | {"cell_decomposition": "cellDecomposition"}))


def run_release(scene: Scene, plan: Plan, out: Path, progress: bool, dem_watch: Watch,
                start_step: int = 0) -> dict:
    """Render, mesh and run the coupled release, or resume it from start_step (a DEM restart
    written together with the CFD fields); returns wall times [s] by step."""
    _solver_argv(plan)  # no solver: say so before meshing
    case, walls = prepare_release(scene, plan, out, start_step)
    walls["release"] = solve_release(plan, case, out / "log.release", progress, dem_watch)
    if plan.np > 1:
        walls["reconstructPar"] = utility(case, ["reconstructPar", "-newTimes", "-fields", RECONSTRUCTED])
    return walls


def _solver_argv(plan: Plan) -> list[str]:
    solver = solver_path()
    if not os.access(solver, os.X_OK):
        raise RunError(f"cfdemSolverVOF not built at {solver}: run 'make setup'")
    if plan.np > 1:
        return mpi_command(plan.np, [str(solver), "-parallel"])
    return ["stdbuf", "-oL", "-eL", str(solver)]


def prepare_release(scene: Scene, plan: Plan, out: Path, start_step: int = 0) -> tuple[Path, dict]:
    """The case ready for the solver: new (rendered and meshed) or cut back to start_step."""
    case = out / CFD_DIR
    if not start_step:
        shutil.rmtree(case, ignore_errors=True)
        case = render_case(scene, plan, out)
        return case, mesh_case(scene, plan, case)
    drop_times_after(case, start_step * plan.timestep + 0.5 * plan.fluid.dt)
    render_templates(template_dirs(scene), context(scene, plan), case)  # a later end (--resume extends)
    for old in (out / "log.release", case / "log.liggghts"):
        if old.exists():
            old.rename(old.with_name(f"{old.name}.until_{start_step}"))
    render.render_release(scene, plan, out, start_step, f"restart/release_{start_step}.restart", coupled_dir=case,
                          rest_state=rest_state(case / "log.liggghts", start_step))
    return case, {}


def solve_release(plan: Plan, case: Path, log: Path, progress: bool, dem_watch: Watch) -> float:
    """cfdemSolverVOF on a prepared case; returns its wall time [s]. The fluid log (NaN, FOAM
    FATAL, Courant blow-up) and, at every CFD step, the DEM's thermo lines (NaN, runaway
    kinetic energy) stop a diverging run within one coupling interval."""
    argv = _solver_argv(plan)
    fluid = FoamLogWatch(plan.fluid.end_time, "release (CFD-DEM)", progress)
    dem = ThermoTail(case / "log.liggghts", dem_watch)

    def on_line(line: str) -> str | None:
        return fluid.check(line) or (dem.check() if line.startswith("Time =") else None)

    try:
        return run_engine(argv, case, log, "release (CFD-DEM)", 1, on_line=on_line, show_progress=False)
    except RunError as exc:
        dem_error = _dem_error(case / "log.liggghts")
        if dem_error:
            raise RunError(f"release (CFD-DEM): LIGGGHTS stopped: {dem_error}; logs: {log}, "
                           f"{case / 'log.liggghts'}") from None
        raise exc
    finally:
        fluid.close()
        dem.close()


def resume_step(plan: Plan, out: Path) -> int:
    """Newest DEM step whose restart LIGGGHTS reported complete and whose CFD fields were
    written on every rank (0: none, start the release again from the settled column)."""
    case = out / CFD_DIR
    roots = field_roots(case)[1:] if plan.np > 1 else [case]
    if not roots or len(roots) != plan.np:
        return 0
    for step in reported_restarts(out, case / "log.liggghts"):
        t = step * plan.timestep
        if all(any(abs(time - t) < 0.5 * plan.fluid.dt for time in time_directories(r)) for r in roots):
            return step
    return 0


def _dem_error(log: Path) -> str:
    if not log.exists():
        return ""
    for line in log.read_text(errors="replace").splitlines():
        if line.startswith("ERROR"):
            return line.strip()
    return ""
