"""What every command shares: the error and interruption exits, the scene options, running here or
on Slurm, the plan printed, and the command group itself."""
from __future__ import annotations

import functools
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import click

from cfdemrun.engines.process import stop_on_sigterm
from cfdemrun.engines.slurm import BatchOptions
from cfdemrun.errors import EngineKilled, RunError, SceneError, Terminated, TimeLimit
from cfdemrun.families.granular.scene import load_preset


def _fail(exc: Exception) -> None:
    lines = exc.problems if isinstance(exc, SceneError) else [str(exc)]
    for line in lines:
        click.echo(f"error: {line}", err=True)
    sys.exit(exc.exit_code)


def _or_fail(fn, *args, **kwargs):
    """fn's result; a refused scene, a failed or an interrupted run ends the command with its message."""
    try:
        return fn(*args, **kwargs)
    except (SceneError, RunError) as exc:
        _fail(exc)
    except KeyboardInterrupt as exc:
        _interrupted(exc, "what was written is kept; run the command again to continue")


def _interrupted(exc: KeyboardInterrupt, what: str) -> None:
    """Ctrl-C (exit 130) or SIGTERM / SIGHUP (143 / 129): every engine was stopped on the way here."""
    how = f"stopped by {exc.signal_name}" if isinstance(exc, Terminated) else "interrupted"
    click.echo(f"{how}: {what}", err=True)
    sys.exit(exc.exit_code if isinstance(exc, Terminated) else 130)


def _refuse_if_held(out: Path | None) -> None:
    """The claim of a live run (cfdemrun.claim) or of a Slurm job queued into out, looked at
    before the families are imported (seconds of pandas, scipy and matplotlib), so that a
    command into a live run's directory is refused at once. The run's own claim, taken later,
    is what guarantees it; this only answers sooner."""
    if out is None:
        return
    from cfdemrun.claim import refuse_if_held
    from cfdemrun.engines.slurm import queued_line

    refuse_if_held(out)
    line = queued_line(out)
    if line:
        raise SceneError([line])


def _named_out(make_data) -> Path | None:
    """runs/<name> where the scene mapping names itself (the presets do); None otherwise."""
    name = make_data().get("name")
    return Path("runs") / name if isinstance(name, str) and name else None


@dataclass(frozen=True)
class RunOptions:
    """The options every scene command takes."""

    nranks: int
    out: Path | None
    sets: tuple[str, ...]
    dry_run: bool
    as_json: bool
    force: bool
    resume: bool
    executor: str = "local"
    batch: BatchOptions = BatchOptions()


def batch_options(f):
    """--time, --partition, --account of a Slurm submission; the command receives one BatchOptions."""
    @functools.wraps(f)
    def command(*args, time_limit, partition, account, **kwargs):
        return f(*args, batch=BatchOptions(time_limit, partition, account), **kwargs)

    for option in reversed([
        click.option("--time", "time_limit", default=None, metavar="D-HH:MM:SS",
                     help="Slurm: the job's time limit [default: the partition's]"),
        click.option("--partition", default=None, help="Slurm: the partition [default: the cluster's]"),
        click.option("--account", default=None, help="Slurm: the account charged [default: yours]"),
    ]):
        command = option(command)
    return command


def common_options(f):
    """Adds the common options; the command receives them as one RunOptions named opts."""
    @functools.wraps(f)
    def command(*args, nranks, out, sets, dry_run, as_json, force, resume, executor, batch, **kwargs):
        return f(*args, opts=RunOptions(nranks, out, sets, dry_run, as_json, force, resume, executor, batch),
                 **kwargs)

    for option in reversed([
        click.option("--np", "nranks", type=click.IntRange(1, 1024), default=1, show_default=True, help="MPI ranks"),
        click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
                     help="run directory [default: runs/<scene name>]"),
        click.option("--set", "sets", multiple=True, metavar="KEY.PATH=VALUE",
                     help="override a scene field (repeatable), e.g. --set material.friction_wall=0.2"),
        click.option("--dry-run", is_flag=True, help="print the plan as a short table, launch nothing"),
        click.option("--json", "as_json", is_flag=True, help="with --dry-run: the whole scene and plan as JSON"),
        click.option("--force", is_flag=True, help="replace an existing run directory"),
        click.option("--resume", is_flag=True, help="continue an interrupted run from its last restart"),
        click.option("--executor", type=click.Choice(["local", "slurm"]), default="local", show_default=True,
                     help="run here, or submit one Slurm job with --np ranks into the same run directory"),
    ]):
        command = option(command)
    return batch_options(command)


def _plan_and_run(make_data, family_name: str, opts: RunOptions):
    """What every scene command does: validate, plan (printed for --dry-run), run here or submit
    to Slurm; errors become exit codes (2 bad input, 3 solver failure, 130 interrupted). Returns
    the Result of a local run, None otherwise."""
    out = opts.out
    try:
        if not opts.dry_run:
            _refuse_if_held(out or _named_out(make_data))
        from cfdemrun.pipeline import FAMILIES

        family = FAMILIES[family_name]
        scene = family.build(make_data())
        plan = family.plan(scene, opts.nranks)
        if opts.dry_run:
            _print_plan(scene, plan, opts)
            return None
        out = out or Path("runs") / scene.name
        if opts.executor == "slurm":
            from cfdemrun.studies.batch import submit_scene

            job, log = submit_scene(family, scene, out, opts.nranks, opts.force, opts.resume, opts.batch)
            click.echo(f"submitted Slurm job {job}: {scene.name} on {opts.nranks} rank(s) into {out.resolve()}")
            click.echo(f"  log {log}; state: squeue -j {job}; after a cancel or a time-out, submit again "
                       "with --resume to continue")
            return None
        return _run_here(family, scene, out, opts)
    except EngineKilled as exc:
        _fail(RunError(f"{exc}; what was written is kept in {out}: continue with --resume"))
    except (SceneError, RunError) as exc:
        _fail(exc)
    except KeyboardInterrupt as exc:
        _interrupted(exc, f"every engine stopped, what was written is kept in {out}; continue with --resume")


def _run_here(family, scene, out: Path, opts: RunOptions):
    """The run on this machine. Inside a Slurm job it is one segment, recorded in the run's
    status.json; warned of its time limit, the job stops its engines and submits the next
    segment, which goes on with --resume when this one ends (exit 0)."""
    from cfdemrun.engines.slurm import this_job

    job = this_job()
    if job is None:
        return family.run(scene, out, np=opts.nranks, force=opts.force, resume=opts.resume)
    from cfdemrun.studies import batch

    t0 = time.monotonic()
    run_dir = out.resolve()
    try:
        result = family.run(scene, out, np=opts.nranks, force=opts.force, resume=opts.resume)
    except TimeLimit:
        n, following = batch.chain_at_time_limit(run_dir, job, time.monotonic() - t0)
        click.echo(f"Slurm job {job}: its time limit is near; every engine stopped, what was written is kept in "
                   f"{out}; segment {n} ended, job {following} goes on with --resume when this one ends", err=True)
        sys.exit(0)
    except RunError:
        batch.segment_ended(run_dir, job, "failed", time.monotonic() - t0)
        raise
    batch.segment_ended(run_dir, job, "done", time.monotonic() - t0)
    return result


def _print_plan(scene, plan, opts: RunOptions) -> None:
    if opts.as_json:
        click.echo(json.dumps({"scene": scene.model_dump(mode="json"), "plan": plan.to_dict()}, indent=2))
        return
    out = opts.out or Path("runs") / scene.name
    click.echo(f"plan of {scene.name} on {opts.nranks} rank(s), into {out}; nothing launched "
               "(--dry-run --json: the whole plan)")
    rows = plan.rows()
    width = max(len(label) for label, _ in rows)
    for label, text in rows:
        click.echo(f"  {label:<{width}}  {text}")


def _preset(name: str) -> dict:
    try:
        return load_preset(name)
    except SceneError as exc:
        _fail(exc)


@click.group()
@click.version_option(package_name="cfdemrun")
@click.pass_context
def main(ctx):
    """Set up, run and post-process CFD-DEM simulations of gravity-driven granular flows."""
    ctx.with_resource(stop_on_sigterm())  # SIGTERM stops a run as Ctrl-C does, for every command
