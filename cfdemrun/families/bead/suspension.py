"""Many-particle check of cfdemSolverVOF (issue 4): a suspension of glass beads settles to a
bed in a closed water column with an air layer on top.

Closed on all six sides, so the water volume sum(eps alpha1 V) - the quantity the
eps*alpha1 transport conserves - may change only by numerical error; the particle count
must stay; and once the bed has settled the fluid above it must come back to rest.

Built on scene 4 (settle.py): the same templates, except the closed walls, the pressure
reference and the DEM script (insert/pack, all-wall box), and the same runner.
"""
from __future__ import annotations

import json
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from cfdemrun.engines.process import run_engine
from cfdemrun.errors import RunError, SceneError
from cfdemrun.io.foam import read_internal_scalar, read_internal_vector, time_dirs
from cfdemrun.io.logs import read_timing
from cfdemrun.templates import render_templates

from . import analytic
from .analytic import Fluid
from .settle import TEMPLATE_DIR as SETTLE_TEMPLATES
from .settle import claim_case_dir, field_problems, shared_context
from .settle import run as run_settle_case

TEMPLATE_DIR = "cfdem/suspension"
STATS = "particle_stats.dat"
WATER_VOLUME = re.compile(r"^Water volume sum\(eps alpha1 V\) = (\S+)")


@dataclass(frozen=True)
class SuspensionCase:
    """Every number of the case (SI units)."""

    box: tuple[float, float, float] = (2e-3, 2e-3, 4e-3)
    water_depth: float = 3e-3
    cell: float = 0.25e-3
    diameter: float = 2e-4
    density: float = 2500.0
    n_particles: int = 200
    fill_z: tuple[float, float] = (1.2e-3, 2.2e-3)   # suspension layer at t = 0
    water: Fluid = field(default_factory=lambda: Fluid(1000.0, 1e-3))
    air: Fluid = field(default_factory=lambda: Fluid(1.0, 1e-5))
    sigma: float = 0.07
    dt_dem: float = 5e-6
    coupling_interval: int = 20        # 20 x 5e-6 s = 1e-4 s = one CFD step
    cfd_steps_per_coupling: int = 1
    end_time: float = 0.3
    write_interval: float = 0.05
    void_fraction_model: str = "bigParticle"
    smoothing_radius: float = 0.75e-3  # 3 cells
    drag_model: str = "DiFelice"
    two_way: bool = True
    void_fraction_min: float = 0.3
    youngs: float = 5e6
    poisson: float = 0.45
    restitution: float = 0.5
    friction: float = 0.4
    n_correctors: int = 2
    n_outer: int = 2
    seeds: tuple[int, int, int] = (15485863, 32452843, 86028121)

    @property
    def dt_cfd(self) -> float:
        return self.coupling_interval * self.dt_dem / self.cfd_steps_per_coupling

    def check(self) -> None:
        problems = field_problems(self)
        if problems:
            raise SceneError(problems)
        cells = [b / self.cell for b in self.box]
        if any(abs(n - round(n)) > 1e-6 for n in cells):
            problems.append(f"box {self.box} is not a whole number of cells of {self.cell} m")
        lo, hi = self.fill_z
        if not self.diameter < lo < hi <= self.water_depth - self.diameter:
            problems.append("the suspension layer must lie in the water, above the floor")
        if not 0 < self.water_depth < self.box[2] - self.cell:
            problems.append("leave an air layer of at least one cell under the lid")
        if self.n_particles < 1:
            problems.append("n_particles must be at least 1")
        if self.end_time < self.dt_cfd:
            problems.append("end_time is shorter than one CFD step")
        if problems:
            raise SceneError(problems)


def context(case: SuspensionCase, nranks: int) -> dict:
    m = 0.05 * case.diameter      # all_in insertion: keep beads off the side walls
    return shared_context(case, nranks) | {
        "n_outer": case.n_outer,
        # Slabs along x, not z as in scene 4: a z slab boundary through the suspension layer
        # left insert/pack (all_in, per-rank share) 175 of 200 beads on 2 ranks
        "cfd_grid": [nranks, 1, 1],
        "dem_grid": [nranks, 1, 1],
        "n_particles": case.n_particles,
        "fill": [m, case.box[0] - m, m, case.box[1] - m, case.fill_z[0], case.fill_z[1]],
        "seeds": list(case.seeds),
        "p_ref_point": [case.cell / 2, case.cell / 2, case.box[2] - case.cell / 2],   # a cell centre in the air
        "stats_file": STATS,
    }


def render(case: SuspensionCase, out: Path, nranks: int = 1) -> Path:
    case.check()
    return render_templates([SETTLE_TEMPLATES, TEMPLATE_DIR], context(case, nranks), out)


def run(case_dir: Path, nranks: int = 1) -> dict:
    walls = run_settle_case(case_dir, nranks)
    if nranks > 1:
        walls["reconstructPar"] = run_engine(["reconstructPar", "-latestTime"], case_dir,
                                             case_dir / "logs" / "reconstructPar.log", "reconstructPar", 1,
                                             show_progress=False)
    return walls


# The bed's mean height is judged over this last stretch of the run [s]
SETTLED_WINDOW_S = 0.02


def _end_rate(t, z, window: float) -> float:
    """Mean rate of change of z over the last `window` seconds of t."""
    start = min(int(np.searchsorted(t, t[-1] - window - 1e-12)), len(t) - 2)
    return float((z[-1] - z[start]) / (t[-1] - t[start]))


def read_stats(case_dir: Path) -> np.ndarray:
    """Columns t, n, z_mean, z_max, v_max of the LIGGGHTS fix print file."""
    path = case_dir / STATS
    if not path.exists():
        raise RunError(f"no particle statistics at {path}; see {case_dir / 'log.liggghts'}")
    data = np.loadtxt(path, comments="#", ndmin=2)
    _, keep = np.unique(data[:, 0], return_index=True)
    return data[np.sort(keep)]


def read_water_volume(case_dir: Path) -> np.ndarray:
    """sum(eps alpha1 V) [m3] as the solver prints it: at t = 0, then after each alpha solve."""
    log = case_dir / "logs" / "cfdemSolverVOF.log"
    values = [float(m.group(1)) for line in log.read_text(errors="replace").splitlines()
              if (m := WATER_VOLUME.match(line))]
    if len(values) < 2:
        raise RunError(f"no 'Water volume' lines in {log}: solver too old?")
    return np.array(values)


def cell_centres(case: SuspensionCase) -> np.ndarray:
    """blockMesh order of the single block: x fastest, then y, then z."""
    n = [int(round(b / case.cell)) for b in case.box]
    axes = [(np.arange(k) + 0.5) * case.cell for k in n]
    Z, Y, X = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def fluid_at_rest(case: SuspensionCase, case_dir: Path, bed_top: float) -> dict:
    """max |U| at the last written time: in the water above the bed (one smoothing radius
    over its top, where eps = 1), in all the water, and in the whole box (air included)."""
    times = time_dirs(case_dir, "U")
    t_last = max(times)
    d = times[t_last]
    C = cell_centres(case)
    n = len(C)
    U = np.linalg.norm(read_internal_vector(d / "U", n), axis=1)
    alpha = read_internal_scalar(d / "alpha.water", n)
    eps = read_internal_scalar(d / "voidfraction", n) if (d / "voidfraction").exists() else np.ones(n)
    water = alpha > 0.5
    above = water & (C[:, 2] > bed_top + case.smoothing_radius)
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


def suspension(out: Path, nranks: int = 1, case: SuspensionCase | None = None, force: bool = False) -> dict:
    """Render, run and measure; writes summary.json into out."""
    case = case or SuspensionCase()
    case.check()    # before the directory is claimed: a refused case removes nothing
    out = claim_case_dir(out, force)
    render(case, out, nranks)
    walls = run(out, nranks)

    stats = read_stats(out)
    vol = read_water_volume(out)
    v_t = analytic.terminal_velocity(case.drag_model, case.diameter, case.density, case.water)
    counts = stats[:, 1]
    bed_top = float(stats[-1, 3]) + case.diameter / 2
    rest = fluid_at_rest(case, out, bed_top)
    summary = {
        "scene": "suspension",
        "nranks": nranks,
        "case": asdict(case) | {"dt_cfd": case.dt_cfd},
        "wall_s": walls,
        "particles_requested": case.n_particles,
        "particles_first": int(counts[0]),
        "particles_min": int(counts.min()),
        "particles_max": int(counts.max()),
        "particles_last": int(counts[-1]),
        "water_volume_start_m3": float(vol[0]),
        "water_volume_end_m3": float(vol[-1]),
        "water_volume_rel_change": float((vol[-1] - vol[0]) / vol[0]),
        "water_volume_max_rel_dev": float(np.max(np.abs(vol - vol[0])) / vol[0]),
        "water_volume_nominal_m3": case.box[0] * case.box[1] * case.water_depth
        - case.n_particles * np.pi / 6 * case.diameter ** 3,
        "terminal_velocity_m_s": v_t,
        "particle_speed_max_end_m_s": float(stats[-1, 4]),
        "particle_z_mean_start_m": float(stats[0, 2]),
        "particle_z_mean_end_m": float(stats[-1, 2]),
        "particle_z_mean_rate_end_m_s": _end_rate(stats[:, 0], stats[:, 2], SETTLED_WINDOW_S),
        "bed_top_m": bed_top,
        **{f"fluid_{k}": v for k, v in rest.items()},
        "fluid_max_U_above_bed_over_v_t": rest["max_U_water_above_bed_m_s"] / v_t,
        "timing": read_timing(out),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


__all__ = ["SuspensionCase", "suspension", "render", "run", "read_stats", "read_water_volume", "fluid_at_rest"]
