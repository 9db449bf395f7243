"""Parameter sweeps over any scene family: one run directory per point, validated up front,
resumable, tabulated.

A sweep file holds ``base:`` (a scene mapping, optionally ``preset: NAME`` or ``family:``),
``grid:`` (``{dotted.key: [values]}``, crossed) and/or ``zip:`` (``{dotted.key: [values]}`` of
equal lengths walked together, or a list of such groups, each crossed with the rest). Each
point's directory is named by a short hash of what the user set - the base file's fields and the
point's values, each as the scene validated it - so a field added to a Scene with a default
renames no finished point. A rerun skips the points it finished (status.json state ``done``);
a finished point whose resolved scene differs from today's is reported as ``stale`` and kept,
rerun only on request. Every point is checked by the preflight (build + plan) before any is
launched.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path

import pandas as pd

import yaml

from cfdemrun.claim import claim, refuse_if_held
from cfdemrun.engines.process import PROGRESS_FILE, die_with_parent, stop_on_sigterm
from cfdemrun.errors import RunError, SceneError
from cfdemrun.pipeline import FAMILIES, Family, family_of, headline, load_scene_file
from cfdemrun.rundir import save_status
from cfdemrun.scenefile import changed_fields, coerce_numbers, deep_merge, leaves, read_yaml_file, value_at

from .progress import PROGRESS, StudyProgress

STATUS = "status.json"
PARAMS = "params.yaml"
RUN = "run"  # the run directory inside a point's directory
SUMMARY = "summary.csv"
GRANULAR = FAMILIES["granular"]


@dataclass
class Sweep:
    name: str
    base: dict          # the base scene as the user wrote it (preset: and family: included)
    points: list[dict]  # dotted key -> value, one mapping per point


@dataclass
class Point:
    """One resolved point: its parameters, its scene (None when refused) and the problems."""

    params: dict
    scene: object | None
    family: Family = GRANULAR
    key: str = ""
    problems: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def label(self) -> str:
        return f"point {self.key} ({', '.join(f'{k}={v}' for k, v in self.params.items())})"


# ---- the sweep file -------------------------------------------------------------------------
def expand(grid: dict | None = None, zipped: dict | list | None = None) -> list[dict]:
    """Cartesian product of ``grid`` with every zip group; a SceneError names a bad axis."""
    axes: list[list[dict]] = []
    problems = []
    for key, values in (grid or {}).items():
        if not isinstance(values, list) or not values:
            problems.append(f"grid.{key}: expected a non-empty list of values (got {values!r})")
            continue
        axes.append([{key: v} for v in values])
    groups = zipped if isinstance(zipped, list) else ([zipped] if zipped else [])
    for i, group in enumerate(groups):
        if not isinstance(group, dict) or not group:
            problems.append(f"zip[{i}]: expected a mapping of dotted keys to lists (got {group!r})")
            continue
        bad = [k for k, v in group.items() if not isinstance(v, list) or not v]
        lengths = {len(v) for v in group.values() if isinstance(v, list)}
        if bad:
            problems.append(f"zip.{bad[0]}: expected a non-empty list of values")
        elif len(lengths) != 1:
            problems.append(f"zip: lists of different lengths {sorted(lengths)} ({', '.join(group)})")
        else:
            axes.append([dict(zip(group, vals)) for vals in zip(*group.values())])
    keys = [k for axis in axes for k in axis[0]]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        problems.append(f"grid/zip: {dup[0]} is swept twice")
    if problems:
        raise SceneError(problems)
    if not axes:
        return [{}]
    return [{k: v for part in combo for k, v in part.items()} for combo in itertools.product(*axes)]


def load_sweep(path: str | Path) -> Sweep:
    path = Path(path)
    data = read_yaml_file(path, "sweep file") or {}
    if not isinstance(data, dict):
        raise SceneError([f"sweep file: {path} must hold a mapping with base: and grid:/zip:"])
    return sweep_from_dict(coerce_numbers(data), default_name=path.stem)


def sweep_from_dict(data: dict, default_name: str = "sweep") -> Sweep:
    unknown = sorted(set(data) - {"name", "base", "grid", "zip"})
    if unknown:
        raise SceneError([f"sweep: unknown key {k!r} (allowed: name, base, grid, zip)" for k in unknown])
    base = data.get("base") or {}
    if not isinstance(base, dict):
        raise SceneError(["base: expected a scene mapping"])
    family_of(base)  # an unknown family or preset is refused here, before any point
    if "grid" not in data and "zip" not in data:
        raise SceneError(["sweep: needs grid: and/or zip: (a single run is 'cfdemrun run')"])
    return Sweep(str(data.get("name") or default_name), base, expand(data.get("grid"), data.get("zip")))


def set_dotted(data: dict, params: dict) -> dict:
    for key, value in params.items():
        nested: dict = {}
        cursor = nested
        parts = str(key).split(".")
        for part in parts[:-1]:
            cursor = cursor.setdefault(part, {})
        cursor[parts[-1]] = value
        data = deep_merge(data, nested)
    return data


def point_key(family: Family, base: dict, params: dict, scene) -> str:
    """10 hex digits of SHA-1 over what the user set: the family, the preset, and each field the
    base file or the point gave, valued as the validated scene holds it (so 0.5, 0.50 and 5e-1
    are one point, and the order of keys does not matter)."""
    resolved = scene.model_dump(mode="json")
    user = {k: v for k, v in base.items() if k not in ("preset", "family")}
    chosen = {path: value_at(resolved, path, value) for path, value in [*leaves(user), *params.items()]}
    text = json.dumps({"family": family.name, "preset": base.get("preset"), "set": chosen},
                      sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha1(text.encode()).hexdigest()[:10]


def resolve(base: dict, params_list: list[dict], nranks: int) -> list[Point]:
    """The preflight of every point: scene validation and the plan's checks."""
    points = []
    for params in params_list:
        p = Point(params, None)
        try:
            p.family, data = family_of(set_dotted(base, params))
            p.scene = p.family.build(data)
            p.key = point_key(p.family, base, params, p.scene)
            p.warnings = getattr(p.family.plan(p.scene, nranks), "warnings", [])
        except SceneError as exc:
            p.problems = exc.problems
            p.key = p.key or hashlib.sha1(json.dumps(params, sort_keys=True, default=str).encode()).hexdigest()[:10]
        points.append(p)
    return points


def refuse_bad(points: list[Point]) -> None:
    lines = [f"{p.label()}: {problem}" for p in points for problem in p.problems]
    if lines:
        raise SceneError(lines)


# ---- status of a point's directory ----------------------------------------------------------
def _load_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text()) if path.exists() else {}
    except json.JSONDecodeError:
        return {}


def read_status(point_dir: Path) -> dict:
    """The sweep's own status.json; the run's own (in run/) where only a batch job ran the point."""
    own, run = _load_json(point_dir / STATUS), _load_json(point_dir / RUN / STATUS)
    if own.get("state") != "done" and run.get("state") == "done":
        return run
    return own or run


def is_done(point_dir: Path) -> bool:
    """Done by the sweep itself, or by a batch job that ran 'cfdemrun run' into run/."""
    return read_status(point_dir).get("state") == "done" and (point_dir / RUN / "summary.json").exists()


def _params_text(point: Point) -> str:
    return ("# " + json.dumps(point.params, default=str) + "\n" + f"family: {point.family.name}\n"
            + point.scene.to_yaml())


def write_point(out: Path, point: Point) -> Path:
    """The point's directory with params.yaml: the full scene, runnable by 'cfdemrun run'. A
    finished point's params.yaml stays as it was run."""
    d = out / point.key
    d.mkdir(parents=True, exist_ok=True)
    text = _params_text(point)
    if not is_done(d) and (not (d / PARAMS).exists() or (d / PARAMS).read_text() != text):
        (d / PARAMS).write_text(text)
    return d


def stale_fields(point_dir: Path, point: Point) -> list[str]:
    """The fields in which a finished point's scene differs from the scene it resolves to today
    (a default changed, or a field was added); empty if it is the same scene."""
    try:
        ran = yaml.safe_load((point_dir / PARAMS).read_text()) or {}
    except (OSError, yaml.YAMLError):
        return ["params.yaml"]
    ran.pop("family", None)
    today = point.scene.model_dump(mode="json")
    return changed_fields(ran, today)


# Set in a worker once its point was stopped: the pool has already handed the worker the next
# point (its call queue runs one ahead), which must not start - the sweep is stopping.
_stopping = False


def run_point(point_dir: str, nranks: int) -> dict:
    """Worker: the point's family runs its scene into <point>/run; the outcome goes to
    <point>/status.json. A point whose run directory another run holds is left to it (refused,
    its status untouched); SIGTERM (the sweep stopping) stops the point as Ctrl-C does, and no
    later point starts in this worker."""
    d = Path(point_dir)
    if _stopping:
        return {"state": "pending", "error": "the sweep stopped before this point started", "wall_time_s": 0.0}
    with stop_on_sigterm():
        try:
            with claim(d / RUN):
                return _run_point(d, nranks)
        except SceneError as exc:
            return {"state": "refused", "error": "; ".join(exc.problems), "error_type": "SceneError",
                    "wall_time_s": 0.0}


def _run_point(d: Path, nranks: int) -> dict:
    status = {"state": "running", "np": nranks, "started_unix": time.time()}
    save_status(d, status)
    (d / PROGRESS).unlink(missing_ok=True)
    os.environ[PROGRESS_FILE] = str(d / PROGRESS)  # the engines report their stage's progress there
    t0 = time.monotonic()
    try:
        family, data = load_scene_file(d / PARAMS)
        result = family.run(family.build(data), d / RUN, np=nranks, force=True, progress=False)
        status.update(state="done", summary=headline(family, result.summary),
                      particles=result.summary.get("particles"), fluid=result.summary.get("fluid"))
    except SceneError as exc:
        status.update(state="refused", error="; ".join(exc.problems), error_type="SceneError")
    except RunError as exc:
        status.update(state="failed", error=str(exc), error_type="RunError")
    except KeyboardInterrupt as exc:  # the sweep was stopped: the point resumes when it runs again
        global _stopping
        _stopping = True
        status.update(state="interrupted", error=f"interrupted ({getattr(exc, 'signal_name', 'SIGINT')})",
                      error_type=type(exc).__name__)
    except Exception as exc:  # noqa: BLE001 - a broken point must not stop the sweep
        engine = _engine_error(d / RUN)
        status.update(state="failed", error_type=type(exc).__name__,
                      error=f"{type(exc).__name__}: {exc}" + (f"; the engine said: {engine}" if engine else ""))
    status["wall_time_s"] = time.monotonic() - t0
    save_status(d, status)
    return status


def _engine_error(run_dir: Path) -> str:
    """The first ERROR line of the run's engine logs (they may hold bytes that are not UTF-8)."""
    for log in sorted(run_dir.glob("log.*")):
        for line in log.read_text(errors="replace").splitlines():
            if "ERROR" in line:
                return line.strip()
    return ""


def parallel_points(nranks: int, cores: int | None = None) -> int:
    return max(1, (cores or os.cpu_count() or 1) // nranks)


def run_points(points: list[Point], out: Path, nranks: int = 1, jobs: int | None = None,
               echo=print, rerun_stale: bool = False) -> list[dict]:
    """Run every point not yet done, ``jobs`` at a time; returns one status per point. A finished
    point whose scene differs from today's is reported and kept (state 'stale'), or run again
    with rerun_stale."""
    dirs = [write_point(out, p) for p in points]
    statuses: dict[Path, dict] = {}
    todo = []
    for p, d in zip(points, dirs):
        if d in todo or d in statuses:
            continue  # a repeated point runs once
        if not is_done(d):
            todo.append(d)
        elif changed := stale_fields(d, p):
            if rerun_stale:
                echo(f"  {d.name}: finished with another scene ({', '.join(changed)}), run again")
                (d / PARAMS).write_text(_params_text(p))
                todo.append(d)
            else:
                echo(f"  {d.name}: finished with a scene that differs from today's in {', '.join(changed)}; "
                     "kept (--rerun-stale runs it again)")
                statuses[d] = read_status(d) | {"state": "stale", "error": "scene differs in " + ", ".join(changed)}
        else:
            echo(f"  {d.name}: done before, skipped")
    held = []
    for d in todo:  # a point another live run holds refuses the sweep before anything starts
        try:
            refuse_if_held(d / RUN)
        except SceneError as exc:
            held += exc.problems
    if held:
        raise SceneError(held)
    if todo:
        workers = min(jobs or parallel_points(nranks), len(todo))
        echo(f"  running {len(todo)} point(s), {workers} at a time, {nranks} rank(s) each "
             f"(progress: {out / 'progress.log'})")
        states = {d: "pending" for d in todo}
        shown = StudyProgress(out, todo)
        try:
            # a worker gets SIGTERM when the sweep dies (SIGKILL included): its point stops as interrupted
            with claim(out), ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                                                 initializer=die_with_parent, initargs=(os.getpid(),)) as pool:
                futures = {pool.submit(run_point, str(d), nranks): d for d in todo}
                waiting = set(futures)
                try:
                    while waiting:
                        finished, waiting = wait(waiting, timeout=2.0, return_when=FIRST_COMPLETED)
                        for fut in finished:
                            d = futures[fut]
                            statuses[d] = s = fut.result()
                            states[d] = s["state"]
                            echo(f"  {d.name}: {s['state']} in {s['wall_time_s']:.0f} s"
                                 + (f" ({s['error']})" if s.get("error") else ""))
                        for fut in waiting:  # running: its worker has taken it (the pool queues ahead)
                            if _load_json(futures[fut] / STATUS).get("state") == "running":
                                states[futures[fut]] = "running"
                        shown.refresh(states)
                except KeyboardInterrupt:
                    _stop_workers(pool)
                    raise
        finally:
            shown.close()
    return [statuses.get(d) or read_status(d) for d in dirs]


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """The sweep is stopped (Ctrl-C reaches the workers too, SIGTERM only this process): no point
    waiting starts, and each running one gets SIGTERM, which stops its engines and marks it
    interrupted (run_point). The pool keeps its processes in a private attribute; where it has
    none, the workers finish their points."""
    workers = list((getattr(pool, "_processes", None) or {}).values())  # shutdown forgets them
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        if proc.is_alive():
            proc.terminate()


def summary_row(point: Point, point_dir: Path, status: dict) -> dict:
    row = {"point": point.key, **point.params, "state": status.get("state", "pending")}
    summary_file = point_dir / RUN / "summary.json"
    s = json.loads(summary_file.read_text()) if row["state"] in ("done", "stale") and summary_file.exists() else {}
    row |= headline(point.family, s)
    if point.family is GRANULAR:
        row["particles_conserved"] = (s.get("particles") or {}).get("conserved")
    wall = status.get("wall_time_s")
    if not isinstance(wall, (int, float)):  # a batch job: the run's per-stage timings
        wall = sum((s.get("timings_s") or status.get("wall_time_s") or {}).values()) or None
    row["wall_time_s"] = wall
    row["error"] = status.get("error", "")
    return row


def run_sweep(sweep: Sweep, out: Path, nranks: int = 1, jobs: int | None = None, echo=print,
              rerun_stale: bool = False) -> pd.DataFrame:
    """Validate every point, run the ones not done, write summary.csv; returns the table."""
    points = resolve(sweep.base, sweep.points, nranks)
    refuse_bad(points)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(points, out, nranks, jobs, echo, rerun_stale)
    table = pd.DataFrame([summary_row(p, out / p.key, s) for p, s in zip(points, statuses)])
    table.to_csv(out / SUMMARY, index=False)
    return table

