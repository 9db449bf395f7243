"""The scene commands: collapse, slide, dambreak, settle, suspension, and run (a scene file of any family)."""
from __future__ import annotations

import math
from pathlib import Path

import click

from cfdemrun.errors import SceneError
from cfdemrun.scenefile import apply_sets

from .common import RunOptions, _fail, _plan_and_run, _preset, _refuse_if_held, common_options, main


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


# The largest relative change of the water volume a coupled run keeps within: round-off reads 1e-14
WATER_KEPT = 1e-9


def rest_line(s: dict) -> str:
    """The rest check's verdict, with how fast the front still went over its quiet window. In the
    viscous regime the check (scaled on sqrt(g h0)) passes while a column creeps, which a bare
    "at rest" hides (the small slide into water at 10 mPa s, Dec 25: at rest from T = 6.9, its front
    still moving 0.22 d per T)."""
    rest = s["rest"]
    if not rest["at_rest"]:
        return f"not at rest at T = {s['end_T']:.1f}" + (" (the cap rest.max_T)" if rest["cap_reached"] else "")
    line = (f"at rest from T = {rest['time_of_rest_T']:.1f}"
            + (f" (stopped at T = {rest['detected_T']:.1f})" if rest["stopped_at_rest"] else "")
            + f", the front moving {rest['front_creep_d_per_T']:.2f} d per T then")
    if s.get("regime", {}).get("regime") == "viscous":
        line += (" (viscous regime: the rest check is scaled on sqrt(g h0) and passes while a column creeps; "
                 "runout.csv shows whether it still moves)")
    return line


def fluid_lines(s: dict) -> list[str]:
    """The fluid's files and numbers, and a warning where the water or the grains left what the plan
    kept them in."""
    lines = ["fluid: water_surface.csv/surfaces.png, fluid_velocity.csv/fluid_velocity_T*.png, cfd/ (OpenFOAM "
             f"case); water volume change {s['fluid']['water_volume'].get('relative_change', 0):.1e}, "
             f"St {s['regime']['St']:.2f}, r {s['regime']['r']:.2f} ({s['regime']['regime']})"]
    change = s["fluid"]["water_volume"].get("max_relative_departure", 0)
    if change > WATER_KEPT:
        # walls all round but the atmosphere at the top, and the phase solve conserves to round-off
        # (1e-14 in every preset): what changes it is water leaving through the top
        lines.append(f"warning: the tank's water changed by up to {change:.1e} of its volume: water left through "
                     "the open top (at 50 mPa s the gate lifted a film up the small slide's 1 cm of air; "
                     "docs/physics.md, the viscous regime); give it more air with fluid.tank_height")
    outside = s["fluid"].get("grains_outside_fluid", {})
    if outside.get("max"):
        lines.append(f"warning: up to {outside['max']} of the {outside['of']} grains lay in cells cut out of the "
                     f"fluid mesh ({outside['exchanges']} exchanges) and felt no fluid force there: the lowest "
                     "grains on a slide's staircase incline; finer cells leave fewer (none on 1 mm cells for the "
                     "small slide; docs/physics.md, the slide's error budget)")
    mesh = s["fluid"]["mesh"]
    if not mesh["grains_stayed_on_fine_cells"]:
        lines.append(f"warning: grains reached x = {mesh['grains_furthest_m']:.3g} m, beyond the fine cells "
                     f"(to {mesh['fine_until_m']:.3g} m): the fluid saw them through larger cells there; "
                     "rerun without fluid.far_cell")
    return lines


def wave_lines(w: dict) -> list[str]:
    """The leading wave, and the impulse product laws on the slide's state at impact where a slide
    entered the water (families/granular/waves.py: its record holds the law, else why not)."""
    lines = [f"waves: waves.csv/waves.png; front Froude number Fr_f {w['froude_front']:.2f}, leading wave "
             f"A/h0 {w['A_over_h0']:.2f} at x = {w['headline_gauge_x_m'] or math.nan:.3g} m ({w['wave_kind']}; the "
             f"piston's bore {w['A_over_h0_piston_bore']:.2f}), arrival speed {w['arrival_speed_m_s']:.3g} m/s"]
    ip = w.get("impulse_product")
    if ip and "law" in ip:
        law, seen = ip["law"], ip["largest_gauge_crest"]
        lines.append(f"impulse product (Heller 2007): P {law['P']:.2f}, a_M/h {law['crest']:.2f} at x_M/h "
                     f"{law['location']:.1f}, {law['wave_type']}"
                     + (f"; the largest crest beyond the grains {seen['crest_over_h']:.2f} at x/h "
                        f"{seen['at_x_over_h']:.1f}" if seen else "")
                     + (f"; outside the laws' range: {', '.join(law['outside'])}" if law["outside"] else ""))
    elif ip:
        lines.append(f"impulse product: not evaluated, {ip['why']}")
    return lines


def _execute(data: dict, opts: RunOptions):
    result = _plan_and_run(lambda: apply_sets(data, list(opts.sets)), "granular", opts)
    if result is None:
        return
    s = result.summary
    click.echo(f"results: {result.path}")
    click.echo("  summary.json, runout.csv/.png, profiles.csv/.png, velocity_T*.png, forces_T*.png, vtk/")
    click.echo(f"  final runout {s['final_runout']:.3f}, final height / h0 {s['final_height_ratio']:.3f}, "
               f"{s['particles']['final']} particles, wall time {sum(s['timings_s'].values()):.0f} s")
    click.echo(f"  {rest_line(s)}")
    if "fluid" in s:
        for line in fluid_lines(s):
            click.echo(f"  {line}")
    if "waves" in s:
        for line in wave_lines(s["waves"]):
            click.echo(f"  {line}")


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
@click.option("--impulse", is_flag=True,
              help="with --into-water: a small slide that enters inside the impulse product laws' range "
                   "(preset slide_impulse: P about 0.5, gauges to 15 depths)")
@common_options
def slide(submerged, into_water, impulse, opts):
    """Granular slide down a 45 degree incline: dry (2.4.2, DEM only), --submerged (4.4.3, CFD-DEM) or
    --into-water (Pilvar et al.'s transitional slide: the still-water line below the mass; with --impulse
    a small slide inside the impulse product laws' range)."""
    if impulse and not into_water:
        _fail(SceneError(["--impulse: a slide into water's preset, give it with --into-water"]))
    _execute(_preset("slide_impulse") if impulse else _wet_preset("slide", submerged, into_water), opts)


@main.command("run")
@click.argument("scene_file", type=click.Path(dir_okay=False, path_type=Path))
@common_options
def run_file(scene_file, opts):
    """Run a scene of any family from a YAML file: a full scene, or 'preset: NAME' plus overrides
    (presets: collapse, collapse_submerged, collapse_into_water, slide, slide_submerged,
    slide_into_water, slide_impulse, dambreak, settle, suspension, fluidise);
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
