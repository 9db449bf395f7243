"""Scene 4 (thesis 4.4.1): one glass bead released in air above a water pool, run with
cfdemSolverVOF and compared with the single-sphere equation of motion (analytic.py).

render -> blockMesh, setFields (decomposePar) -> cfdemSolverVOF -> trajectory -> compare.
"""
from __future__ import annotations

import json
import math
import re
import os
import shutil
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from cfdemrun.engines.cfdem import solver_path
from cfdemrun.engines.process import mpi_command, run_engine
from cfdemrun.engines.watch import FoamLogWatch
from cfdemrun.errors import RunError, SceneError
from cfdemrun.io.logs import peak_memory, read_timing
from cfdemrun.templates import render_templates

from . import analytic
from .analytic import Fluid
from .plot import trajectory_plot

TEMPLATE_DIR = "cfdem/settle"
TRAJECTORY = "particle_trajectory.dat"


# Allowed (low, high] of the bead cases' scalar fields, SI units; a third item True makes the
# low end allowed too. Wide on purpose: they catch signs, zeros and unit slips, not physics
FIELD_RANGES = {
    "water_depth": (0.0, 1.0), "cell": (0.0, 0.1), "diameter": (0.0, 0.01), "density": (1.0, 2e4),
    "drop_height": (0.0, 1.0), "sigma": (0.0, 1.0, True), "dt_dem": (0.0, 1e-3),
    "end_time": (0.0, 100.0), "write_interval": (0.0, 100.0), "smoothing_radius": (0.0, 0.1),
    "void_fraction_min": (0.0, 1.0), "youngs": (1e3, 1e12), "poisson": (0.0, 0.5),
    "restitution": (0.0, 1.0), "friction": (0.0, 10.0, True),
    "coupling_interval": (1, 10_000, True), "cfd_steps_per_coupling": (1, 1000, True),
    "exchanges_per_cfd_step": (1, 100, True), "n_correctors": (1, 10, True), "n_outer": (1, 10, True),
    "n_particles": (1, 100_000, True),
}
# Cells a bead case may have (a bound, not a measurement: OpenFOAM takes of the order of 1 kB a
# cell, so this is a few GB)
MAX_CELLS = 2_000_000


def field_problems(case) -> list[str]:
    """One line per field of a bead case outside its range, then the mesh's size; empty if fine."""
    problems = []
    for name, (lo, hi, *closed) in FIELD_RANGES.items():
        if not hasattr(case, name):
            continue
        x = getattr(case, name)
        inside = (lo <= x <= hi) if closed else (lo < x <= hi)
        if not inside:
            problems.append(f"{name}: {x!r} is outside {lo:g} {'<=' if closed else '<'} {name} <= {hi:g}")
    if any(not 0 < b <= 1.0 for b in case.box):
        problems.append(f"box: {case.box} must be three lengths in 0 < x <= 1 m")
    if not problems:
        cells = math.prod(round(b / case.cell) for b in case.box)
        if cells > MAX_CELLS:
            problems.append(f"cell: {case.cell:g} m gives {cells:.3g} cells; at most {MAX_CELLS:.0e} fit "
                            f"(cell >= {max(case.box) / round(MAX_CELLS ** (1 / 3)):.2g} m for this box)")
        if case.void_fraction_model == "bigParticle" and case.smoothing_radius < max(case.cell, case.diameter):
            problems.append(f"smoothing_radius: {case.smoothing_radius:g} m must be at least the cell "
                            f"({case.cell:g} m) and the diameter ({case.diameter:g} m)")
    return problems


@dataclass(frozen=True)
class SettleCase:
    """Every number of the case; the templates only receive these (SI units)."""

    box: tuple[float, float, float] = (4e-3, 4e-3, 8e-3)
    water_depth: float = 4e-3
    cell: float = 0.25e-3
    diameter: float = 2e-4
    density: float = 2500.0
    drop_height: float = 1e-3          # centre above the free surface at release
    water: Fluid = field(default_factory=lambda: Fluid(1000.0, 1e-3))
    air: Fluid = field(default_factory=lambda: Fluid(1.0, 1e-5))
    sigma: float = 0.07
    dt_dem: float = 1e-5
    coupling_interval: int = 10        # DEM steps per exchange: 10 x 1e-5 s = 1e-4 s
    cfd_steps_per_coupling: int = 1    # CFD step = 1e-4 s (capillary limit on 0.25 mm: ~1.3e-4 s)
    exchanges_per_cfd_step: int = 1    # or a CFD step of several exchanges
    end_time: float = 0.2
    write_interval: float = 0.02
    void_fraction_model: str = "bigParticle"
    # bigParticle: 5 cells. A lone bead then keeps eps ~ 1 and sees little of its own wake
    # (terminal velocity +5.2 % at 3 cells, +2.5 % at 4, +1.8 % at 5 on the 0.25 mm mesh)
    smoothing_radius: float = 1.25e-3
    drag_model: str = "DiFelice"
    two_way: bool = True
    void_fraction_min: float = 0.3
    youngs: float = 5e6
    poisson: float = 0.45
    restitution: float = 0.9
    friction: float = 0.4
    n_correctors: int = 2

    @property
    def dt_cfd(self) -> float:
        return self.coupling_interval * self.dt_dem * self.exchanges_per_cfd_step / self.cfd_steps_per_coupling

    @property
    def release_height(self) -> float:
        return self.water_depth + self.drop_height

    def check(self) -> None:
        problems = field_problems(self)
        if problems:
            raise SceneError(problems)
        cells = [b / self.cell for b in self.box]
        if any(abs(n - round(n)) > 1e-6 for n in cells):
            problems.append(f"box {self.box} is not a whole number of cells of {self.cell} m")
        if not 0 < self.water_depth < self.release_height < self.box[2] - self.diameter:
            problems.append("release point must lie between the free surface and the top of the box")
        if self.void_fraction_model not in ("centre", "divided", "bigParticle"):
            problems.append(f"void_fraction_model '{self.void_fraction_model}': centre, divided or bigParticle")
        if self.drag_model not in ("DiFelice", "SchillerNaumann"):
            problems.append(f"drag_model '{self.drag_model}': DiFelice or SchillerNaumann")
        if min(self.cfd_steps_per_coupling, self.coupling_interval, self.exchanges_per_cfd_step) < 1:
            problems.append("coupling_interval, cfd_steps_per_coupling and exchanges_per_cfd_step must be at least 1")
        if self.cfd_steps_per_coupling > 1 and self.exchanges_per_cfd_step > 1:
            problems.append("cfd_steps_per_coupling and exchanges_per_cfd_step: one of the two must be 1")
        if self.end_time < self.dt_cfd:
            problems.append("end_time is shorter than one CFD step")
        if problems:
            raise SceneError(problems)


def case_from_overrides(pairs: list[str]) -> SettleCase:
    """SettleCase from 'field=value' strings (CLI), numbers coerced to the field's type."""
    case = SettleCase()
    changes = {}
    problems = []
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not hasattr(case, key) or key in ("water", "air", "box"):
            problems.append(f"'{pair}': expected field=value with a scalar field of SettleCase")
            continue
        kind = type(getattr(case, key))
        try:
            if kind is bool:
                if text.lower() not in ("true", "false"):
                    raise ValueError(text)
                changes[key] = text.lower() == "true"
            else:
                changes[key] = kind(float(text)) if kind is int else kind(text)
        except ValueError:
            problems.append(f"{key}: '{text}' is not a valid {kind.__name__}")
    if problems:
        raise SceneError(problems)
    return replace(case, **changes)


def _grids(nranks: int) -> tuple[list[int], list[int]]:
    """CFD and DEM split the box the same way: slabs along z."""
    return [1, 1, nranks], [1, 1, nranks]


def shared_context(case, nranks: int) -> dict:
    """Template values every coupled case shares: mesh, fluids, coupling, contact law."""
    return {
        "box": list(case.box),
        "cells": [int(round(b / case.cell)) for b in case.box],
        "water_depth": case.water_depth,
        "end_time": case.end_time,
        "dt_cfd": case.dt_cfd,
        "dt_dem": case.dt_dem,
        "write_interval": case.write_interval,
        "n_correctors": case.n_correctors,
        "nranks": nranks,
        "water": {"rho": case.water.rho, "nu": case.water.nu},
        "air": {"rho": case.air.rho, "nu": case.air.nu},
        "sigma": case.sigma,
        "gravity": analytic.G,
        "coupling_interval": case.coupling_interval,
        "void_fraction_model": case.void_fraction_model,
        "centre_max_ratio": 0.35,
        "divided_max_ratio": 1.0,
        "smoothing_radius": case.smoothing_radius,
        "drag_model": case.drag_model,
        "void_fraction_min": case.void_fraction_min,
        "two_way": case.two_way,
        "skin": case.diameter,
        "youngs": case.youngs,
        "poisson": case.poisson,
        "restitution": case.restitution,
        "friction": case.friction,
        "diameter": case.diameter,
        "density": case.density,
        "print_every": case.coupling_interval,
        "thermo_every": 100 * case.coupling_interval,
    }


def context(case: SettleCase, nranks: int) -> dict:
    cfd_grid, dem_grid = _grids(nranks)
    return shared_context(case, nranks) | {
        "cfd_grid": cfd_grid,
        "dem_grid": dem_grid,
        "start": [case.box[0] / 2, case.box[1] / 2, case.release_height],
        "trajectory_file": TRAJECTORY,
    }


def render(case: SettleCase, out: Path, nranks: int = 1) -> Path:
    """Writes the OpenFOAM case and the LIGGGHTS script into out."""
    case.check()
    return render_templates([TEMPLATE_DIR], context(case, nranks), out)


def run(case_dir: Path, nranks: int = 1, show_progress: bool = False) -> dict:
    """blockMesh, setFields, (decomposePar), cfdemSolverVOF; returns wall times [s]."""
    solver = solver_path()
    if not os.access(solver, os.X_OK):
        raise RunError(f"cfdemSolverVOF not built at {solver}: run 'scripts/build_solver.sh build'")
    logs = case_dir / "logs"
    logs.mkdir(exist_ok=True)
    walls = {}

    def step(name: str, argv: list[str], on_line=None) -> None:
        walls[name] = run_engine(argv, case_dir, logs / f"{name}.log", name, 1, on_line=on_line,
                                 show_progress=False)

    step("blockMesh", ["blockMesh"])
    step("setFields", ["setFields"])
    if nranks > 1:
        step("decomposePar", ["decomposePar", "-force"])
        argv = mpi_command(nranks, [str(solver), "-parallel"])
    else:
        argv = ["stdbuf", "-oL", str(solver)]
    # NaN, FOAM FATAL or a runaway Courant number stop it within one CFD step (exit code 3).
    watch = FoamLogWatch(read_end_time(case_dir), "cfdemSolverVOF", show_progress)
    try:
        step("cfdemSolverVOF", argv, watch.check)
    finally:
        watch.close()
    return walls


def read_end_time(case_dir: Path) -> float:
    """endTime from the rendered controlDict (for the progress bar)."""
    m = re.search(r"^\s*endTime\s+([^;\s]+)\s*;", (case_dir / "system" / "controlDict").read_text(), re.M)
    return float(m.group(1)) if m else 1.0


def read_trajectory(case_dir: Path) -> np.ndarray:
    """Columns t [s], z [m], w [m/s] from the LIGGGHTS fix print file (duplicates dropped)."""
    path = case_dir / TRAJECTORY
    if not path.exists():
        raise RunError(f"no particle trajectory at {path}; see {case_dir / 'log.liggghts'}")
    data = np.loadtxt(path, comments="#", ndmin=2)
    _, keep = np.unique(data[:, 0], return_index=True)
    return data[np.sort(keep)]


def compare(case: SettleCase, traj: np.ndarray) -> dict:
    """Terminal velocity in the settling window and trajectory error against the ODE."""
    t, z, w = traj[:, 0], traj[:, 1], traj[:, 2]
    law = case.drag_model
    v_t = analytic.terminal_velocity(law, case.diameter, case.density, case.water)
    tau = analytic.relaxation_time(law, case.diameter, case.density, case.water)
    z_ref, w_ref = analytic.fall(law, case.diameter, case.density, case.release_height,
                                 case.water_depth, case.water, case.air, t)

    # Settled: 8 relaxation times after the centre crossed the surface, 2 cells off the floor
    below = np.nonzero(z < case.water_depth)[0]
    if len(below) == 0:
        raise RunError("the particle never reached the water; run longer")
    t_entry = t[below[0]]
    window = (t > t_entry + 8 * tau) & (z > 2 * case.cell + case.diameter)
    if window.sum() < 5:
        raise RunError("too few samples in the settling window; run longer")
    v_meas = float(-np.mean(w[window]))
    entry_ref = np.nonzero(z_ref < case.water_depth)[0]
    return {
        "drag_law": law,
        "terminal_velocity_analytic_m_s": v_t,
        "terminal_velocity_measured_m_s": v_meas,
        "terminal_velocity_rel_error": (v_meas - v_t) / v_t,
        "relaxation_time_s": tau,
        "entry_time_s": float(t_entry),
        "entry_time_analytic_s": float(t[entry_ref[0]]) if len(entry_ref) else math.nan,
        "impact_speed_m_s": float(-w[below[0]]),
        # until the ODE bead (which has no floor) would touch the bottom
        "height_rmse_m": float(np.sqrt(np.mean((z - z_ref)[z_ref > case.diameter / 2] ** 2))),
        "window_s": [float(t[window][0]), float(t[window][-1])],
    }


def claim_case_dir(out: Path, force: bool) -> Path:
    """An empty run directory; an old coupled case is replaced only with force, anything else never."""
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        if not force:
            raise SceneError([f"out: {out} is not empty; choose another directory or pass --force"])
        if not (out / "system" / "controlDict").exists():
            raise SceneError([f"out: {out} is not a cfdemrun case directory; refusing to delete it"])
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)
    return out


def settle(out: Path, nranks: int = 1, case: SettleCase | None = None, force: bool = False) -> dict:
    """Render, run and compare scene 4; writes trajectory.csv and summary.json into out."""
    case = case or SettleCase()
    case.check()    # before the directory is claimed: a refused case removes nothing
    out = claim_case_dir(out, force)
    render(case, out, nranks)
    walls = run(out, nranks)
    traj = read_trajectory(out)
    summary = {"scene": "settle", "nranks": nranks, "case": _jsonable(case), "wall_s": walls}
    summary |= compare(case, traj)
    summary["timing"] = read_timing(out)
    summary["memory"] = peak_memory(out / "logs" / "cfdemSolverVOF.log")
    z_ref, w_ref = analytic.fall(case.drag_model, case.diameter, case.density, case.release_height,
                                 case.water_depth, case.water, case.air, traj[:, 0])
    table = np.column_stack([traj, z_ref, w_ref])
    np.savetxt(out / "trajectory.csv", table, delimiter=",",
               header="t_s,z_m,w_m_s,z_analytic_m,w_analytic_m_s", comments="")
    trajectory_plot(out / "trajectory.png", table, case.water_depth, summary["terminal_velocity_analytic_m_s"],
                    f"cfdemSolverVOF, {nranks} rank(s), {case.void_fraction_model}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def _jsonable(case: SettleCase) -> dict:
    d = asdict(case)
    d["dt_cfd"] = case.dt_cfd
    return d


__all__ = ["SettleCase", "claim_case_dir", "case_from_overrides", "settle", "render", "run", "read_trajectory", "compare"]
