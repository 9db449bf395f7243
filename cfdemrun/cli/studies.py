"""The study commands: validate, sweep, stress, bench."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from cfdemrun.errors import RunError, SceneError

from .common import _fail, _interrupted, _or_fail, _refuse_if_held, batch_options, main


@main.command()
@click.option("--quick/--full", default=True, show_default=True,
              help="small sizes, a few minutes on 2 cores (CI), or the real sizes")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=Path("validation"), show_default=True,
              help="directory of the report (report.md, report.html, results.csv, figures)")
@click.option("--case", "cases", multiple=True, metavar="NAME",
              help="only this case (repeatable): its rows replace its earlier ones in --out's report, the other "
                   "cases' rows are kept, each with the run that made it")
def validate(quick, out, cases):
    """Every validation case against its reference and tolerance band; exit 1 if a check fails."""
    _or_fail(_refuse_if_held, out)
    from cfdemrun.studies.validate import validate as run_validation

    table = _or_fail(run_validation, out, quick, echo=click.echo, cases=cases)
    click.echo(f"report: {out / 'report.md'}, {out / 'report.html'}, {out / 'results.csv'}")
    for r in table.itertuples():
        click.echo(f"  {'PASS' if r.passed else 'FAIL'}  {r.case}: {r.quantity} {r.measured:.4g} "
                   f"(band {r.low:.4g} - {r.high:.4g} {r.unit})" + (f" known: {r.known_failure}" if r.known_failure else ""))
    failed = table[~table["passed"] & (table["known_failure"] == "") & (table["case"].isin(cases) | (not cases))]
    sys.exit(1 if len(failed) else 0)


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
                                            "dem_limit", "coupled_cost", "balance", "scaling", "waves", "impulse_slides",
                                            "loose_dense_viscosity", "dem_step", "pressure_solver",
                                            "pressure_tolerance"]))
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
    on every other engine of the machine), and the dry release in the other rolling resistance model;
    dem_limit: the default submerged collapse to rest on 2 ranks, its wall time per stage against a
    run that did nothing but the DEM at the engine's own rate;
    coupled_cost: every preset that runs cfdemSolverVOF to a short end, the solver's time over its DEM
    phase and the fluid's and the coupling's shares;
    pressure_solver: the collapse into water and the two slides to the same ends, once for each p_rgh
    solver (GAMG, PCG) and last-solve tolerance (1e-8, 1e-7, 1e-6): the solver's time and the headline numbers;
    pressure_tolerance: the last solve to 1e-8, 1e-7 and 1e-6 against the suite's checks a looser one
    failed: the packed bed held under water on 2 ranks, the small submerged collapse on 1 against 2 ranks
    at 3 seeds;
    balance: the dry slide to rest on 2 ranks, then every T its grains binned onto the processor grids
    of 2-64 ranks: the plan's fixed grid and the best one for that moment, their speed-up bounds;
    scaling: the coupled step's wall time by phase for 3 particle counts (2.5e3 to 1.1e5) on 1 and
    2 ranks;
    waves: the column collapsing into water over 4 water depths (spanning the front Froude number) and
    lighter grains, the leading wave's A/h0 against the piston law, and the column dry (2 ranks);
    impulse_slides: six slides into water over depth, mass and drop (P 0.3-1.7, in the laws' range) on
    cells of 1.25 and 2.5 mm, one in 2 mm beads and one without surface tension: the largest crest and
    height at gauges to 15 depths against Heller & Hager's laws (1 rank, 2 at a time);
    loose_dense_viscosity: validate's loose and dense columns at 1, 10, 20 and 50 mPa s, 2 seeds each
    (1 rank, 2 at a time), the loose / dense runout ratio and the pore pressures against the regime;
    dem_step: the small dry collapse, dry slide and submerged collapse to rest in the cdt and epsd rolling
    resistance models at 0.4-0.05 Rayleigh times, 3 seeds each (1 rank, 2 at a time), and whether halving
    the presets' step moves the final runout by more than max(2 seed sd, 3 %)."""
    if (of is None) != (scene != "error_budget"):
        _fail(SceneError(["bench: error_budget takes the scene it budgets (collapse_submerged or slide_submerged), "
                          "no other bench takes one"]))
    out = out or Path("bench-results") / (f"bench-{scene}" + (f"-{of}" + ("-full" if full_size else "") if of else ""))
    if scene == "error_budget":
        from cfdemrun.studies.bench.budget import bench_error_budget

        info = _or_fail(bench_error_budget, of, out, full_size, jobs or 2, echo=click.echo)
        written = [out / f for f in ("points.csv", "budget.csv", "budget.md", "budget.json", "pareto.png")]
        click.echo("results: " + ", ".join(str(f) for f in written if f.exists()))  # --full-size: no table
        if "headline" in info:
            click.echo(f"  {info['headline']}")
        for col, st in info["seed_statistics"].items():
            click.echo(f"  {col}: {st['mean']:.4g} +- {st['sd']:.2g} over {st['n']} seeds ({100 * st['rel_sd']:.1f} %)")
        return
    if scene == "waves":
        from cfdemrun.studies.bench.waves import bench_waves

        table, info = _or_fail(bench_waves, out, echo=click.echo)
        click.echo(f"results: {out / 'waves_law.csv'}, {out / 'waves_law.png'}, {out / 'waves_law.json'}")
        cols = ["fluid.water_depth", "material.density", "dry", "froude_front", "A_over_h0", "A_over_h0_piston_bore",
                "final_runout", "wall_time_s"]
        click.echo(table[cols].to_string(index=False))
        click.echo(json.dumps(info, indent=1))
        return
    if scene == "impulse_slides":
        from cfdemrun.studies.bench.impulse_slides import bench_impulse_slides

        table, info = _or_fail(bench_impulse_slides, out, jobs or 2, echo=click.echo)
        click.echo(f"results: {out / 'impulse_slides.csv'}, {out / 'impulse_slides.png'}, "
                   f"{out / 'impulse_slides.json'}")
        cols = [c for c in ("fluid.water_depth", "geometry.column_length", "geometry.slope_toe", "material.diameter",
                            "F", "S", "M", "P", "crest_over_h", "law_crest", "crest_over_law", "height_over_law",
                            "crest_at_x_over_h", "law_location", "law_wave_type", "wave_energy_share",
                            "wall_time_s") if c in table]
        click.echo(table[cols].to_string(index=False, float_format="%.3g"))
        click.echo(json.dumps(info, indent=1))
        return
    if scene == "scaling":
        from cfdemrun.studies.bench.scaling import bench_scaling

        table, info = _or_fail(bench_scaling, out, echo=click.echo)
        click.echo(f"results: {out / 'scaling.csv'}, {out / 'scaling.png'}, {out / 'scaling.json'}")
        click.echo(table[["size", "ranks", "particles", "exchanges", "total_ms", "DEM_ms", "coupling_pct"]]
                   .to_string(index=False))
        click.echo(f"  growth exponent (time per exchange ~ N^a, between sizes): {info['growth_exponent']}")
        click.echo(f"  2-rank speed-up: {info['speedup_2_ranks']}")
        return
    if scene == "dem_speed":
        from cfdemrun.studies.bench.dem import bench_dem_speed

        table, _ = _or_fail(bench_dem_speed, out, echo=click.echo)
        click.echo(f"results: {out / 'dem_speed.csv'}, {out / 'dem_speed.json'}")
        click.echo(table[["run", "ranks", "grid", "loop_s", "particle_steps_per_s_per_core", "of_engine", "of_plain"]]
                   .to_string(index=False))
        return
    if scene == "dem_limit":
        from cfdemrun.studies.bench.dem_limit import bench_dem_limit

        table, info = _or_fail(bench_dem_limit, out, echo=click.echo)
        click.echo(f"results: {out / 'dem_limit.csv'}, {out / 'dem_limit.json'}")
        click.echo(table.to_string(index=False))
        click.echo(f"  final runout {info['final_runout']:.3f}, at rest from T = {info['time_of_rest_T']}")
        return
    if scene == "loose_dense_viscosity":
        from cfdemrun.studies.bench.loose_dense_viscosity import bench_loose_dense_viscosity

        table = _or_fail(bench_loose_dense_viscosity, out, jobs or 2, echo=click.echo)
        click.echo(f"results: {out / 'points.csv'}, {out / 'viscosity.csv'}, {out / 'viscosity.png'}")
        click.echo(table.to_string(index=False, float_format="%.3g"))
        return
    if scene == "dem_step":
        from cfdemrun.studies.bench.dem_step import bench_dem_step

        steps, halving = _or_fail(bench_dem_step, out, jobs or 2, echo=click.echo)
        click.echo(f"results: {out / 'points.csv'}, {out / 'dem_step.csv'}, {out / 'halving.csv'}, "
                   f"{out / 'dem_step.png'}")
        columns = ["scene", "rolling_model", "rayleigh_fraction", "final_runout", "final_runout_sd", "time_of_rest_T",
                   "deposit_angle_deg", "release_wall_s"]
        click.echo(steps[columns].to_string(index=False, float_format="%.3g"))
        click.echo(halving.to_string(index=False, float_format="%.3g"))
        return
    if scene == "coupled_cost":
        from cfdemrun.studies.bench.coupled_cost import bench_coupled_cost

        table, _ = _or_fail(bench_coupled_cost, out, echo=click.echo)
        click.echo(f"results: {out / 'coupled_cost.csv'}, {out / 'coupled_cost.json'}")
        click.echo(table.to_string(index=False, float_format="%.3g"))
        return
    if scene == "pressure_solver":
        from cfdemrun.studies.bench.pressure_solver import bench_pressure_solver

        table, _ = _or_fail(bench_pressure_solver, out, echo=click.echo)
        click.echo(f"results: {out / 'pressure_solver.csv'}, {out / 'pressure_solver.json'}")
        columns = ["preset", "pressure_solver", "pressure_tolerance", "solver_s", "solver_time_ratio", "p_pct",
                   "runout_at_end", "A_over_h0", "water_volume_departure"]
        click.echo(table[columns].to_string(index=False, float_format="%.3g"))
        return
    if scene == "pressure_tolerance":
        from cfdemrun.studies.bench.pressure_tolerance import bench_pressure_tolerance

        pairs, beds, _ = _or_fail(bench_pressure_tolerance, out, echo=click.echo)
        click.echo(f"results: {out / 'pressure_tolerance.csv'}, {out / 'static_bed.csv'}, {out / 'pressure_tolerance.json'}")
        click.echo(beds.to_string(index=False, float_format="%.3g"))
        click.echo(pairs.to_string(index=False, float_format="%.3g"))
        return
    if scene == "balance":
        from cfdemrun.studies.bench.balance import bench_balance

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
        from cfdemrun.studies.bench.static_bed import bench_static_bed

        _, info = _or_fail(bench_static_bed, out, echo=click.echo)
        click.echo(f"results: {out / 'static_bed.csv'}, {out / 'static_bed.png'}, {out / 'static_bed.json'}")
        for name, v in info.items():
            click.echo(f"  {name}: {'at rest' if v['passes'] else 'MOVES'} (mean {v['mean_speed_m_s']:.2g}, p99 "
                       f"{v['p99_speed_m_s']:.2g}, water in bed {v['fluid_max_in_bed_m_s']:.2g} m/s from T = 2)")
        return
    if scene == "dambreak":
        from cfdemrun.studies.bench.dambreak import CELLS, mesh_study, recommend

        table = _or_fail(mesh_study, out, CELLS, "2d", np=1)
        click.echo(f"results: {out / 'dambreak_mesh_study.csv'} and .png")
        click.echo(table.to_string(index=False))
        rec = recommend(table)
        click.echo("  no mesh puts the sensor-1 peak inside Lobovsky's band" if rec is None else
                   f"  recommended: cell {rec['cell_m'] * 1e3:g} mm ({rec['criterion']}: "
                   f"{rec['peak_pstar_S1']:.2f}), {rec['wall_time_s']:.0f} s")
        return
    from cfdemrun.studies.bench.collapse import bench_collapse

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
