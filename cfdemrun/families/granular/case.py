"""The granular scenes' LIGGGHTS scripts and meshes, rendered from case_templates/liggghts into a run
directory. Nothing else writes their case files."""
from __future__ import annotations

import os
from pathlib import Path

from cfdemrun.physics import G
from cfdemrun.templates import environment

from . import geometry
from .plan import Plan
from .scene import Scene
from .shape import gate_span


def _matrix(pp: float, pw: float, pg: float) -> str:
    """3x3 type-pair matrix: 1 particle, 2 walls, 3 gate (wall-gate pairs never meet)."""
    rows = [[pp, pw, pg], [pw, pw, pw], [pg, pw, pg]]
    return " ".join(f"{v:g}" for row in rows for v in row)


def _box(stage) -> list[float]:
    lo, hi = stage.box.lo, stage.box.hi
    return [lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]]


# Release events after which LIGGGHTS must set up again before it runs on: the gate's unfix, a
# restart (it re-sorts the atoms) and a contact dump (it recomputes the pair forces). After the
# others the run goes on with "pre no": a set-up is not free, it kicks a bed at rest (the same
# rule as cfdemSolverVOF's, coupling/demEngine.C).
NEEDS_SETUP = {"gate_stop", "restart", "forces"}


def gate_after_stop(meshes: dict[str, str], static_meshes: list[dict]) -> str:
    """The gate's mesh once it has stopped: none where it was the only mesh (it left the DEM,
    events.j2), else raised (LIGGGHTS allows one mesh wall fix: a slide's gate stays)."""
    return meshes["gate_raised"] if static_meshes else ""


def common_context(scene: Scene, plan: Plan) -> dict:
    m = scene.material
    # the contact law carries the rolling model in every stage where any stage has a coefficient: the
    # settling's may differ from the material's, and the restart holds each contact's rolling spring
    rolling = m.rolling_friction > 0 or bool(scene.numerics.settle_rolling_friction)
    return {
        "scene_name": scene.name,
        "skin": m.diameter * scene.numerics.skin_fraction,
        "youngs": m.youngs_modulus,
        "poisson": m.poisson_ratio,
        "restitution_matrix": _matrix(m.restitution, m.restitution, m.restitution),
        "friction_matrix": _matrix(m.friction_particle, m.friction_wall, m.friction_gate),
        "rolling": rolling,
        "rolling_friction": m.rolling_friction,
        "rolling_damping": m.rolling_damping if m.rolling_model == "epsd" and rolling else None,
        "contact_model": "model hertz tangential history" + (f" rolling_friction {m.rolling_model}" if rolling else ""),
        "dt": plan.timestep,
        "gravity": G,
        "thermo_every": max(1, int(round(0.005 / plan.timestep))),
    }


def render_settle(scene: Scene, plan: Plan, case: Path) -> Path:
    meshes = geometry.write_meshes(scene, plan, case)
    settle, release = plan.stages
    seed = scene.numerics.seed
    ctx = common_context(scene, plan) | {
        "walls": geometry.walls(scene, "settle"),
        "static_meshes": geometry.static_meshes(scene, "settle", meshes),
        "gate_stl": "",
        "grid": settle.grid,
        "box": _box(settle),
        "release_box": _box(release),
        "density": scene.material.density,
        "radius": scene.material.diameter / 2,
        "seed1": _prime_seed(seed, 1), "seed2": _prime_seed(seed, 2), "seed3": _prime_seed(seed, 3),
        "fill": geometry.fill_region(scene, plan),
        "inserted": plan.particles_inserted,
        "settle_steps": int(round(scene.numerics.settle_time / plan.timestep)),
        "relax_steps": settle.steps - int(round(scene.numerics.settle_time / plan.timestep)),
        "trim_height": plan.trim_height,
        "restart_out": "restart/settle.restart",
    }
    mu = plan.settle_friction
    ctx["release_friction_matrix"] = ctx["friction_matrix"] if mu is not None else ""
    # a contact law without the rolling model (every stage's coefficient 0) has no coefficient to switch
    ctx["settle_rolling_friction"] = scene.numerics.settle_rolling_friction if ctx["rolling"] else None
    if mu is not None:
        ctx["friction_matrix"] = _matrix(mu, mu, mu)
    return _write(case / "in.settle", environment().get_template("liggghts/in.settle.j2").render(ctx))


def render_release(scene: Scene, plan: Plan, case: Path, start_step: int = 0, restart_in: str | None = None,
                   coupled_dir: Path | None = None, grid=None, until_step: int | None = None,
                   rest_state: dict | None = None) -> Path:
    """The release script from step 0 (after settling) or resumed from a later restart.

    A dry release may run in segments (stages.py): until_step ends this one there (a restart
    event), on grid (else the plan's), and rest_state carries the rest check on (logs.rest_state).

    With coupled_dir (a submerged scene) the script goes there for cfdemSolverVOF, which runs
    the DEM as a library from that directory: no "run" commands, the events go to dem_events,
    and every path points back into the run directory.
    """
    meshes = geometry.write_meshes(scene, plan, case)
    release = plan.stages[1]
    events, previous, setup = [], start_step, True  # the first run after read_restart sets up
    for ev in plan.events:
        if ev.step <= start_step and start_step > 0:
            continue
        if until_step is not None and ev.step > until_step:
            break
        events.append({"step": ev.step, "delta": ev.step - previous, "actions": ev.actions, "setup": setup})
        setup = (setup and ev.step == previous) or bool(set(ev.actions) & NEEDS_SETUP)
        previous = ev.step
    gate_stop = plan.gate_stop_step()
    gate_moving = gate_stop is not None and start_step < gate_stop
    static_meshes = geometry.static_meshes(scene, "release", meshes)
    if scene.closed_box:
        gate_stl = ""
    elif gate_stop is None or gate_moving:
        gate_stl = meshes["gate"]
    else:  # resumed after the stop
        gate_stl = gate_after_stop(meshes, static_meshes)
    for sub in ("front", "snapshots", "forces", "restart"):
        (case / sub).mkdir(exist_ok=True)
    io = "" if coupled_dir is None else os.path.relpath(case, coupled_dir) + "/"
    ctx = common_context(scene, plan) | {
        "walls": geometry.walls(scene, "release"),
        "static_meshes": [m | {"stl": io + m["stl"]} for m in static_meshes],
        "grid": grid or release.grid,
        "resume": start_step > 0,
        "until_step": until_step,
        "rest_state": rest_state,
        "start_step": start_step,
        "restart_in": restart_in or "restart/settle.restart",
        "gate_moving": gate_moving,
        "gate_stl": io + gate_stl if gate_stl else "",
        "gate_speed": scene.gate.speed,
        "gate_leaves": not gate_after_stop(meshes, static_meshes),
        "gate_edge": gate_span(scene)[0] + plan.gate_lift,
        "front_every": plan.runout_every_steps,
        "events": events,
        "coupled": coupled_dir is not None,
        "rest": plan.rest,
        "coupling_interval": plan.fluid.coupling_interval if plan.fluid else 1,
        "io": io,
    }
    env = environment()
    if coupled_dir is not None:
        _write(coupled_dir / "dem_events", env.get_template("liggghts/dem_events.j2").render(ctx))
        return _write(coupled_dir / "in.liggghts", env.get_template("liggghts/in.release.j2").render(ctx))
    name = "in.release" if start_step == 0 else f"in.release.resume_{start_step}"
    return _write(case / name, env.get_template("liggghts/in.release.j2").render(ctx))


def _prime_seed(seed: int, k: int) -> int:
    """LIGGGHTS wants prime seeds above 10000: the k-th prime after a scene-derived start."""
    n = 10007 + (seed * 7919 + k * 104729) % 10_000_000
    while not _is_prime(n):
        n += 1
    return n


def _is_prime(n: int) -> bool:
    if n < 2 or n % 2 == 0:
        return n == 2
    f = 3
    while f * f <= n:
        if n % f == 0:
            return False
        f += 2
    return True


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
