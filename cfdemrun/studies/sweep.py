"""Parameter sweeps: one run directory per point, validated up front, resumable, tabulated.

A sweep file holds ``base:`` (a scene mapping, optionally ``preset: NAME``), ``grid:``
(``{dotted.key: [values]}``, crossed) and/or ``zip:`` (``{dotted.key: [values]}`` of equal
lengths walked together, or a list of such groups, each crossed with the rest). Each point's
directory is named by a short hash of its resolved scene, so a rerun finds the points it
already finished (status.json state ``done``) and skips them. Every point is checked by the
preflight (build_scene + make_plan) before any is launched.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import os
import shlex
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path

import pandas as pd

from cfdemrun.errors import RunError, SceneError
from cfdemrun.families.granular import stages as api
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import Scene, build_scene, load_preset
from cfdemrun.families.granular.scene import load_yaml
from cfdemrun.rundir import save_status
from cfdemrun.scenefile import coerce_numbers, deep_merge, read_yaml_file

STATUS = "status.json"
PARAMS = "params.yaml"
RUN = "run"  # api.run's directory inside a point's directory
SUMMARY = "summary.csv"
HEADLINE = ("final_runout", "final_height_ratio", "deposit_angle_deg")


@dataclass
class Sweep:
    name: str
    base: dict
    points: list[dict]  # dotted key -> value, one mapping per point


@dataclass
class Point:
    """One resolved point: its parameters, its scene (None when refused) and the problems."""

    params: dict
    scene: Scene | None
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
    base = dict(base)
    preset = base.pop("preset", None)
    base = deep_merge(load_preset(preset), base) if preset else base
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


def point_key(scene: Scene) -> str:
    """10 hex digits of SHA-1 over the resolved scene: order and spelling of values don't matter."""
    text = json.dumps(scene.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:10]


def resolve(base: dict, params_list: list[dict], nranks: int) -> list[Point]:
    """The preflight of every point: scene validation and the plan's checks."""
    points = []
    for params in params_list:
        p = Point(params, None)
        try:
            p.scene = build_scene(set_dotted(base, params))
            p.key = point_key(p.scene)
            p.warnings = make_plan(p.scene, nranks).warnings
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
    """The sweep's own status.json; api.run's (in run/) where only a batch job ran the point."""
    own, run = _load_json(point_dir / STATUS), _load_json(point_dir / RUN / STATUS)
    if own.get("state") != "done" and run.get("state") == "done":
        return run
    return own or run


def is_done(point_dir: Path) -> bool:
    """Done by the sweep itself, or by a batch job that ran 'cfdemrun run' into run/."""
    return read_status(point_dir).get("state") == "done" and (point_dir / RUN / "summary.json").exists()


def write_point(out: Path, point: Point) -> Path:
    """The point's directory with params.yaml: the full scene, runnable by 'cfdemrun run'."""
    d = out / point.key
    d.mkdir(parents=True, exist_ok=True)
    text = "# " + json.dumps(point.params, default=str) + "\n" + point.scene.to_yaml()
    if not (d / PARAMS).exists() or (d / PARAMS).read_text() != text:
        (d / PARAMS).write_text(text)
    return d


def run_point(point_dir: str, nranks: int) -> dict:
    """Worker: api.run into <point>/run; the outcome goes to <point>/status.json."""
    d = Path(point_dir)
    status = {"state": "running", "np": nranks, "started_unix": time.time()}
    save_status(d, status)
    t0 = time.monotonic()
    try:
        scene = build_scene(load_yaml(d / PARAMS))
        result = api.run(scene, d / RUN, np=nranks, force=True, progress=False)
        status.update(state="done", summary={k: result.summary.get(k) for k in HEADLINE},
                      particles=result.summary.get("particles"), fluid=result.summary.get("fluid"))
    except SceneError as exc:
        status.update(state="refused", error="; ".join(exc.problems), error_type="SceneError")
    except RunError as exc:
        status.update(state="failed", error=str(exc), error_type="RunError")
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
               echo=print) -> list[dict]:
    """Run every point not yet done, ``jobs`` at a time; returns one status per point."""
    dirs = [write_point(out, p) for p in points]
    todo = [d for d in dict.fromkeys(dirs) if not is_done(d)]  # a repeated point runs once
    for d in dirs:
        if d not in todo:
            echo(f"  {d.name}: done before, skipped")
    statuses: dict[Path, dict] = {}
    if todo:
        workers = min(jobs or parallel_points(nranks), len(todo))
        echo(f"  running {len(todo)} point(s), {workers} at a time, {nranks} rank(s) each")
        with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(run_point, str(d), nranks): d for d in todo}
            for fut in as_completed(futures):
                d = futures[fut]
                statuses[d] = fut.result()
                s = statuses[d]
                echo(f"  {d.name}: {s['state']} in {s['wall_time_s']:.0f} s"
                     + (f" ({s['error']})" if s.get("error") else ""))
    return [statuses.get(d) or read_status(d) for d in dirs]


def summary_row(point: Point, point_dir: Path, status: dict) -> dict:
    row = {"point": point.key, **point.params, "state": status.get("state", "pending")}
    summary_file = point_dir / RUN / "summary.json"
    s = json.loads(summary_file.read_text()) if row["state"] == "done" and summary_file.exists() else {}
    for k in HEADLINE:
        row[k] = s.get(k)
    row["particles_conserved"] = (s.get("particles") or {}).get("conserved")
    wall = status.get("wall_time_s")
    if not isinstance(wall, (int, float)):  # a batch job: api.run's per-stage timings
        wall = sum((s.get("timings_s") or status.get("wall_time_s") or {}).values()) or None
    row["wall_time_s"] = wall
    row["error"] = status.get("error", "")
    return row


def run_sweep(sweep: Sweep, out: Path, nranks: int = 1, jobs: int | None = None, echo=print) -> pd.DataFrame:
    """Validate every point, run the ones not done, write summary.csv; returns the table."""
    points = resolve(sweep.base, sweep.points, nranks)
    refuse_bad(points)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(points, out, nranks, jobs, echo)
    table = pd.DataFrame([summary_row(p, out / p.key, s) for p, s in zip(points, statuses)])
    table.to_csv(out / SUMMARY, index=False)
    return table


# ---- batch systems --------------------------------------------------------------------------
def slurm_script(sweep: Sweep, out: Path, nranks: int = 1, time_limit: str = "02:00:00") -> Path:
    """A job array, one task per point not yet done; submit with 'sbatch <out>/sweep.sbatch'.

    cfdemrun starts its own 'mpirun -np N liggghts': the task gets N slots and runs
    cfdemrun once (an outer mpirun would start N copies racing on one directory).
    """
    points = resolve(sweep.base, sweep.points, nranks)
    refuse_bad(points)
    out = out.resolve()
    dirs = [write_point(out, p) for p in points]
    todo = [d.name for d in dirs if not is_done(d)]
    script = out / "sweep.sbatch"
    if not todo:
        script.write_text("#!/bin/bash\n# every point of this sweep is done\nexit 0\n")
        return script
    q = shlex.quote
    script.write_text(f"""#!/bin/bash
#SBATCH --job-name={q('cfdemrun-' + sweep.name)}
#SBATCH --array=0-{len(todo) - 1}
#SBATCH --ntasks={nranks}
#SBATCH --cpus-per-task=1
#SBATCH --time={time_limit}
#SBATCH --output={q(str(out))}/slurm-%A_%a.out
# {len(todo)} point(s) of sweep {sweep.name}; each runs: cfdemrun run DIR/params.yaml --out DIR/run --np {nranks}
set -euo pipefail
POINTS=({' '.join(todo)})
DIR={q(str(out))}/${{POINTS[$SLURM_ARRAY_TASK_ID]}}
RESUME=()
if [ -f "$DIR/run/scene.yaml" ]; then RESUME=(--resume); fi
cfdemrun run "$DIR/params.yaml" --out "$DIR/run" --np {nranks} "${{RESUME[@]}}"
""")
    script.chmod(0o755)
    return script
