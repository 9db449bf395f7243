"""The dam-break plan: mesh, time-step control, sampling and decomposition, decided before launch.

Pure Python: the block layout puts faces on the column's edges (so setFields fills exactly
0.6 m x 0.3 m of water), the probe points sit at cell centres (a probe reads its cell's value,
so a column of probes integrates to the water depth exactly), and the time step is left to
interFoam's Courant control (maxCo <= 1) with a cap from the dam-break front speed.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field

from cfdemrun.disk import OutputSize, human
from cfdemrun.errors import SceneError
from cfdemrun.physics import G

from .scene import DamBreakScene

MAX_CELLS = 20_000_000


@dataclass
class Axis:
    """One mesh direction: block edges and the cell count of each block."""

    edges: list[float]
    cells: list[int]

    @property
    def centres(self) -> list[float]:
        out = []
        for lo, hi, n in zip(self.edges, self.edges[1:], self.cells):
            out += [lo + (i + 0.5) * (hi - lo) / n for i in range(n)]
        return out

    @property
    def sizes(self) -> list[float]:
        out = []
        for lo, hi, n in zip(self.edges, self.edges[1:], self.cells):
            out += [(hi - lo) / n] * n
        return out

    @property
    def count(self) -> int:
        return sum(self.cells)

    def cell_of(self, x: float) -> int:
        """Index of the cell holding x (the lower one on a face)."""
        centres, sizes = self.centres, self.sizes
        for i, (c, h) in enumerate(zip(centres, sizes)):
            if x <= c + h / 2 + 1e-12:
                return i
        return len(centres) - 1


@dataclass
class Plan:
    engines: list[str]
    solver: str
    np: int
    decomposition: dict
    x: Axis
    y: Axis
    z: Axis
    n_cells: int
    thickness: float
    height_scale: float
    time_unit: float
    end_time: float
    rho_g_H: float
    front_speed_bound: float
    max_courant: float
    max_alpha_courant: float
    max_delta_t: float
    delta_t0: float
    estimated_steps: int
    write_interval: float
    sample_interval: float
    profile_times: list[float]
    pressure_points: list[tuple[float, float, float]]
    level_columns: list[dict]
    floor_points: list[tuple[float, float, float]]
    ref_point: tuple[float, float, float]
    water_volume: float
    models: dict
    warnings: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)

    def estimated_wall_s(self) -> float:
        """interFoam's wall time [s] on a machine like the reference one, by the cost model below."""
        ranks = self.np * (PARALLEL_EFFICIENCY if self.np > 1 else 1.0)
        return self.n_cells * self.estimated_steps * STEPS_PER_BOUND * CELL_STEP_S / ranks

    def output_size(self) -> OutputSize:
        """What the run writes at most [bytes]: the fields at every write (twice on more than one
        rank: the processor directories and the reconstructed times), alpha at the profile
        times, the mesh, the log, the probes, the tables and figures (sizes measured below)."""
        copies = 2 if self.np > 1 else 1
        write = self.n_cells * FIELD_BYTES_PER_CELL
        steps = self.estimated_steps * STEPS_PER_BOUND
        samples = self.end_time / self.sample_interval
        points = sum(len(c["points"]) for c in self.level_columns) + len(self.floor_points)
        total = ((math.ceil(self.end_time / self.write_interval) + 1) * write * copies
                 + len(self.profile_times) * self.n_cells * PROFILE_BYTES_PER_CELL * copies
                 + self.n_cells * MESH_BYTES_PER_CELL * copies + steps * LOG_BYTES_PER_STEP
                 + samples * points * PROBE_BYTES + steps * len(self.pressure_points) * PRESSURE_PROBE_BYTES
                 + FIXED_BYTES)
        return OutputSize(total, write)

    def rows(self) -> list[tuple[str, str]]:
        """The plan as a person reads it: one (label, text) row per decision."""
        cells = " x ".join(str(sum(a.cells)) for a in (self.x, self.y, self.z))
        wall = self.estimated_wall_s()
        rows = [("engines", f"{self.solver} (OpenFOAM VOF), no DEM"),
                ("mesh", f"{cells} = {self.n_cells:,} cells on {self.np} rank(s) "
                         f"({self.decomposition['method']} {'x'.join(map(str, self.decomposition['n']))})"),
                ("time", f"to {self.end_time:.3g} s = T {self.end_time / self.time_unit:.3g} "
                         f"(T = sqrt(H/g) = {self.time_unit:.4g} s)"),
                ("time step", f"adaptive, Courant <= {self.max_courant:g} (interface {self.max_alpha_courant:g}), "
                              f"at most {self.max_delta_t:.3g} s: >= {self.estimated_steps:,} steps"),
                ("sampling", f"{len(self.pressure_points)} wall pressure probes, {len(self.level_columns)} water "
                             f"level gauges every {self.sample_interval:.3g} s; fields every {self.write_interval:.3g} s"),
                ("models", ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in self.models.items() if v is not None)),
                ("disk", f"~{human(self.output_size().total)} written at most; "
                         f"{human(self.output_size().reserve)} kept free"),
                ("wall time", f"~{wall:.0f} s on a machine like the 2-core reference one" if wall < 120
                 else f"~{wall / 60:.0f} min on a machine like the 2-core reference one")]
        return rows + [("warning", w) for w in self.warnings]


# The cost model of estimated_wall_s, measured on the 2-core reference machine (`cfdemrun bench
# dambreak`, Dec 2026, one core): interFoam costs 1.9-2.0e-6 s per cell and time step at 15, 10 and
# 5 mm (23.8 s, 82.8 s, 841.9 s), and takes 2.0-2.6 times the steps that the largest step allows
# (2,839 / 4,625 / 10,801 for bounds of 1,400 / 2,100 / 4,200). 2 ranks: 0.9 of twice one core's rate.
CELL_STEP_S = 2.0e-6
STEPS_PER_BOUND = 2.3
PARALLEL_EFFICIENCY = 0.9

# What a run writes, measured with du -sb (Dec 2026) on the 2 cm dam break to T = 3.2 (2,430
# cells, 367 steps, one rank: 3.00 MB): one write of the fields (alpha.water, U, p, p_rgh, phi)
# 312 kB and of alpha alone at a profile time 43 kB; the mesh 398 kB; the log 1,064 bytes per
# step; a level or floor probe 17 bytes per sample, a wall pressure probe 26 bytes per step;
# tables and figures 0.6 MB. The estimate: 4.18 MB.
FIELD_BYTES_PER_CELL = 130
PROFILE_BYTES_PER_CELL = 20
MESH_BYTES_PER_CELL = 170
LOG_BYTES_PER_STEP = 1100
PROBE_BYTES = 20
PRESSURE_PROBE_BYTES = 30
FIXED_BYTES = 900e3


def _axis(edges: list[float], cell: float) -> Axis:
    return Axis(list(edges), [max(1, round((b - a) / cell)) for a, b in zip(edges, edges[1:])])


def decomposition(nranks: int, counts: tuple[int, int, int]) -> tuple[int, int, int]:
    """The `simple` split with the fewest processor-boundary faces."""
    nx, ny, nz = counts
    best = None
    for a, b, c in itertools.product(range(1, nranks + 1), repeat=3):
        if a * b * c != nranks or a > nx or b > ny or c > nz:
            continue
        faces = (a - 1) * ny * nz + (b - 1) * nx * nz + (c - 1) * nx * ny
        if best is None or faces < best[0]:
            best = (faces, (a, b, c))
    if best is None:
        raise SceneError([f"np: {nranks} ranks cannot split a {nx} x {ny} x {nz} mesh"])
    return best[1]


def check_scene(scene: DamBreakScene, nranks: int) -> None:
    """Cross-field checks that pydantic's per-field ranges cannot express."""
    t, s, o, cell = scene.tank, scene.sensors, scene.outputs, scene.mesh.cell
    problems = []
    if not 1 <= nranks <= 1024:
        problems.append(f"np: {nranks} must lie in [1, 1024]")
    if t.column_length >= t.length:
        problems.append(f"tank.column_length: {t.column_length:g} m must be shorter than tank.length ({t.length:g} m)")
    if t.column_height >= t.height:
        problems.append(f"tank.column_height: {t.column_height:g} m must be lower than tank.height ({t.height:g} m)")
    if t.column_height < 4 * cell or t.column_length < 4 * cell:
        problems.append(f"mesh.cell: {cell:g} m must resolve the water column with at least 4 cells "
                        f"(allowed [0.001, {min(t.column_height, t.column_length) / 4:g}])")
    for x in s.wave_probe_x:
        if not 0 < x < t.length:
            problems.append(f"sensors.wave_probe_x: {x:g} m must lie inside the tank (0, {t.length:g})")
    for z in s.pressure_heights:
        if not 0 < z < t.height:
            problems.append(f"sensors.pressure_heights: {z:g} m must lie inside the tank (0, {t.height:g})")
    for T in o.profiles_T:
        if not 0 <= T <= scene.end_T:
            problems.append(f"outputs.profiles_T: {T:g} must lie in [0, end_T = {scene.end_T:g}]")
    lo, hi = o.rmse_window_T
    if not 0 <= lo < hi:
        problems.append(f"outputs.rmse_window_T: ({lo:g}, {hi:g}) must satisfy 0 <= start < end")
    n = _cells(scene)
    if n > MAX_CELLS:
        problems.append(f"mesh.cell: {cell:g} m gives {n} cells in {t.dims}; the limit is {MAX_CELLS}")
    if problems:
        raise SceneError(problems)


def _cells(scene: DamBreakScene) -> int:
    t, cell = scene.tank, scene.mesh.cell
    nx = round(t.column_length / cell) + round((t.length - t.column_length) / cell)
    nz = round(t.column_height / cell) + round((t.height - t.column_height) / cell)
    ny = 1 if t.dims == "2d" else max(1, round(t.width / cell))
    return nx * ny * nz


def make_plan(scene: DamBreakScene, nranks: int = 1) -> Plan:
    check_scene(scene, nranks)
    t, f, num, cell = scene.tank, scene.fluids, scene.numerics, scene.mesh.cell
    x = _axis([0.0, t.column_length, t.length], cell)
    z = _axis([0.0, t.column_height, t.height], cell)
    if t.dims == "2d":
        y = Axis([0.0, x.sizes[0]], [1])  # one cubic cell thick, empty front and back
    else:
        y = _axis([0.0, t.width], cell)
    thickness = y.edges[-1]
    yc = y.centres[y.cell_of(thickness / 2)]
    H = t.column_height
    t_unit = math.sqrt(H / G)
    u_ref = 2.0 * math.sqrt(G * H)  # Ritter's front speed: the fastest the surge can run
    max_dt = num.max_courant * min(x.sizes + z.sizes) / u_ref
    end_time = scene.end_T * t_unit

    zc, xc = z.centres, x.centres
    wall_x = xc[-1]  # half a cell inside the downstream wall
    pressure = [(wall_x, yc, h) for h in scene.sensors.pressure_heights]
    levels = [{"x": px, "x_cell": xc[x.cell_of(px)], "points": [(xc[x.cell_of(px)], yc, zk) for zk in zc],
               "dz": z.sizes} for px in scene.sensors.wave_probe_x]
    floor = [(xi, yc, zc[0]) for xi in xc]
    ref = (xc[0], yc, zc[-1])  # top upstream corner, in air: the pressure reference of a closed tank

    counts = (x.count, y.count, z.count)
    decomp = decomposition(nranks, counts) if nranks > 1 else (1, 1, 1)
    n_cells = counts[0] * counts[1] * counts[2]
    warnings = []
    if nranks > 1 and n_cells / nranks < 5000:
        warnings.append(f"np: {n_cells / nranks:.0f} cells per rank; below ~5000 extra ranks rarely pay")
    if t.dims == "3d" and n_cells > 1_000_000:
        warnings.append(f"mesh.cell: {n_cells} cells in 3D will take hours on a few cores")
    return Plan(
        engines=["cfd"],
        solver="interFoam",
        np=nranks,
        decomposition={"method": "simple", "n": decomp},
        x=x, y=y, z=z,
        n_cells=n_cells,
        thickness=thickness,
        height_scale=H,
        time_unit=t_unit,
        end_time=end_time,
        rho_g_H=f.water_density * G * H,
        front_speed_bound=u_ref,
        max_courant=num.max_courant,
        max_alpha_courant=num.max_alpha_courant,
        max_delta_t=max_dt,
        delta_t0=0.1 * max_dt,
        estimated_steps=int(math.ceil(end_time / max_dt)),
        write_interval=scene.outputs.write_every_T * t_unit,
        sample_interval=scene.outputs.sample_every_T * t_unit,
        profile_times=sorted({T * t_unit for T in scene.outputs.profiles_T if T > 0}),
        pressure_points=pressure,
        level_columns=levels,
        floor_points=floor,
        ref_point=ref,
        water_volume=t.column_length * H * thickness,
        models={"vof": "interFoam (MULES)", "turbulence": "laminar", "surface_tension": f.surface_tension,
                "top": t.top, "dims": t.dims, "dem": None},
        warnings=warnings,
    )
