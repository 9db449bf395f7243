"""The granular scenes' stages, ``run(scene) -> Result``: settle the column (DEM), release it
(DEM alone, or coupled with the fluid by cfdemSolverVOF), report. The CLI is a thin layer over it."""
from __future__ import annotations

import json
import re
import shutil
import time
from pathlib import Path

from cfdemrun import disk, physics
from cfdemrun.engines import liggghts
from cfdemrun.engines.process import Watch, mpi_command, run_engine
from cfdemrun.errors import RunError, SceneError
from cfdemrun.io.dumps import positions_at
from cfdemrun.io.logs import latest_release_restart, rest_state, rest_step
from cfdemrun.rundir import Result, load_status, prepare_directory, running, save_status

from . import balance
from . import case as render
from . import coupled
from .fluid_case import CFD_DIR
from .plan import Plan, make_plan
from .report import report
from .scene import Scene


def claim_directory(scene: Scene, out: Path, force: bool, resume: bool) -> dict:
    """The run directory (cfdemrun.rundir), where --resume may also continue a run to a later end."""
    return prepare_directory(scene, out, force, resume, extend=_extend)


def _extend(scene: Scene, out: Path, scene_file: Path, changed: list[str]) -> dict:
    """--resume with a later end (end_T, or rest.max_T of end_T 'auto') and nothing else changed:
    the release goes on from its last restart; the scene run so far is kept as scene.yaml.until_T."""
    import yaml

    old = Scene.model_validate(yaml.safe_load(scene_file.read_text()))
    changed = [f for f in changed if f not in ("end_T", "rest.max_T")]
    if changed or old.stops_at_rest != scene.stops_at_rest or scene.last_T <= old.last_T:
        why = (f"it differs in {', '.join(changed)}" if changed else
               f"its end, T = {scene.last_T:g}, is not later than the run's T = {old.last_T:g}"
               if old.stops_at_rest == scene.stops_at_rest else "end_T 'auto' and a number do not mix")
        raise SceneError([f"--resume: the scene differs from the one run in {out}: {why} (only a later end_T "
                          "or rest.max_T continues a run); use --force to start it again"])
    status = load_status(out)
    scene_file.rename(out / f"scene.yaml.until_T{old.last_T:g}")
    scene_file.write_text(scene.to_yaml())
    status["release_done"] = False
    status.setdefault("extended", []).append({"from_T": old.last_T, "to_T": scene.last_T})
    save_status(out, status)
    return status


def run(scene: Scene, out: str | Path, np: int = 1, force: bool = False, resume: bool = False,
        progress: bool = True, regrid: bool | None = None) -> Result:
    """Validate, plan, render, run the engines the scene needs, post-process, report. regrid:
    whether a dry release re-chooses its processor grid at its restarts (None: the plan's rule)."""
    out = Path(out).resolve()
    plan = make_plan(scene, np, regrid)
    with running(out, plan.output_size()):  # held, and checked for room, from here to the report
        return _run(scene, plan, out, force, resume, progress)


def _run(scene: Scene, plan: Plan, out: Path, force: bool, resume: bool, progress: bool) -> Result:
    status = claim_directory(scene, out, force, resume)
    (out / "plan.json").write_text(json.dumps(plan.to_dict(), indent=2))
    status.setdefault("wall_time_s", {})
    _drop_forced_restarts(out)  # an earlier part's, killed with no cfdemrun left to drop them
    try:
        if "cfd" in plan.engines:
            _settle(scene, plan, out, status, progress)
            _run_coupled(scene, plan, out, status, progress)
        elif "dem" in plan.engines:
            _settle(scene, plan, out, status, progress)
            _run_dem(scene, plan, out, status, progress)
    finally:
        _drop_forced_restarts(out)
    t_post = time.monotonic()
    result = report(scene, plan, out, status)
    status["wall_time_s"]["post"] = time.monotonic() - t_post
    status["state"] = "done"
    save_status(out, status)
    result.summary["timings_s"] = status["wall_time_s"]
    (out / "summary.json").write_text(json.dumps(result.summary, indent=2))
    return result


def _drop_forced_restarts(out: Path) -> None:
    """LIGGGHTS answers its first SIGINT/SIGTERM by writing a restart of its own at its next
    output step (restart_forced_liggghts_<step>.data, as large as the grains' state) and ending
    there, 2.0 s later on the tiny collapse. A resume goes on from the release restarts its log
    reports complete, never from these, so they are nobody's output."""
    for forced in out.glob("restart_forced_liggghts_*.data"):
        forced.unlink(missing_ok=True)


def _max_kinetic_energy(scene: Scene, plan: Plan) -> float:
    """All the potential energy the inserted grains could ever release, doubled."""
    mass = plan.particles_inserted * scene.material.density * physics.sphere_volume(scene.material.diameter)
    return 2.0 * mass * physics.G * max(plan.fill_top, plan.stages[1].box.hi[2])


def _settle(scene: Scene, plan: Plan, out: Path, status: dict, progress: bool) -> None:
    """The DEM settling stage behind the closed gate (dry and submerged scenes alike)."""
    settle = plan.stages[0]
    watch = Watch(_max_kinetic_energy(scene, plan))
    (out / "restart").mkdir(exist_ok=True)
    if not status.get("settle_done"):
        status["state"] = "settling"
        save_status(out, status)
        script = render.render_settle(scene, plan, out)
        wall = run_engine(mpi_command(settle.grid[0] * settle.grid[1] * settle.grid[2],
                                      liggghts.command("-in", script.name)),
                          out, out / "log.settle", "settle (DEM)", settle.steps, watch=watch,
                          show_progress=progress, seconds_per_step=plan.timestep)
        status["wall_time_s"]["settle"] = wall
        status["settle_done"] = True
        save_status(out, status)


def _run_coupled(scene: Scene, plan: Plan, out: Path, status: dict, progress: bool) -> None:
    """The submerged release, run by cfdemSolverVOF; an interrupted one resumes from its newest
    DEM restart written with the CFD fields (or from the settled column)."""
    if status.get("release_done"):
        return
    start = 0
    if status.get("release_started"):
        if status.get("np") != plan.np:
            raise SceneError([f"--resume: this run's release used --np {status.get('np')}; resume it with the same"])
        start = coupled.resume_step(plan, out)
    if not start:
        for sub in ("front", "snapshots", "forces"):
            shutil.rmtree(out / sub, ignore_errors=True)
    status |= {"state": "releasing", "release_started": True, "np": plan.np}
    save_status(out, status)
    walls = coupled.run_release(scene, plan, out, progress, Watch(_max_kinetic_energy(scene, plan)), start)
    status["wall_time_s"]["release"] = status["wall_time_s"].get("release", 0.0) + walls.pop("release")
    status["wall_time_s"]["cfd_tools"] = status["wall_time_s"].get("cfd_tools", 0.0) + sum(walls.values())
    status["release_done"] = True
    save_status(out, status)
    last = f"release_{latest_release_restart(out, out / CFD_DIR / 'log.liggghts')}.restart"
    for old in (out / "restart").glob("release_*.restart"):
        if old.name != last:
            old.unlink()


def _run_dem(scene: Scene, plan: Plan, out: Path, status: dict, progress: bool) -> None:
    """The dry release, from the settled column or from its newest restart. With plan.regrid it
    runs in segments from restart to restart, each on the grid that shares the grains best where
    they are then (balance.py); else in one."""
    release = plan.stages[1]
    watch = Watch(_max_kinetic_energy(scene, plan))
    log = out / "log.release"
    done_step = latest_release_restart(out, log) if status.get("release_started") else 0
    if done_step >= release.steps or (status.get("release_started") and _stopped_at_rest(plan, log)):
        return
    status["state"] = "releasing"
    status["release_started"] = True
    save_status(out, status)
    ends = [ev.step for ev in plan.events if "restart" in ev.actions] if plan.regrid else [release.steps]
    segments = status.get("segments")  # a resumed release goes on on the grid it had
    grid = tuple(map(int, segments[-1]["grid"].split("x"))) if segments else tuple(release.grid)

    def prune(line: str) -> None:
        m = re.search(r"cfdemrun: restart written at step (\d+)", line)
        if m and not disk.short_of_reserve(out):
            drop_older_restarts(out, int(m.group(1)))

    while True:
        until = next(step for step in ends if step > done_step)
        last = None if until == release.steps else until  # a segment ends there, the release at its end
        segment = {"from_step": done_step, "grid": balance.grid_name(grid)}
        if done_step > 0:
            log.rename(out / f"log.release.until_{done_step}")
            if plan.regrid:
                grains = positions_at(out / "front", done_step)
                grid, bound, kept = balance.regrid(grains, release.box.lo, release.box.hi, grid, plan.cutoff)
                segment |= {"grid": balance.grid_name(grid), "speedup_bound": bound, "kept_grid_bound": kept}
            script = render.render_release(scene, plan, out, done_step, f"restart/release_{done_step}.restart",
                                           grid=grid, until_step=last,
                                           rest_state=rest_state(log, done_step))
        else:
            script = render.render_release(scene, plan, out, grid=grid, until_step=last)
        wall = run_engine(mpi_command(plan.np, liggghts.command("-in", script.name)),
                          out, log, "release (DEM)", release.steps, first_step=0, watch=watch,
                          on_line=prune, show_progress=progress, seconds_per_step=plan.timestep)
        status["wall_time_s"]["release"] = status["wall_time_s"].get("release", 0.0) + wall
        if plan.regrid:
            status.setdefault("segments", []).append(segment | {"to_step": until, "wall_s": wall})
        save_status(out, status)
        done_step = latest_release_restart(out, log)
        if done_step >= release.steps or _stopped_at_rest(plan, log):
            return
        if done_step < until:
            raise RunError(f"release: LIGGGHTS ended before {'the end time' if last is None else f'step {until}'}; "
                           f"log: {log}")


def drop_older_restarts(out: Path, step: int) -> None:
    """Delete the release restarts older than step's, which LIGGGHTS reported complete. Only the
    older ones: the log is read behind the engine, and a fast release had written its next
    restart by the time the line of the last was read; keeping only the reported one deleted
    both (the suite's stress test, Dec 24). Not while the disk is nearly full (the caller): the
    newest may have been cut short, and the run is about to be stopped."""
    for old in (out / "restart").glob("release_*.restart"):
        written = old.name[len("release_"):-len(".restart")]
        if written.isdigit() and int(written) < step:
            old.unlink()


def _stopped_at_rest(plan: Plan, log: Path) -> bool:
    """Whether the release ended early because the mass came to rest (end_T 'auto')."""
    return plan.rest["stop"] and rest_step(log) is not None
