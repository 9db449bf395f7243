"""Command line: a thin layer over the families' stages and the studies. Exit codes: 0 ok, 2 bad input
(a run directory held by another run included), 3 solver failure (a full disk included), 130
interrupted (Ctrl-C), 143 stopped by SIGTERM (129 SIGHUP)."""
from __future__ import annotations

import functools
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import click

from cfdemrun.engines.process import stop_on_sigterm
from cfdemrun.engines.slurm import BatchOptions
from cfdemrun.errors import EngineKilled, RunError, SceneError, Terminated, TimeLimit
from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import apply_sets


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


def _execute(data: dict, opts: RunOptions):
    result = _plan_and_run(lambda: apply_sets(data, list(opts.sets)), "granular", opts)
    if result is None:
        return
    s = result.summary
    click.echo(f"results: {result.path}")
    click.echo("  summary.json, runout.csv/.png, profiles.csv/.png, velocity_T*.png, forces_T*.png, vtk/")
    click.echo(f"  final runout {s['final_runout']:.3f}, final height / h0 {s['final_height_ratio']:.3f}, "
               f"{s['particles']['final']} particles, wall time {sum(s['timings_s'].values()):.0f} s")
    rest = s["rest"]
    if rest["at_rest"]:
        click.echo(f"  at rest from T = {rest['time_of_rest_T']:.1f}"
                   + (f" (stopped at T = {rest['detected_T']:.1f})" if rest["stopped_at_rest"] else ""))
    else:
        click.echo(f"  not at rest at T = {s['end_T']:.1f}" + (" (the cap rest.max_T)" if rest["cap_reached"] else ""))
    if "fluid" in s:
        click.echo("  fluid: water_surface.csv/surfaces.png, fluid_velocity.csv/fluid_velocity_T*.png, cfd/ "
                   f"(OpenFOAM case); water volume change {s['fluid']['water_volume'].get('relative_change', 0):.1e}, "
                   f"St {s['regime']['St']:.2f}, r {s['regime']['r']:.2f} ({s['regime']['regime']})")
    if "waves" in s:
        w = s["waves"]
        click.echo(f"  waves: waves.csv/waves.png; front Froude number Fr_f {w['froude_front']:.2f}, leading wave "
                   f"A/h0 {w['A_over_h0']:.2f} at x = {w['headline_gauge_x_m'] or math.nan:.3g} m ({w['wave_kind']}; the piston's "
                   f"bore {w['A_over_h0_piston_bore']:.2f}), arrival speed {w['arrival_speed_m_s']:.3g} m/s")


@click.group()
@click.version_option(package_name="cfdemrun")
@click.pass_context
def main(ctx):
    """Set up, run and post-process CFD-DEM simulations of gravity-driven granular flows."""
    ctx.with_resource(stop_on_sigterm())  # SIGTERM stops a run as Ctrl-C does, for every command


submerged_option = click.option(
    "--submerged", is_flag=True,
    help="under water with air above: coupled CFD-DEM with cfdemSolverVOF (thesis 4.4.2 / 4.4.3)")


into_water_option = click.option(
    "--into-water", is_flag=True,
    help="dry grains running into water ahead of them (air above): coupled CFD-DEM, the impulse wave at gauges")


def _wet_preset(kind: str, submerged: bool, into_water: bool) -> dict:
    if submerged and into_water:
        _fail(SceneError(["--submerged, --into-water: choose one (under water, or running into it)"]))
    return _preset(f"{kind}_submerged" if submerged else f"{kind}_into_water" if into_water else kind)


@main.command()
@submerged_option
@into_water_option
@common_options
def collapse(submerged, into_water, opts):
    """Granular column collapse: dry (thesis 2.4.1, DEM only), --submerged (4.4.2, CFD-DEM) or --into-water
    (a dry column collapsing into a water layer: the impulse wave)."""
    _execute(_wet_preset("collapse", submerged, into_water), opts)


@main.command()
@submerged_option
@into_water_option
@common_options
def slide(submerged, into_water, opts):
    """Granular slide down a 45 degree incline: dry (2.4.2, DEM only), --submerged (4.4.3, CFD-DEM) or
    --into-water (Pilvar et al.'s transitional slide: the still-water line below the mass)."""
    _execute(_wet_preset("slide", submerged, into_water), opts)


@main.command()
@click.argument("runs", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--out", "png", type=click.Path(dir_okay=False, path_type=Path), default=Path("runout_compare.png"),
              show_default=True, help="PNG to write (a CSV of the curves goes next to it)")
@click.option("--label", "labels", multiple=True, help="legend label per run, in order [default: scene name]")
def compare(runs, png, labels):
    """Runout against T of finished runs on the same axes (e.g. dry vs submerged)."""
    from cfdemrun.studies.compare import compare_runs

    try:
        table = compare_runs(list(runs), png, list(labels))
    except SceneError as exc:
        _fail(exc)
    click.echo(f"wrote {png} and {png.with_suffix('.csv')}")
    for _, row in table.iterrows():
        click.echo(f"  {row['label']}: final runout {row['final_runout']:.3f} at T = {row['end_T']:.2f}")


@main.command("run")
@click.argument("scene_file", type=click.Path(dir_okay=False, path_type=Path))
@common_options
def run_file(scene_file, opts):
    """Run a scene of any family from a YAML file: a full scene, or 'preset: NAME' plus overrides
    (presets: collapse, collapse_submerged, collapse_into_water, slide, slide_submerged,
    slide_into_water, dambreak, settle, suspension);
    'family: granular | dambreak | bead' where a full scene needs it."""
    try:
        if not opts.dry_run:
            _refuse_if_held(opts.out)
        from cfdemrun.pipeline import headline, load_scene_file

        family, data = load_scene_file(scene_file)
    except SceneError as exc:
        _fail(exc)
    if family.name == "granular":
        _execute(data, opts)
        return
    result = _plan_and_run(lambda: apply_sets(data, list(opts.sets)), family.name, opts)
    if result is None:
        return
    click.echo(f"results: {result.path}")
    click.echo("  " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                                for k, v in headline(family, result.summary).items() if v is not None))


@main.command()
@click.argument("run", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--T", "T", type=float, default=None, help="time in the run's units [default: the last snapshot]")
@click.option("--out", "png", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="PNG to write [default: RUN/picture_T<T>.png]")
def picture(run, T, png):
    """The particles coloured by speed over the water, as ParaView shows them (pyvista, off-screen)."""
    from cfdemrun.post.picture import picture as draw

    try:
        written = draw(run, T, png or run / f"picture_T{'end' if T is None else f'{T:g}'}.png")
    except SceneError as exc:
        _fail(exc)
    click.echo(f"wrote {written}")


@main.command()
@click.option("--quick/--full", default=True, show_default=True,
              help="small sizes, a few minutes on 2 cores (CI), or the real sizes")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=Path("validation"), show_default=True,
              help="directory of the report (report.md, report.html, results.csv, figures)")
def validate(quick, out):
    """Every validation case against its reference and tolerance band; exit 1 if a check fails."""
    _or_fail(_refuse_if_held, out)
    from cfdemrun.studies.validate import validate as run_validation

    table = _or_fail(run_validation, out, quick, echo=click.echo)
    click.echo(f"report: {out / 'report.md'}, {out / 'report.html'}, {out / 'results.csv'}")
    for r in table.itertuples():
        click.echo(f"  {'PASS' if r.passed else 'FAIL'}  {r.case}: {r.quantity} {r.measured:.4g} "
                   f"(band {r.low:.4g} - {r.high:.4g} {r.unit})" + (f" known: {r.known_failure}" if r.known_failure else ""))
    failed = table[~table["passed"] & (table["known_failure"] == "")]
    sys.exit(1 if len(failed) else 0)


@main.command()
def doctor():
    """Versions of every engine, what is missing and the command that fixes it."""
    from cfdemrun.engines.doctor import checks

    rows = checks()
    for row in rows:
        click.echo(f"[{'ok' if row['ok'] else 'MISSING'}] {row['name']}: {row['detail']}")
    sys.exit(0 if all(r["ok"] for r in rows) else 1)


def _preset(name: str) -> dict:
    try:
        return load_preset(name)
    except SceneError as exc:
        _fail(exc)


@main.command()
@click.option("--cell", type=float, default=None, help="uniform cell size [m] (default 0.01; mesh study 0.015/0.01/0.005)")
@click.option("--2d/--3d", "two_d", default=None, help="one cell thick (default) or the 0.15 m wide tank")
@common_options
def dambreak(cell, two_d, opts):
    """Dam break of Lobovsky et al. 2014 (SCENES.md scene 3): interFoam VOF only, no DEM."""
    def make_data():
        data = apply_sets({}, list(opts.sets))
        if cell is not None:
            data.setdefault("mesh", {})["cell"] = cell
        if two_d is not None:
            data.setdefault("tank", {})["dims"] = "2d" if two_d else "3d"
        return data

    result = _plan_and_run(make_data, "dambreak", opts)
    if result is None:
        return
    s, s1 = result.summary, result.summary["pressure"]["S1"]
    click.echo(f"results: {result.path}")
    click.echo("  summary.json, pressure/water_levels/front/profiles/volume .csv and .png")
    click.echo(f"  sensor 1 peak p/(rho g H) {s1['peak_pstar']:.2f} at T = {s1['peak_T']:.2f}"
               + (f" (Lobovsky band {s1['band_2.5_97.5'][0]:.2f}-{s1['band_2.5_97.5'][1]:.2f})"
                  if "band_2.5_97.5" in s1 else ""))
    click.echo(f"  water volume error {s['volume']['max_rel_error']:.1e}, {s['cells']} cells, "
               f"wall time {s['wall_time_s']:.0f} s")


def _run_bead(name: str, opts: RunOptions):
    return _plan_and_run(lambda: apply_sets({"name": name}, list(opts.sets)), "bead", opts)


@main.command()
@common_options
def settle(opts):
    """One glass bead falling from air into water (thesis 4.4.1): coupled cfdemSolverVOF, against
    the single-sphere equation of motion."""
    result = _run_bead("settle", opts)
    if result is None:
        return
    s = result.summary
    click.echo(f"results: {result.path}")
    click.echo("  summary.json, trajectory.csv, trajectory.png, postProcessing/timing.dat")
    click.echo(f"  terminal velocity {s['terminal_velocity_measured_m_s'] * 1e3:.2f} mm/s, "
               f"{s['drag_law']} analytic {s['terminal_velocity_analytic_m_s'] * 1e3:.2f} mm/s "
               f"({s['terminal_velocity_rel_error']:+.1%})")


@main.command()
@common_options
def suspension(opts):
    """Beads settling from a suspension to a bed in a closed water column: particle count, water
    volume and the water at rest above the bed."""
    result = _run_bead("suspension", opts)
    if result is None:
        return
    s = result.summary
    click.echo(f"results: {result.path}")
    click.echo(f"  {s['particles_last']} of {s['particles_requested']} particles, water volume change "
               f"{s['water_volume_rel_change']:.1e}, water above the bed at {s['fluid_max_U_above_bed_over_v_t']:.1%} "
               "of the terminal velocity")


@main.command()
@click.argument("sweep_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--np", "nranks", type=click.IntRange(1, 1024), default=1, show_default=True,
              help="MPI ranks per point")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="sweep directory [default: runs/sweep-<name>]")
@click.option("--jobs", type=click.IntRange(1, 1024), default=None,
              help="points at once [default: cores // --np]")
@click.option("--executor", type=click.Choice(["local", "slurm"]), default="local", show_default=True,
              help="run here, or write a Slurm job array of the points not done (sweep.sbatch) and run nothing")
@click.option("--submit", is_flag=True,
              help="Slurm: submit the job array of the points neither done nor queued (implies --executor slurm)")
@click.option("--collect", is_flag=True,
              help="Slurm: each point's state (done, pending, running, failed and its log) and summary.csv")
@click.option("--rerun-stale", is_flag=True,
              help="run again the finished points whose scene differs from today's (kept and reported otherwise)")
@batch_options
def sweep(sweep_file, nranks, out, jobs, executor, submit, collect, rerun_stale, batch):
    """Run a parameter sweep (base scene + grid:/zip:); finished points are skipped on rerun."""
    try:
        if out is not None and executor == "local" and not (submit or collect):
            _refuse_if_held(out)
        from cfdemrun.studies import batch as batch_mod
        from cfdemrun.studies import sweep as sweep_mod

        sw = sweep_mod.load_sweep(sweep_file)
        out = (out or Path("runs") / f"sweep-{sw.name}").resolve()
        if collect:
            table = batch_mod.collect_sweep(sw, out, nranks)
            for line in batch_mod.describe(table):
                click.echo(line)
        elif submit or executor == "slurm":
            if not submit:
                script, todo = batch_mod.array_script(sw, out, nranks, batch)
                click.echo(f"job array of {len(todo)} point(s): {script}  (submit with: sbatch {script}, "
                           "or cfdemrun sweep --submit)")
                return
            job, todo, queued = batch_mod.submit_sweep(sw, out, nranks, batch)
            if queued:
                click.echo(f"  {len(queued)} point(s) still queued or running, not submitted again")
            click.echo(f"submitted Slurm job {job}: {len(todo)} point(s), {nranks} rank(s) each; "
                       f"follow with: cfdemrun sweep {sweep_file} --out {out} --collect" if job
                       else "nothing to submit: every point is done or queued")
            return
        else:
            table = sweep_mod.run_sweep(sw, out, nranks, jobs, echo=click.echo, rerun_stale=rerun_stale)
    except (SceneError, RunError) as exc:
        _fail(exc)
    except KeyboardInterrupt as exc:
        _interrupted(exc, f"every point's engines stopped, the finished points are kept in {out}; "
                          "run the sweep again to continue")
    click.echo(f"summary: {out / sweep_mod.SUMMARY}")
    counts = table["state"].value_counts().to_dict()
    click.echo("  " + ", ".join(f"{n} {state}" for state, n in counts.items()))
    unfinished = set(counts) - ({"done", "pending", "running", "not submitted"} if collect else {"done"})
    if unfinished:
        sys.exit(RunError.exit_code)


@main.command()
@click.argument("scene", type=click.Choice(["collapse", "collapse_submerged"]))
@click.option("--np", "nranks", type=click.IntRange(1, 64), default=1, show_default=True, help="MPI ranks per point")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="directory of the points, stress.csv and stress.png [default: bench-results/stress-SCENE]")
@click.option("--jobs", type=click.IntRange(1, 64), default=None, help="points at once [default: cores // --np]")
def stress(scene, nranks, out, jobs):
    """Stress map of a tiny dry collapse (DEM settings) or a small submerged one (coupling
    settings): which settings the preflight refuses, which diverge."""
    from cfdemrun.studies.stress import stress_collapse
    from cfdemrun.studies.stress_coupled import stress_submerged

    out = out or Path("bench-results") / f"stress-{scene}"
    run_map = stress_submerged if scene == "collapse_submerged" else stress_collapse
    try:
        table = run_map(out, nranks, jobs, echo=click.echo)
    except (SceneError, RunError) as exc:
        _fail(exc)
    click.echo(f"results: {out / 'stress.csv'}, {out / 'stress.png'}")
    click.echo("  " + ", ".join(f"{n} {k}" for k, n in table["outcome"].value_counts().items()))
    fa = table[table["false_accept"]]
    for _, r in fa.iterrows():
        click.echo(f"  false accept: {r['setting']} -> {r['criterion']}: {r['detail'][:160]}")
    if fa.empty:
        click.echo("  no false accepts: every run the preflight accepted stayed stable")


@main.command()
@click.argument("scene", type=click.Choice(["collapse", "dambreak", "error_budget", "static_bed", "dem_speed",
                                            "dem_limit", "balance", "scaling", "waves"]))
@click.argument("of", required=False, type=click.Choice(["collapse_submerged", "slide_submerged"]))
@click.option("--full-size", is_flag=True,
              help="error_budget: the preset itself, its seeds only, each to T = 10 (2 ranks, one at a time)")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="directory of the points and tables [default: bench-results/bench-<scene>]")
@click.option("--tolerance", type=click.FloatRange(0, 1, min_open=True), default=0.05, show_default=True,
              help="relative final-runout error allowed for the recommended setting")
@click.option("--jobs", type=click.IntRange(1, 64), default=None,
              help="points at once [default: 1, which keeps the timings honest; error_budget 2, its points on "
                   "1 rank each]")
def bench(scene, of, full_size, out, tolerance, jobs):
    """Accuracy against wall time: collapse over the DEM step and Young's modulus (recommends the
    cheapest setting); dambreak over the cell size 15/10/5 mm against Lobovsky's measurements;
    error_budget collapse_submerged|slide_submerged: the headline numbers' scatter over insertion seeds
    and the effect of each discretisation and model choice against it (the small scene; --full-size
    the preset's seeds);
    static_bed: a packed column behind a shut gate, dry and under water, must stay at rest;
    dem_speed: the DEM of the dry release and of the submerged collapse, while the gate rises and
    after, in particle-steps per second per core beside LIGGGHTS alone on the same beads doing the
    same, 1 and 2 ranks (LIGGGHTS alone also on the settled column, at thinner neighbour skins and
    on every other engine of the machine);
    dem_limit: the default submerged collapse to rest on 2 ranks, its wall time per stage against a
    run that did nothing but the DEM at the engine's own rate;
    balance: the dry slide to rest on 2 ranks, then every T its grains binned onto the processor grids
    of 2-64 ranks: the plan's fixed grid and the best one for that moment, their speed-up bounds;
    scaling: the coupled step's wall time by phase for 3 particle counts (2.5e3 to 1.1e5) on 1 and
    2 ranks;
    waves: the column collapsing into water over 4 water depths (spanning the front Froude number) and
    lighter grains, the leading wave's A/h0 against the piston law, and the column dry (2 ranks)."""
    if (of is None) != (scene != "error_budget"):
        _fail(SceneError(["bench: error_budget takes the scene it budgets (collapse_submerged or slide_submerged), "
                          "no other bench takes one"]))
    out = out or Path("bench-results") / (f"bench-{scene}" + (f"-{of}" + ("-full" if full_size else "") if of else ""))
    if scene == "error_budget":
        from cfdemrun.studies.bench_budget import bench_error_budget

        info = _or_fail(bench_error_budget, of, out, full_size, jobs or 2, echo=click.echo)
        written = [out / f for f in ("points.csv", "budget.csv", "budget.md", "budget.json", "pareto.png")]
        click.echo("results: " + ", ".join(str(f) for f in written if f.exists()))  # --full-size: no table
        if "headline" in info:
            click.echo(f"  {info['headline']}")
        for col, st in info["seed_statistics"].items():
            click.echo(f"  {col}: {st['mean']:.4g} +- {st['sd']:.2g} over {st['n']} seeds ({100 * st['rel_sd']:.1f} %)")
        return
    if scene == "waves":
        from cfdemrun.studies.bench_waves import bench_waves

        table, info = _or_fail(bench_waves, out, echo=click.echo)
        click.echo(f"results: {out / 'waves_law.csv'}, {out / 'waves_law.png'}, {out / 'waves_law.json'}")
        cols = ["fluid.water_depth", "material.density", "dry", "froude_front", "A_over_h0", "A_over_h0_piston_bore",
                "final_runout", "wall_time_s"]
        click.echo(table[cols].to_string(index=False))
        click.echo(json.dumps(info, indent=1))
        return
    if scene == "scaling":
        from cfdemrun.studies.bench_scaling import bench_scaling

        table, info = _or_fail(bench_scaling, out, echo=click.echo)
        click.echo(f"results: {out / 'scaling.csv'}, {out / 'scaling.png'}, {out / 'scaling.json'}")
        click.echo(table[["size", "ranks", "particles", "exchanges", "total_ms", "DEM_ms", "coupling_pct"]]
                   .to_string(index=False))
        click.echo(f"  growth exponent (time per exchange ~ N^a, between sizes): {info['growth_exponent']}")
        click.echo(f"  2-rank speed-up: {info['speedup_2_ranks']}")
        return
    if scene == "dem_speed":
        from cfdemrun.studies.bench_dem import bench_dem_speed

        table, _ = _or_fail(bench_dem_speed, out, echo=click.echo)
        click.echo(f"results: {out / 'dem_speed.csv'}, {out / 'dem_speed.json'}")
        click.echo(table[["run", "ranks", "grid", "loop_s", "particle_steps_per_s_per_core", "of_engine", "of_plain"]]
                   .to_string(index=False))
        return
    if scene == "dem_limit":
        from cfdemrun.studies.bench_dem_limit import bench_dem_limit

        table, info = _or_fail(bench_dem_limit, out, echo=click.echo)
        click.echo(f"results: {out / 'dem_limit.csv'}, {out / 'dem_limit.json'}")
        click.echo(table.to_string(index=False))
        click.echo(f"  final runout {info['final_runout']:.3f}, at rest from T = {info['time_of_rest_T']}")
        return
    if scene == "balance":
        from cfdemrun.studies.bench_balance import bench_balance

        table, info, segments = _or_fail(bench_balance, out, echo=click.echo)
        click.echo(f"results: {out / 'balance.csv'}, {out / 'segments.csv'}, {out / 'balance.json'}")
        click.echo(f"  the release's segments on {info['run_ranks']} ranks:")
        click.echo(segments.to_string(index=False, float_format="%.2f"))
        for n, m in info["mean_speedup"].items():
            click.echo(f"  {n} ranks, mean speed-up bound over the release: the plan's grid {m['plan_speedup']:.2f}x, "
                       f"re-chosen at the restarts {m['regrid_speedup']:.2f}x, the best of each moment "
                       f"{m['best_speedup']:.2f}x")
        return
    if scene == "static_bed":
        from cfdemrun.studies.bench_static import bench_static_bed

        _, info = _or_fail(bench_static_bed, out, echo=click.echo)
        click.echo(f"results: {out / 'static_bed.csv'}, {out / 'static_bed.png'}, {out / 'static_bed.json'}")
        for name, v in info.items():
            click.echo(f"  {name}: {'at rest' if v['passes'] else 'MOVES'} (mean {v['mean_speed_m_s']:.2g}, p99 "
                       f"{v['p99_speed_m_s']:.2g}, water in bed {v['fluid_max_in_bed_m_s']:.2g} m/s from T = 2)")
        return
    if scene == "dambreak":
        from cfdemrun.studies.dambreak_bench import CELLS, mesh_study, recommend

        table = _or_fail(mesh_study, out, CELLS, "2d", np=1)
        click.echo(f"results: {out / 'dambreak_mesh_study.csv'} and .png")
        click.echo(table.to_string(index=False))
        rec = recommend(table)
        click.echo("  no mesh puts the sensor-1 peak inside Lobovsky's band" if rec is None else
                   f"  recommended: cell {rec['cell_m'] * 1e3:g} mm ({rec['criterion']}: "
                   f"{rec['peak_pstar_S1']:.2f}), {rec['wall_time_s']:.0f} s")
        return
    from cfdemrun.studies.bench import bench_collapse

    table, info = _or_fail(bench_collapse, out, tolerance, jobs or 1, echo=click.echo)
    click.echo(f"results: {out / 'bench.csv'}, {out / 'pareto.png'}, {out / 'bench.json'}")
    cols = ["numerics.rayleigh_fraction", "material.youngs_modulus", "numerics.seed", "final_runout",
            "runout_error", "wall_time_s", "state"]
    click.echo(table[cols].to_string(index=False))
    rec = info["recommended"]
    click.echo(f"  seed-to-seed scatter of the final runout: {info['seed_scatter_rel']:.1%}")
    if rec["point"] is None:
        click.echo(f"  no point within {rec['tolerance']:.1%} of the finest run")
    else:
        click.echo(f"  recommended: rayleigh_fraction {rec['rayleigh_fraction']:g}, youngs_modulus "
                   f"{rec['youngs_modulus']:.0e} Pa: error {rec['runout_error']:.1%} "
                   f"(allowed {rec['tolerance']:.1%}), {rec['wall_time_s']:.0f} s")


if __name__ == "__main__":
    main()
