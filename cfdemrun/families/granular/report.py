"""Turns a finished run's dumps into CSV tables, PNG plots, VTK files and summary.json."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun import physics
from cfdemrun.io import vtk
from cfdemrun.io.dumps import frames, read_frame
from cfdemrun.io.logs import rest_step
from cfdemrun.post import fields
from cfdemrun.post import mass
from cfdemrun.post import plots
from cfdemrun.post import reference
from cfdemrun.post.regimes import fit_regimes
from cfdemrun.rundir import Result

from .budget import numerical_error
from .fluid_case import CFD_DIR
from .fluid_report import report_fluid
from .packing import interior_fraction
from .plan import Plan
from .scene import Scene
from .shape import floor_height
from .pore_pressure import pore_pressure_plot, pore_pressure_summary, pore_pressure_table
from .waves import wave_summary, waves_plot

STATIC_SPEED_FRACTION = 0.01  # of sqrt(g h0): slower cells count as static (non-yielded)


def _xyz(frame: dict) -> np.ndarray:
    return np.column_stack([frame["x"], frame["y"], frame["z"]])


def runout_series(scene: Scene, plan: Plan, out: Path) -> pd.DataFrame:
    d, w, l0 = scene.material.diameter, scene.geometry.width, scene.geometry.column_length
    rows, seen = [], set()
    paths = frames(out / "front") + frames(out / "snapshots")[-1:]
    for path in paths:
        step, fr = read_frame(path)
        if step in seen:
            continue
        seen.add(step)
        xyz = _xyz(fr)
        in_mass = mass.connected_mass(xyz, d, w)
        front = float(xyz[in_mass, 0].max() + d / 2)
        t = step * plan.timestep
        rows.append({"t": t, "T": t / plan.time_unit, "front_x": front, "runout": (front - l0) / l0,
                     "particles": len(xyz), "in_mass": int(in_mass.sum())})
    return pd.DataFrame(rows).sort_values("t", ignore_index=True)





def report(scene: Scene, plan: Plan, out: Path, status: dict):
    d, g = scene.material.diameter, scene.geometry
    h0, l0 = scene.height_scale, g.column_length
    t_unit = plan.time_unit
    runout = runout_series(scene, plan, out)
    runout.to_csv(out / "runout.csv", index=False)

    snaps, snap_time = {}, {}
    for path in frames(out / "snapshots"):
        step, fr = read_frame(path)
        T = round(step * plan.timestep / t_unit, 2)
        snaps[T], snap_time[T] = fr, step * plan.timestep
    if not snaps:
        raise FileNotFoundError(f"no snapshots in {out / 'snapshots'}")
    T_final = max(snaps)
    first = snaps[min(snaps)]
    final = snaps[T_final]

    def nearest(T):
        return snaps[min(snaps, key=lambda s: abs(s - T))]

    profile_rows = []
    for T in [*scene.outputs.profiles_T, T_final]:
        fr = nearest(T)
        m = mass.connected_mass(_xyz(fr), d, g.width)
        xc, top = mass.surface_profile(fr["x"][m], fr["z"][m], d, g.tank_length)
        label = "final" if T == T_final else f"T = {T:g}"
        profile_rows.append(pd.DataFrame({"label": label, "T": T, "x": xc, "height": top}))
    profiles = pd.concat(profile_rows, ignore_index=True)
    profiles.to_csv(out / "profiles.csv", index=False)

    static = STATIC_SPEED_FRACTION * math.sqrt(physics.G * h0)
    cell = 2.5 * d
    vel_rows = []
    for T in [*scene.outputs.velocity_T, T_final]:
        grid = fields.velocity_grid(nearest(T), cell, static)
        grid.insert(0, "T", T)
        vel_rows.append(grid)
    velocity = pd.concat(vel_rows, ignore_index=True)
    velocity.to_csv(out / "velocity.csv", index=False)

    force_tables = {}
    for path in frames(out / "forces"):
        step, local = read_frame(path)
        T = round(step * plan.timestep / t_unit, 2)
        contacts = fields.normal_forces(local)
        contacts.to_csv(out / f"forces_T{T:g}.csv", index=False)
        force_tables[T] = contacts

    # Headline numbers.
    xc, top_final = mass.surface_profile(final["x"], final["z"], d, g.tank_length)
    base = floor_height(scene, xc)
    n0, n_end = len(first["x"]), len(final["x"])
    xc0, top0 = mass.surface_profile(first["x"], first["z"], d, l0)
    speed_final = np.sqrt(final["vx"] ** 2 + final["vy"] ** 2 + final["vz"] ** 2)
    area0 = l0 * h0 if g.kind == "collapse" else 0.5 * l0 * h0
    packing0 = n0 * physics.sphere_volume(d) / (area0 * g.width)
    summary = {
        "scene": scene.name,
        "kind": g.kind,
        "engines": plan.engines,
        "width_m": g.width,
        "particles": {"initial": n0, "final": n_end, "conserved": n0 == n_end},
        "initial_packing_fraction": packing0,
        "packing": {"requested": scene.numerics.packing,
                    "interior": interior_fraction(scene, first["x"], first["y"], first["z"], plan.trim_height + d / 2),
                    "preparation": plan.preparation},
        "initial_height_m": float(np.nanmax(top0)),
        "h0_m": h0,
        "aspect_ratio": h0 / l0,
        "final_runout": float(runout["runout"].iloc[-1]),
        "final_runout_m": float(runout["front_x"].iloc[-1] - l0),
        "final_height_m": float(np.nanmax(top_final - base)),
        "final_height_ratio": float(np.nanmax(top_final - base) / h0),
        "deposit_angle_deg": mass.deposit_angle(xc, top_final, base),
        "final_mean_speed_m_s": float(speed_final.mean()),
        "final_max_speed_m_s": float(speed_final.max()),
        "static_speed_m_s": static,
        "rest": rest_summary(scene, plan, out, runout),
        "front_regimes": _front_regimes(scene, runout),
        "regime": _regime(scene, packing0, h0),
        "time_unit_s": t_unit,
        "end_T": T_final,
        "plan": {"timestep_s": plan.timestep, "rayleigh_fraction": plan.rayleigh_fraction,
                 "particles_inserted": plan.particles_inserted, "np": plan.np,
                 "grids": {s.name: s.grid for s in plan.stages}, "warnings": plan.warnings},
    }
    if g.kind == "collapse":
        a = h0 / l0
        summary["reference"] = {
            "runout_lube2005": reference.collapse_runout(a),
            "runout_range_published": [c * a for c in reference.RUNOUT_COEFF_RANGE],
            "final_height_ratio_lube2005": reference.collapse_final_height_ratio(a),
        }
    if force_tables:
        summary["normal_force_by_layer"] = {
            f"T{T:g}": fields.force_depth_profile(c).to_dict(orient="list") for T, c in force_tables.items()
        }

    if scene.outputs.vtk:
        (out / "vtk").mkdir(exist_ok=True)
        series = []
        for T, fr in snaps.items():
            vtp = out / "vtk" / f"particles_T{T:05.2f}.vtp"
            vtk.write_particles(vtp, fr)
            series.append((snap_time[T], vtp))
        # one time series for ParaView (seconds after the gate opens: the fluid case's time too)
        vtk.write_series(out / "particles.pvd", series)
    if scene.outputs.plots:
        _plots(scene, out, runout, profiles, velocity, force_tables, summary, cell)
    tables = {"runout": runout, "profiles": profiles, "velocity": velocity}
    if scene.fluid:
        tables |= report_fluid(scene, plan, out, summary, profiles, runout)
        summary["numerical_error"] = numerical_error(scene)
    if scene.fluid and scene.fluid.gauges_x:
        summary["waves"], tables["waves"] = wave_summary(scene, plan, out, runout)
        tables["waves"].to_csv(out / "waves.csv", index=False)
        if scene.outputs.plots:
            w = summary["waves"]
            waves_plot(out / "waves.png", tables["waves"], w, t_unit,
                       f"{scene.name}: h0 = {1e3 * w['water_depth_m']:.3g} mm, Fr_f = {w['froude_front']:.2f}, "
                       f"A/h0 = {w['A_over_h0']:.2f} (piston bore {w['A_over_h0_piston_bore']:.2f})")
    if scene.fluid and plan.fluid.pore_probes:
        tables["pore_pressure"] = pore_pressure_table(scene, plan, out)
        tables["pore_pressure"].to_csv(out / "pore_pressure.csv", index=False)
        summary["pore_pressure"] = pore_pressure_summary(scene, plan, tables["pore_pressure"])
        if scene.outputs.plots:
            pore_pressure_plot(out / "pore_pressure.png", tables["pore_pressure"], summary["pore_pressure"],
                               f"{scene.name}: excess pore pressure, packed {summary['initial_packing_fraction']:.3f}")
    return Result(out, summary, tables)


def rest_summary(scene: Scene, plan: Plan, out: Path, runout: pd.DataFrame) -> dict:
    """When the release's rest check (plan.rest) found the mass at rest: time_of_rest_T is the
    start of the quiet window, detected_T its end (where end_T 'auto' stops the run). The mass's
    front may still creep inside the criterion: front_creep_d_per_T is how fast it went over the
    window (issue 40: on the floor of friction 0.1 the small submerged column's front still went
    0.3-0.47 d per T there, against the criterion's 0.5; the dry column's 0.03)."""
    step = rest_step(out / CFD_DIR / "log.liggghts" if scene.fluid else out / "log.release")
    detected = None if step is None else step * plan.timestep / plan.time_unit
    rest = plan.rest
    window = rest["window_checks"] * rest["check_every_T"]
    start = creep = None
    if step is not None:
        start = detected - window
        front = np.interp([start, detected], runout["T"], runout["front_x"])
        creep = float((front[1] - front[0]) / scene.material.diameter / window)
    return {
        "at_rest": step is not None,
        "time_of_rest_T": start,
        "detected_T": detected,
        "front_creep_d_per_T": creep,
        "stopped_at_rest": rest["stop"] and step is not None,
        "cap_T": rest["cap_T"],
        "cap_reached": rest["stop"] and step is None,
        "criterion": {"max_rms_speed_m_s": rest["max_rms_speed_m_s"], "max_front_move_m": rest["max_front_move_m"],
                      "window_T": window},
    }


def _regime(scene: Scene, packing: float, h0: float) -> dict:
    """Courrech du Pont's St and r for the ambient fluid (water when submerged, else air), and under
    water the column's Darcy drainage speed and its ratio to sqrt(g h0)."""
    g, m, f = scene.geometry, scene.material, scene.fluid
    sin_theta = 1.0 if g.kind == "collapse" else math.sin(math.radians(g.slope_angle_deg))
    rho_f, mu_f = (f.water_density, f.water_viscosity) if f else (1.204, 1.813e-5)
    numbers = {"fluid": "water" if f else "air"} | physics.regime_numbers(m.diameter, m.density, rho_f, mu_f, sin_theta)
    if f:
        drainage = physics.darcy_drainage_speed(m.diameter, packing, m.density, rho_f, mu_f)
        numbers |= {"drainage_speed_m_s": drainage, "drainage_over_sqrt_gh0": drainage / math.sqrt(physics.G * h0)}
    return numbers


def _front_regimes(scene: Scene, runout: pd.DataFrame) -> dict | None:
    """The fitted regime boundaries of the front (post.regimes), beside the thesis's where it gives them."""
    try:
        fit = fit_regimes(runout["T"], runout["runout"])
    except ValueError:
        return None   # too few samples for a fit
    thesis = reference.THESIS_REGIMES_T.get((scene.geometry.kind, bool(scene.fluid)))
    return fit.as_dict() | {"thesis_T": list(thesis) if thesis else None}


def _plots(scene, out, runout, profiles, velocity, force_tables, summary, cell):
    g = scene.geometry
    r = summary["front_regimes"]
    fitted = (r["accel_end_T"], r["decel_start_T"]) if r else None
    if g.kind == "collapse":
        ref = summary["reference"]["runout_lube2005"]
        plots.runout_plot(out / "runout.png", runout,
                          f"{'CFD-DEM, submerged' if scene.fluid else 'DEM'}, a = {summary['aspect_ratio']:.2f}", ref,
                          "Lube et al. 2005 (dry): 1.2 a", fitted,
                          r"$(L - l_0) / l_0$", band=tuple(summary["reference"]["runout_range_published"]),
                          band_label="dry, published 1.2 a - 1.8 a")
    else:
        plots.runout_plot(out / "runout.png", runout, "CFD-DEM submerged slide" if scene.fluid else "DEM slide", None,
                          "", fitted, r"$(l - l_g) / l_g$")
    xs = np.linspace(0, g.tank_length, 200)
    plots.profiles_plot(out / "profiles.png", profiles, (xs, floor_height(scene, xs)))
    for T, grid in velocity.groupby("T"):
        plots.velocity_plot(out / f"velocity_T{T:g}.png", grid, cell, f"{scene.name}: velocity at T = {T:g}")
    for T, contacts in force_tables.items():
        plots.forces_plot(out / f"forces_T{T:g}.png", contacts, f"{scene.name}: normal contact forces at T = {T:g}")
