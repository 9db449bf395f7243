"""Scenes and sweeps on a Slurm cluster: the same run directories as here, one job per scene and a
job array per sweep, each job running this cfdemrun with --resume so that a cancelled job
continues from its last restart when it is submitted again. A job warned of its time limit stops
its engines and submits its own next segment, which starts when it ends, as often as the run
needs; each segment is recorded in the run's status.json (``slurm_segments``) and in slurm.json.

Every submission is recorded in slurm.json (the scene's ``slurm/`` or the sweep's directory):
its job id and, for an array, which point each task runs. The state of a point is what its run
directory says (done, or failed with the error), else what Slurm says of its latest task.
"""
from __future__ import annotations

import json
import os
import shlex
import time
from pathlib import Path

import pandas as pd

from cfdemrun.claim import claim, recorded, refuse_if_held
from cfdemrun.engines import slurm
from cfdemrun.engines.slurm import ACTIVE, BatchOptions
from cfdemrun.errors import RunError, SceneError
from cfdemrun.pipeline import Family
from cfdemrun.rundir import load_status, prepare_directory, save_status

from .sweep import SUMMARY, Sweep, is_done, read_status, refuse_bad, resolve, summary_row, write_point

JOBS = "slurm.json"
SCENE_JOB_DIR = "slurm"  # inside a scene's run directory: job script, scene file, job logs


# ---- the record of submissions --------------------------------------------------------------
def _jobs(path: Path) -> list[dict]:
    try:
        return json.loads(path.read_text())["jobs"] if path.exists() else []
    except (json.JSONDecodeError, KeyError):
        return []


def _record(path: Path, job: str, **fields) -> None:
    jobs = _jobs(path) + [{"job": job, "submitted_unix": time.time(), **fields}]
    path.write_text(json.dumps({"jobs": jobs}, indent=2))


def _header(name: str, nranks: int, log: str, batch: BatchOptions, array: int | None = None) -> str:
    lines = ["#!/bin/bash", f"#SBATCH --job-name={shlex.quote('cfdemrun-' + name)}"]
    if array is not None:
        lines.append(f"#SBATCH --array=0-{array - 1}")
    lines += [f"#SBATCH --ntasks={nranks}", "#SBATCH --cpus-per-task=1", f"#SBATCH --output={log}",
              *batch.directives(),
              # warned ahead of its time limit, the job stops and chains its next segment
              f"#SBATCH --signal=B:{slurm.WARNING}@{batch.warning_lead_s()}",
              # cfdemrun starts 'mpirun -np N' itself, inside this allocation (OpenMPI takes its
              # slots from Slurm); an srun or mpirun around cfdemrun would start N copies of it.
              "set -euo pipefail"]
    return "\n".join(lines) + "\n"


def _refuse_bad(batch: BatchOptions) -> None:
    if batch.problems():
        raise SceneError(batch.problems())


# ---- the segments of a job that outlives its time limit -------------------------------------
def _progress(out: Path) -> list[str]:
    """What a later segment resumes from: the restarts (granular scenes) and the written times of
    the OpenFOAM cases (a dam break) in out."""
    marks = sorted(p.name for p in (out / "restart").glob("*"))
    for case in (out, out / "cfd"):
        marks += sorted(f"{case.name}/{d.name}" for d in case.glob("[0-9]*") if d.is_dir() and d.name != "0")
    return marks


def segment_ended(out: Path, job: str, ended: str, wall_s: float) -> list[dict]:
    """Record the segment this job ran into out/status.json ('done', 'failed', 'time limit'),
    with its wall time; returns every segment so far."""
    status = load_status(out)
    segments = status.get("slurm_segments", []) + [
        {"job": job, "ended": ended, "wall_s": wall_s, "ended_unix": time.time(), "progress": _progress(out)}]
    if status:
        save_status(out, status | {"slurm_segments": segments})
    return segments


def chain_at_time_limit(out: Path, job: str, wall_s: float) -> tuple[int, str]:
    """The job was warned of its time limit and its run stopped: record the segment and submit
    the next one, to start when this job ends (a scene's waits holding out as a queued job; a
    sweep's task is recorded as its point's latest). Returns the segments so far and the next
    job. A segment that ended by its limit with nothing new to resume from, twice in a row, is a
    time limit too short for the run to reach its next restart: RunError instead of a loop."""
    segments = segment_ended(out, job, "time limit", wall_s)
    before = [[]] + [s["progress"] for s in segments]  # what each segment started from
    idle = [s["ended"] == "time limit" and s["progress"] == start for s, start in zip(segments, before)]
    if idle[-2:] == [True, True]:
        raise RunError(f"Slurm job {job}: two segments in a row ended by the time limit before the run wrote "
                       f"anything to resume from; what was written is kept in {out}: submit it again with a "
                       "longer --time and --resume")
    task = os.environ.get("SLURM_ARRAY_TASK_ID")
    if task is None:
        with claim(out) as held:
            new = slurm.chain(job)
            held.leave = slurm.queued_record(new)
        _record(out / SCENE_JOB_DIR / JOBS, new, after=job)
    else:  # out is SWEEP/POINT/run
        new = slurm.chain(job)
        _record(out.parent.parent / JOBS, new, tasks={out.parent.name: int(task)}, after=job)
    return len(segments), new


# ---- one scene ------------------------------------------------------------------------------
def submit_scene(family: Family, scene, out: Path, nranks: int, force: bool, resume: bool,
                 batch: BatchOptions) -> tuple[str, Path]:
    """Claim the run directory here (the same claim and rules as a local run), then submit one job
    that runs the scene into it with --resume; the job is recorded in the claim file as queued
    until it starts and takes the claim itself. Returns the job id and its log."""
    _refuse_bad(batch)
    slurm.require()
    out = out.resolve()
    jobdir = out / SCENE_JOB_DIR
    queued = slurm.queued_line(out, recorded(out))  # a running job (or local run) is refused by the claim
    if queued:
        raise SceneError([queued])
    with claim(out) as held:
        if resume:
            if not (out / "scene.yaml").exists():
                raise SceneError([f"--resume: {out} holds no cfdemrun run (no scene.yaml)"])
        else:
            prepare_directory(scene, out, force, resume=False)
        jobdir.mkdir(exist_ok=True)
        scene_file = jobdir / "scene.yaml"
        scene_file.write_text(f"family: {family.name}\n" + scene.to_yaml())
        q = shlex.quote
        script = jobdir / "job.sbatch"
        script.write_text(_header(scene.name, nranks, q(str(jobdir)) + "/slurm-%j.out", batch)
                          + f"exec {slurm.cfdemrun_command()} run {q(str(scene_file))} --out {q(str(out))} "
                            f"--np {nranks} --resume\n")
        script.chmod(0o755)
        job = slurm.submit(script)
        held.leave = slurm.queued_record(job)
    _record(jobdir / JOBS, job, np=nranks)
    return job, jobdir / f"slurm-{job}.out"


# ---- a sweep --------------------------------------------------------------------------------
def _task_states(out: Path) -> tuple[dict[str, str], dict[str, str]]:
    """point key -> the Slurm task of the latest submission that ran it ('12_3'), and what Slurm
    says of those tasks."""
    tasks = {}
    for sub in _jobs(out / JOBS):  # a submission's tasks by order, a chained segment's by number
        tasks |= {key: f"{sub['job']}_{i}" for i, key in enumerate(sub.get("points", []))}
        tasks |= {key: f"{sub['job']}_{i}" for key, i in sub.get("tasks", {}).items()}
    return tasks, slurm.job_states(sorted({t.split("_")[0] for t in tasks.values()}))


def array_script(sweep: Sweep, out: Path, nranks: int, batch: BatchOptions,
                 skip: set[str] = frozenset()) -> tuple[Path, list[str]]:
    """The job array of the points neither done nor in ``skip``, one task per point, in
    ``out/sweep.sbatch``; returns the script and the points in task order."""
    _refuse_bad(batch)
    points = resolve(sweep.base, sweep.points, nranks)
    refuse_bad(points)
    out = out.resolve()
    refuse_if_held(out)  # a local sweep runs these points now
    dirs = [write_point(out, p) for p in points]
    todo = list(dict.fromkeys(d.name for d in dirs if not is_done(d) and d.name not in skip))
    script = out / "sweep.sbatch"
    if not todo:
        script.write_text("#!/bin/bash\n# every point of this sweep is done or queued\nexit 0\n")
        return script, todo
    q = shlex.quote
    script.write_text(
        _header(sweep.name, nranks, q(str(out)) + "/slurm-%A_%a.out", batch, array=len(todo))
        + f"# {len(todo)} point(s) of sweep {sweep.name}; task i runs point POINTS[i] into DIR/run\n"
        + f"POINTS=({' '.join(todo)})\n"
        + f"DIR={q(str(out))}/${{POINTS[$SLURM_ARRAY_TASK_ID]}}\n"
        + "RESUME=()\n"
        + 'if [ -f "$DIR/run/scene.yaml" ]; then RESUME=(--resume); fi\n'
        + f'exec {slurm.cfdemrun_command()} run "$DIR/params.yaml" --out "$DIR/run" --np {nranks} "${{RESUME[@]}}"\n')
    script.chmod(0o755)
    return script, todo


def submit_sweep(sweep: Sweep, out: Path, nranks: int, batch: BatchOptions) -> tuple[str | None, list[str], list[str]]:
    """Submit the points that are neither done nor queued or running; returns the job id (None
    when there was nothing to submit), the points submitted, and the points still queued."""
    _refuse_bad(batch)
    slurm.require()
    out.mkdir(parents=True, exist_ok=True)
    tasks, states = _task_states(out)
    queued = sorted(key for key, task in tasks.items() if states.get(task) in ACTIVE)
    script, todo = array_script(sweep, out, nranks, batch, skip=set(queued))
    if not todo:
        return None, todo, queued
    job = slurm.submit(script)
    _record(out / JOBS, job, points=todo, np=nranks)
    return job, todo, queued


def collect_sweep(sweep: Sweep, out: Path, nranks: int) -> pd.DataFrame:
    """Every point's state (done, pending, running, failed with its log, not submitted) as the
    sweep's table; written to summary.csv like a local sweep's."""
    points = resolve(sweep.base, sweep.points, nranks)
    refuse_bad(points)
    tasks, states = _task_states(out)
    rows = []
    for p in points:
        d = out / p.key
        status = dict(read_status(d))
        if not is_done(d):
            status |= _batch_state(out, status, tasks.get(p.key), states)
        # a batch point's status is its run's own (read_status), segments included
        rows.append(summary_row(p, d, status) | {"slurm_segments": len(status.get("slurm_segments", []))})
    table = pd.DataFrame(rows)
    table.to_csv(out / SUMMARY, index=False)
    return table


def _batch_state(out: Path, status: dict, task: str | None, states: dict[str, str]) -> dict:
    """The state of a point not done: queued or running as Slurm has it, or failed (the run's own
    error, else Slurm's final state) with the last line of the task's log."""
    if task is None:
        return {"state": "not submitted", "error": ""}
    state = states.get(task)
    if state in ACTIVE:
        return {"state": "running" if state != "PENDING" else "pending", "error": ""}
    log = out / f"slurm-{task}.out"
    why = status.get("error") or (f"Slurm {task} {state}" if state else f"Slurm {task} ended unfinished")
    tail = [line for line in log.read_text(errors="replace").splitlines() if line.strip()][-1:] if log.exists() else []
    return {"state": "failed", "error": f"{why}; log {log}" + (f": {tail[0].strip()}" if tail else "")}


def describe(table: pd.DataFrame) -> list[str]:
    """One line per point for the terminal: its key, state and, when failed, why."""
    return [f"  {r['point']}: {r['state']}" + (f" ({r['error']})" if r["state"] == "failed" and r["error"] else "")
            for _, r in table.iterrows()]

