"""What a finished bead case shows. The bead (settle): its track against the single-sphere equation
of motion (analytic.py): entry time, terminal velocity, height error. The suspension: particle
count, water volume sum(eps alpha1 V), the bed's settling and the water at rest above it."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cfdemrun.errors import RunError
from cfdemrun.io.dumps import read_print_file
from cfdemrun.io.foam import field_file, read_internal_scalar, read_internal_vector, read_probes, time_dirs
from cfdemrun.io.logs import peak_memory, rank_timing, read_timing, water_volumes
from cfdemrun.physics import G, sphere_volume

from . import analytic, darcy
from .case import FLUID_FORCE, STATS, TRAJECTORY
from .plan import BeadPlan
from .plot import trajectory_plot
from .scene import BeadScene, FluidisedBedScene, SettleScene, SuspensionScene
from .solve import SOLVER_LOG

# A bed whose pressure drop is short of this share of its buoyant weight is packed (the beads still)
PACKED = 0.9


def report(scene: BeadScene, plan: BeadPlan, out: Path) -> dict:
    """The summary of a finished case (also written as tables and a figure into out)."""
    summary = {"scene": scene.name, "nranks": plan.np}
    if isinstance(scene, FluidisedBedScene):
        summary |= _fluidise(scene, out)
    else:
        summary |= _settle(scene, plan, out) if isinstance(scene, SettleScene) else _suspension(scene, out)
    summary["timing"] = read_timing(out)
    summary["timing_over_ranks"] = rank_timing(out / SOLVER_LOG)
    summary["memory"] = peak_memory(out / SOLVER_LOG)
    return summary


def _settle(scene: SettleScene, plan: BeadPlan, out: Path) -> dict:
    traj = read_trajectory(out)
    summary = compare(scene, traj)
    z_ref, w_ref = analytic.fall(scene.drag_model, scene.diameter, scene.density, scene.release_height,
                                 scene.water_depth, scene.water, scene.air, traj[:, 0])
    table = np.column_stack([traj, z_ref, w_ref])
    np.savetxt(out / "trajectory.csv", table, delimiter=",",
               header="t_s,z_m,w_m_s,z_analytic_m,w_analytic_m_s", comments="")
    trajectory_plot(out / "trajectory.png", table, scene.water_depth, summary["terminal_velocity_analytic_m_s"],
                    f"cfdemSolverVOF, {plan.np} rank(s), {scene.void_fraction_model}")
    return summary


def _suspension(scene: SuspensionScene, out: Path) -> dict:
    stats = read_stats(out)
    vol = read_water_volume(out)
    v_t = analytic.terminal_velocity(scene.drag_model, scene.diameter, scene.density, scene.water)
    counts = stats[:, 1]
    bed_top = float(stats[-1, 3]) + scene.diameter / 2
    rest = fluid_at_rest(scene, out, bed_top)
    return {
        "particles_requested": scene.n_particles,
        "particles_first": int(counts[0]),
        "particles_min": int(counts.min()),
        "particles_max": int(counts.max()),
        "particles_last": int(counts[-1]),
        "water_volume_start_m3": float(vol[0]),
        "water_volume_end_m3": float(vol[-1]),
        "water_volume_rel_change": float((vol[-1] - vol[0]) / vol[0]),
        "water_volume_max_rel_dev": float(np.max(np.abs(vol - vol[0])) / vol[0]),
        "water_volume_nominal_m3": scene.box[0] * scene.box[1] * scene.water_depth
        - scene.n_particles * sphere_volume(scene.diameter),
        "terminal_velocity_m_s": v_t,
        "particle_speed_max_end_m_s": float(stats[-1, 4]),
        "particle_z_mean_start_m": float(stats[0, 2]),
        "particle_z_mean_end_m": float(stats[-1, 2]),
        "particle_z_mean_rate_end_m_s": _end_rate(stats[:, 0], stats[:, 2], SETTLED_WINDOW_S),
        "bed_top_m": bed_top,
        **{f"fluid_{k}": v for k, v in rest.items()},
        "fluid_max_U_above_bed_over_v_t": rest["max_U_water_above_bed_m_s"] / v_t,
    }


def _fluidise(scene: FluidisedBedScene, out: Path) -> dict:
    """Per inflow step: the pressure drop p_rgh(below) - p_rgh(above) averaged over the step's
    second half (fluidisation.csv), the fluid's force on the beads over the same half, the bed's
    height and its mean void fraction; and the bed before
    the flow: its height, and the buoyant weight per area it puts on the grid. A bed of height H
    on the grid has its beads' mean height at grid_z + H / 2."""
    t, p, _ = read_probes(out, "bedPressure", "p_rgh")
    stats = read_stats(out)
    force = read_print_file(out / FLUID_FORCE, "fluid force on the beads")
    dp = p[:, 0] - p[:, 1]
    area = scene.box[0] * scene.box[1]
    n = float(stats[0, 1])
    v_p = sphere_volume(scene.diameter)
    weight = n * v_p * (scene.density - scene.water.rho) * G / area
    # The fluid's force on the beads less their hydrostatic buoyancy, per area: the pressure drop
    # times the area when the exchange keeps momentum
    lift = (force[:, 1] - n * v_p * scene.water.rho * G) / area
    def second_half(times, start, slack=0.0):
        return (times >= start + scene.step_time / 2 - slack) & (times <= start + scene.step_time + slack)

    fields = time_dirs(out, "voidfraction")
    rows, start = [], scene.settle_time
    for u in scene.velocities:
        half, at, on = second_half(t, start), second_half(stats[:, 0], start), second_half(force[:, 0], start)
        top = 2 * (float(np.mean(stats[at, 2])) - scene.grid_z)
        # the void fraction written last in the step's second half, where the bed is packed (the
        # pressure drop short of the weight): a still bed, the Darcy network's
        written = [w for w in fields if second_half(w, start, slack=1e-9)]
        mean_dp = float(np.mean(dp[half]))
        last = fields[max(written)] if written else None
        eps = read_internal_scalar(last / "voidfraction", math.prod(scene.cells)) if last else None
        low, high = _layer_flux(scene, last, eps, u) if last else (None, None)
        rows.append({"u_m_s": u, "dp_Pa": mean_dp, "dp_std_Pa": float(np.std(dp[half])),
                     "darcy_dp_Pa": _darcy_dp(scene, eps, u) if last and mean_dp < PACKED * weight else None,
                     "layer_flux_min": low, "layer_flux_max": high,
                     "fluid_force_Pa": float(np.mean(lift[on])),
                     "bed_height_m": top, "bed_void_fraction": 1 - n * v_p / (area * top)})
        start += scene.step_time
    settled = (stats[:, 0] >= scene.settle_time - 0.02) & (stats[:, 0] <= scene.settle_time)
    rest = (t >= scene.settle_time - 0.02) & (t <= scene.settle_time)
    bed_top = 2 * (float(np.mean(stats[settled, 2])) - scene.grid_z)
    columns = list(rows[0])
    np.savetxt(out / "fluidisation.csv", [[math.nan if r[k] is None else r[k] for k in columns] for r in rows],
               delimiter=",", header=",".join(columns), comments="", fmt="%.12g")
    return {
        "particles_first": int(stats[0, 1]), "particles_last": int(stats[-1, 1]),
        "bed_height_settled_m": bed_top, "bed_void_fraction_settled": 1 - n * v_p / (area * bed_top),
        "bed_buoyant_weight_Pa": weight, "dp_settled_Pa": float(np.mean(dp[rest])) if rest.any() else None,
        "steps": rows,
    }


def _layer_flux(scene: FluidisedBedScene, written: Path, eps: np.ndarray, u: float) -> tuple[float, float]:
    """The least and the largest over the column's cell layers of the layer mean of eps U_z, over u,
    in the fields written at that time (eps: its void fraction, one value a cell). Through a still bed every layer carries the inflow, so both
    are 1 unless the cells' velocity holds a cell-to-cell mode the faces' flux does not (the cell
    form's 0.63-1.44 in the clear water under a packed bed, docs/physics.md); in a moving bed the
    grains' own displacement flux is in it too."""
    nx, ny, nz = scene.cells
    flux = (eps * read_internal_vector(written / "U", eps.size)[:, 2]).reshape(nz, ny * nx).mean(axis=1) / u
    return float(flux.min()), float(flux.max())


def _darcy_dp(scene: FluidisedBedScene, eps: np.ndarray, u: float) -> float:
    """The pressure drop between the probes of the steady Darcy flow at u through a void fraction
    field as written (one value a cell), the beads held still (darcy.py): a packed bed's, cell for cell."""
    nx, ny, nz = scene.cells
    below, above = (tuple(int(c / scene.cell) for c in reversed(point)) for point in scene.probe_points())
    return darcy.pressure_drop(eps.reshape(nz, ny, nx), scene.cell, u, scene.diameter, scene.water.mu,
                               scene.water.rho, below, above)


def read_trajectory(case_dir: Path) -> np.ndarray:
    """Columns t [s], z [m], w [m/s] of the bead."""
    return read_print_file(case_dir / TRAJECTORY, "particle trajectory")


def compare(scene: SettleScene, traj: np.ndarray) -> dict:
    """Terminal velocity in the settling window and trajectory error against the ODE."""
    t, z, w = traj[:, 0], traj[:, 1], traj[:, 2]
    law = scene.drag_model
    v_t = analytic.terminal_velocity(law, scene.diameter, scene.density, scene.water)
    tau = analytic.relaxation_time(law, scene.diameter, scene.density, scene.water)
    z_ref, w_ref = analytic.fall(law, scene.diameter, scene.density, scene.release_height,
                                 scene.water_depth, scene.water, scene.air, t)

    # Settled: 8 relaxation times after the centre crossed the surface, 2 cells off the floor
    below = np.nonzero(z < scene.water_depth)[0]
    if len(below) == 0:
        raise RunError("the particle never reached the water; run longer")
    t_entry = t[below[0]]
    window = (t > t_entry + 8 * tau) & (z > 2 * scene.cell + scene.diameter)
    if window.sum() < 5:
        raise RunError("too few samples in the settling window; run longer")
    v_meas = float(-np.mean(w[window]))
    entry, entry_ref = _crossing(t, z, w, scene.water_depth), _crossing(t, z_ref, w_ref, scene.water_depth)
    # until the ODE bead (which has no floor) would touch the bottom; the speed away from the floor's
    # cushion of water (the settling window's 2 cells and a diameter), which the ODE does not have
    free = z_ref > scene.diameter / 2
    aloft = (z > 2 * scene.cell + scene.diameter) & (z_ref > 2 * scene.cell + scene.diameter)
    return {
        "drag_law": law,
        "terminal_velocity_analytic_m_s": v_t,
        "terminal_velocity_measured_m_s": v_meas,
        "terminal_velocity_rel_error": (v_meas - v_t) / v_t,
        "relaxation_time_s": tau,
        "entry_time_s": entry[0],
        "entry_time_analytic_s": entry_ref[0],
        "impact_speed_m_s": entry[1],
        "impact_speed_analytic_m_s": entry_ref[1],
        "height_rmse_m": float(np.sqrt(np.mean((z - z_ref)[free] ** 2))),
        "velocity_rmse_m_s": float(np.sqrt(np.mean((w - w_ref)[aloft] ** 2))),
        "window_s": [float(t[window][0]), float(t[window][-1])],
    }


def _crossing(t: np.ndarray, z: np.ndarray, w: np.ndarray, level: float) -> tuple[float, float]:
    """When the centre first passes below level, and its speed then (linear between samples)."""
    below = np.nonzero(z < level)[0]
    if len(below) == 0 or below[0] == 0:
        return math.nan, math.nan
    i = below[0]
    f = (z[i - 1] - level) / (z[i - 1] - z[i])
    return float(t[i - 1] + f * (t[i] - t[i - 1])), float(-(w[i - 1] + f * (w[i] - w[i - 1])))


def read_stats(case_dir: Path) -> np.ndarray:
    """Columns t, n, z_mean, z_max, v_max, vz_mid, n_mid of the suspension (case.STATS)."""
    return read_print_file(case_dir / STATS, "particle statistics")


def read_water_volume(case_dir: Path) -> np.ndarray:
    """sum(eps alpha1 V) [m3] as the solver prints it: at t = 0, then after each alpha solve."""
    log = case_dir / SOLVER_LOG
    values = water_volumes([log])
    if len(values) < 2:
        raise RunError(f"no 'Water volume' lines in {log}: solver too old?")
    return np.array(values)


def cell_centres(scene: SuspensionScene) -> np.ndarray:
    """blockMesh order of the single block: x fastest, then y, then z."""
    n = [int(round(b / scene.cell)) for b in scene.box]
    axes = [(np.arange(k) + 0.5) * scene.cell for k in n]
    Z, Y, X = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def fluid_at_rest(scene: SuspensionScene, case_dir: Path, bed_top: float) -> dict:
    """max |U| at the last written time: in the water above the bed (one smoothing radius
    over its top, where eps = 1), in all the water, and in the whole box (air included)."""
    times = time_dirs(case_dir, "U")
    t_last = max(times)
    d = times[t_last]
    C = cell_centres(scene)
    n = len(C)
    U = np.linalg.norm(read_internal_vector(d / "U", n), axis=1)
    alpha = read_internal_scalar(d / "alpha.water", n)
    eps = read_internal_scalar(d / "voidfraction", n) if field_file(d / "voidfraction").exists() else np.ones(n)
    water = alpha > 0.5
    above = water & (C[:, 2] > bed_top + scene.smoothing_radius)
    if not above.any():
        raise RunError("no water cells above the bed: bed too high for the water depth")
    return {
        "time_s": t_last,
        "max_U_water_above_bed_m_s": float(U[above].max()),
        "max_U_water_m_s": float(U[water].max()),
        "max_U_all_m_s": float(U.max()),
        "min_voidfraction": float(eps.min()),
        "cells_above_bed": int(above.sum()),
    }


# The bed's mean height is judged over this last stretch of the run [s]
SETTLED_WINDOW_S = 0.02


def _end_rate(t, z, window: float) -> float:
    """Mean rate of change of z over the last `window` seconds of t."""
    start = min(int(np.searchsorted(t, t[-1] - window - 1e-12)), len(t) - 2)
    return float((z[-1] - z[start]) / (t[-1] - t[start]))
