"""The fluid half of a submerged scene's plan: mesh, CFD step, coupling, gate, checks.

cfdemSolverVOF runs the release stage: a CFD step of one or more exchanges (each a DEM coupling
interval), on a uniform mesh one cell thick in y (the DEM slab's width), so the periodic DEM slab
and the 2D flow see the same cross-section. Everything here is decided before anything is
launched; unstable or impossible settings become one-line SceneErrors naming the field.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cfdemrun import physics
from cfdemrun.errors import SceneError

from .scene import Scene
from .shape import floor_height, gate_span

# Largest particle diameter / cell size each void fraction model tolerates: the unresolved
# model needs cells larger than grains. The solver's own limits (coupling/voidFractionModel.C),
# except 'centre' in a moving packed bed: a grain crossing a face moves all its volume at once;
# the stress map measured d / cell 0.16 stable, 0.32 diverged (the solver allows 0.35).
MAX_DIAMETER_TO_CELL = {"centre": 0.2, "divided": 1.0, "bigParticle": 2.0}
# The explicit exchange must be much faster than a grain's response to the fluid.
MAX_COUPLING_OVER_RELAXATION = 0.1
# Bed coupling number: the Ergun (viscous) drag of the packed bed over one CFD step per unit
# grain mass, times (d / cell)^2 - how hard the pore pressure that one step's grain motion
# builds in a cell pushes back on the grains in the next step. Without the void fraction filter
# the stress map of the small submerged collapse packed to 0.61 (`cfdemrun stress
# collapse_submerged`) ran stable up to 0.011 and diverged within T = 1.5 from 0.022 up (coupling
# interval, cell and viscosity alike); the full-size slide packed to 0.61 diverged within 600 DEM
# steps at 0.011. So 0.008, checked only with the filter off: with it, every one of those points
# ran stable (coupling interval 40 and 80, cells of 1 and 1.25 mm, viscosity 0.01 Pa s, 8
# exchanges per CFD step: numbers up to 0.06), the filter having removed that feedback.
MAX_BED_COUPLING = 0.008
# With the filter on, the grains still feel one CFD step late the pore pressure that their own
# motion builds. The pore pressure coupling number P = 150 (1 - eps)^2 / eps^3 x mu / (rho_p d^2) x
# dt x w: Ergun's drag rate of the packed bed per unit grain mass over one CFD step, times the share
# w = 1 - exp(-dt / tau) of a step's change of eps that the filter passes on (tau goes as
# 1 / viscosity, so P is a function of viscosity x CFD step at a given packing, and in a viscous
# liquid the filter passes nearly all of it). Measured on the small submerged collapse packed to
# 0.61, 1 rank, to T = 3 (docs/physics.md, the viscous regime): diverged at 0.73 (50 mPa s, 5e-5 s),
# 1.5 (10 mPa s, 4e-4 s) and 3.9 (20 mPa s, 4e-4 s); ran at 0.50 (20 mPa s, 1e-4 s, its runout at
# T = 3 2.5x the converged one), 0.30 and below, and on 1.25 mm cells as on 2.5 mm (10 mPa s,
# 1e-4 and 1.5e-4 s: runout 0.057 / 0.060 against 0.057 / 0.065), so unlike the bed coupling number
# without the filter it does not depend on the cell. Refused above MAX; 'auto' keeps it within AUTO,
# and a plan above AUTO warns: the runout converges from above as the step shrinks; at 10 mPa s the
# runout at T = 3 was 12 % above the finest step's at 0.15 and equal at 0.04; at 20 mPa s 33 % above
# at 0.15, 12 % at 0.06 and equal at 0.025. The water presets' 4e-4 s is 0.025.
MAX_PORE_PRESSURE_COUPLING = 0.5
AUTO_PORE_PRESSURE_COUPLING = 0.03
# 'auto' coupling interval: an exchange every this many DEM steps (1e-4 s with the presets' 0.8 mm beads:
# the error budget puts 5 within its seeds' scatter), fewer where a CFD step of one exchange would carry
# the pore pressure coupling number above AUTO_PORE_PRESSURE_COUPLING. Measured at 20 mPa s on the small
# column to T = 8, two seeds (docs/sweeps/coupling_auto_viscous.yaml): 10 DEM steps ran 6.5 % longer than
# a CFD step of 2e-5 s, the 5 that this gives 1.0 %, for 1.3 times the wall time; the small submerged
# slide at 50 mPa s ran 22-25 % long at 10 DEM steps against 2 (docs/physics.md, the viscous regime).
AUTO_COUPLING_INTERVAL = 10
# The densest a bed of monodisperse spheres packs (random close packing): a void fraction
# floor above 1 - this clips every cell of a settled bed.
RANDOM_CLOSE_PACKING = 0.64
# The fluid sees the grains' void fraction through a first-order filter of this many pore water
# relaxation times (scene default): the small packed column under still water stayed at rest with
# 0.6 and 1.9 of them (1 and 3 ms; mean grain speed 8e-6 m/s, as dry) and moved at 4e-4 m/s
# without (solvers/cfdemSolverVOF/README.md).
RELAXATION_PER_PORE_TIME = 2.0
# ... and at least this many contact times. In a liquid 10-50 times as viscous as water the pore
# water relaxes faster than the grains' soft contacts last (at 20 mPa s two pore times are 0.16-0.19
# ms, a contact 0.10-0.12 ms), and the contacts' own motion reached the pore pressure: at 20 mPa s the floor
# under the small column read +-1000 to +-2800 Pa of noise, 5-13 times its buoyant weight, and the
# loose column ran 16 % further at T = 8. Measured there (packed 0.58, CFD step 2e-5 s, 1 rank;
# docs/physics.md, the viscous regime): runout at T = 8 0.107 / 0.106 / 0.104 with 5 / 10 / 20
# contact times (the noise +-150 / +-50 / +-20 Pa), 0.123 with the 1.6 of two pore times. The
# physical pore pressure changes as water drains through the column, ~0.3 s there. In water the
# pore times are the longer (3.2 ms against 1.0 ms for the presets' beads): nothing changes.
CONTACT_TIMES_PER_FILTER = 10
# ... and no longer than this fraction of the time unit sqrt(h0 / g), or the fluid sees the grains
# late: 0.16 T moved the small collapse's runout by 2 %.
MAX_RELAXATION_OVER_T = 0.2
# 'auto' exchanges per CFD step: the CFD step's Courant number at the velocity scale at most this,
# and at most this many exchanges. Measured (docs/physics.md): the full-size submerged collapse on
# 2 ranks, T = 0-4, with 1 / 2 / 4 exchanges of 10 DEM steps per CFD step (Courant 0.04 / 0.08 /
# 0.16): runout at T = 4 0.267 / 0.270 / 0.275, the solver's time outside the DEM 56 / 42 / 32 s;
# the small collapse to T = 8: final runout within 1 % of the finest point up to 4, 2.8 % at 8.
AUTO_COURANT = 0.2
AUTO_MAX_EXCHANGES = 4
# fluid.far_cell: a collapse's tank beyond where the grains can go and the wave is measured holds only
# water and air for the pressure and the phase to solve; there the cells grow in x. The grains reach at
# most L0 (1 + max(2.7 a, 3.7 a^0.64)): the longest runout law of refdata/granular_collapse_scaling_laws.csv
# (Bougouin & Lacaze 2018, dry and immersed, free-fall and inertial regimes: 2.7 a below a = 2, 3.7 a^0.64
# above; Lube's 1.2 a and Lajeunesse's 1.8 a are shorter), both branches taken at every a. The default
# collapse into water (a = 2): its furthest grain stopped at 0.169-0.176 m (five seeds), this bound is 0.34 m.
REACH_LINEAR, REACH_POWER, REACH_EXPONENT = 2.7, 3.7, 0.64
# The fine cells go on this many water depths beyond the last gauge, so that the crest has passed the
# gauge before anything the growing cells reflect comes back to it.
FINE_BEYOND_GAUGE_DEPTHS = 2.0
# Beyond the fine cells each cell at most this much longer than the one before it, and at most
# MAX_FAR_CELL_RATIO cells long (the largest ratio measured: docs/physics.md).
MAX_CELL_GROWTH = 1.1
MAX_FAR_CELL_RATIO = 4.0
# Above the water, the fluid gate keeps rising this far before it is gone [cells].
GATE_EXIT_CELLS = 2
# The kernel through which the fluid sees the grains (fluid.averaging_length). A void fraction model
# puts a grain's volume into the cells it overlaps; where a grain sits in its cell is random, so
# the model spreads it with a variance per direction of cell^2 / 12 (a uniform position about its
# cell's centre) plus that of the volume it spreads: a sphere of radius R has R^2 / 5 ('divided' the
# grain's own, 'bigParticle' its smoothing radius, 'centre' none). The solver's smoothing,
# (1 - L^2 laplacian) f_s = f, adds 2 L^2 (its kernel's marginal is exp(-|x| / L) / 2L, and the
# mesh's Laplacian keeps that second moment exactly). The averaging length is the root of the sum.
BIG_PARTICLE_RADIUS_CELLS = 2
# ... and it must leave the settled mass a bed: its zero-gradient floor a mirror, the smoothing keeps
# 1 - (exp(-h / 2L) + exp(-3h / 2L)) / 2 of a bed's solid fraction at half its height h. At least this
# much, or Ergun's drag there (solid fraction 0.61 -> 0.58) falls by more than a quarter.
MIN_BED_KEPT_AT_HALF_HEIGHT = 0.95


@dataclass
class FluidPlan:
    cell: float
    cells: tuple[int, int, int]
    dt: float
    coupling_interval: int
    coupling_text: str  # the exchange interval in DEM steps and what set it, in words
    exchanges_per_cfd_step: int
    exchange_dt: float
    end_time: float
    write_interval: float
    velocity_scale: float
    courant: float
    capillary_dt: float
    relaxation_time: float
    void_fraction_relaxation_time: float
    filter_text: str  # the filter's time and what set it, in words
    averaging: dict
    grid: tuple[int, int, int]
    gate: dict | None
    incline: dict | None
    models: dict
    regime: dict
    x_blocks: list[tuple[float, float, int, float]] = field(default_factory=list)  # see x_blocks()
    water_depth: float = 0.0
    water_x: tuple[float, float] = (0.0, 0.0)
    gauges: list[dict] = field(default_factory=list)
    gauge_every_steps: int = 1
    pore_probes: list[dict] = field(default_factory=list)


def _whole_cells(length: float, cell: float) -> int | None:
    n = round(length / cell)
    return n if n >= 1 and abs(n * cell - length) <= 1e-9 + 1e-6 * cell else None


def make_fluid_plan(scene: Scene, dt_dem: float, release_steps: int, mass_top: float,
                    t_unit: float, nranks: int) -> FluidPlan:
    f, m, g = scene.fluid, scene.material, scene.geometry
    problems = _far_cell_problems(scene)
    blocks = x_blocks(scene) if not problems else [(0.0, g.tank_length, 0, 1.0)]  # refused below anyway
    cells = {}
    lengths = [("fluid.tank_height", f.tank_height), ("geometry.column_length", g.column_length)]
    if len(blocks) == 1:  # graded: the fine cells end on a whole number of cells by construction
        lengths.insert(0, ("geometry.tank_length", g.tank_length))
    for key, length in lengths:
        n = _whole_cells(length, f.cell)
        if n is None:
            lo = math.floor(length / f.cell) * f.cell
            problems.append(f"{key}: {length:.6g} m must be a whole number of fluid.cell = {f.cell:.4g} m "
                            f"(e.g. {lo:.6g} or {lo + f.cell:.6g})")
        cells[key] = n
    ratio = m.diameter / f.cell
    limit = MAX_DIAMETER_TO_CELL[f.void_fraction_model]
    if ratio > limit:
        problems.append(f"fluid.cell: {f.cell:.4g} m is too small for particles of {m.diameter:.4g} m with the "
                        f"'{f.void_fraction_model}' void fraction model (diameter / cell {ratio:.2f} must be "
                        f"<= {limit}; cell >= {m.diameter / limit:.4g} m)")
    if not 0 < f.water_depth < f.tank_height:
        problems.append(f"fluid.water_depth: {f.water_depth:.4g} m must lie in (0, fluid.tank_height = "
                        f"{f.tank_height:.4g} m)")
    if mass_top + 4 * m.diameter > f.tank_height:
        problems.append(f"fluid.tank_height: {f.tank_height:.4g} m must exceed the top of the granular mass by "
                        f"4 diameters (>= {mass_top + 4 * m.diameter:.4g} m): grains above the mesh feel no fluid")

    interval = coupling_interval(scene, dt_dem)
    exchange_dt = interval * dt_dem
    k = exchanges_per_cfd_step(scene, dt_dem)
    dt = k * exchange_dt
    # which key makes the CFD step too long: the exchange's when there is one per step
    step_key = "fluid.exchanges_per_cfd_step" if k > 1 else "fluid.coupling_interval"

    def fewer(limit_ratio: float) -> str:
        """The largest setting of step_key within a limit the CFD step exceeds by limit_ratio."""
        now = k if k > 1 else interval
        return f"{step_key} <= {max(1, int(now / limit_ratio))}"

    u_scale = velocity_scale(scene)
    courant = u_scale * dt / f.cell
    if courant > f.max_courant:
        problems.append(
            f"{step_key}: a CFD step of {dt:.3g} s gives a Courant number {courant:.2f} at {u_scale:.2f} m/s; "
            f"allowed <= fluid.max_courant = {f.max_courant} ({fewer(courant / f.max_courant)})")
    capillary = capillary_dt(scene)
    if dt > capillary:
        problems.append(f"{step_key}: the CFD step {dt:.3g} s exceeds the capillary limit "
                        f"{capillary:.3g} s of {f.cell:.4g} m cells (Brackbill; {fewer(dt / capillary)})")
    tau = grain_relaxation_time(scene)
    if exchange_dt > MAX_COUPLING_OVER_RELAXATION * tau:
        problems.append(f"fluid.coupling_interval: the exchange interval {exchange_dt:.3g} s must stay below "
                        f"{MAX_COUPLING_OVER_RELAXATION} x the grains' relaxation time {tau:.3g} s")
    relax = void_fraction_relaxation_time(scene)
    bed = bed_coupling_number(scene, dt)
    if relax == 0 and bed > MAX_BED_COUPLING:
        problems.append(f"{step_key}: the bed coupling number {bed:.3g} of a {f.cell:.4g} m cell and a "
                        f"CFD step of {dt:.3g} s exceeds {MAX_BED_COUPLING} with the void fraction filter off (the "
                        f"pore pressure feedback of the packed bed grows): {fewer(bed / MAX_BED_COUPLING)}, a larger "
                        "fluid.cell or fluid.void_fraction_relaxation_time unset")
    pore = pore_pressure_coupling_number(scene, dt)
    if relax > 0 and pore > MAX_PORE_PRESSURE_COUPLING:
        problems.append(f"{step_key}: the pore pressure coupling number {pore:.3g} of a CFD step of {dt:.3g} s in a "
                        f"liquid of {f.water_viscosity:.3g} Pa s exceeds {MAX_PORE_PRESSURE_COUPLING} (the pore "
                        "pressure that the grains feel one step late grows; measured: diverged from 0.73 up): "
                        f"{_within_pore_pressure_limit(scene, dt_dem, step_key, MAX_PORE_PRESSURE_COUPLING)} or a "
                        "less viscous liquid")
    if relax > MAX_RELAXATION_OVER_T * t_unit:
        problems.append(f"fluid.void_fraction_relaxation_time: {relax:.3g} s exceeds {MAX_RELAXATION_OVER_T} x the "
                        f"time unit sqrt(h0 / g) = {t_unit:.3g} s: the fluid would see the grains too late "
                        f"(allowed [0, {MAX_RELAXATION_OVER_T * t_unit:.3g}] s)")
    averaging = averaging_of(scene)
    problems += averaging.pop("problems")
    water_x = water_span(scene)
    problems += _water_problems(scene, water_x) + _gauge_problems(scene, water_x)
    if f.void_fraction_min > 1 - RANDOM_CLOSE_PACKING:
        problems.append(f"fluid.void_fraction_min: {f.void_fraction_min} clips every cell of a settled bed "
                        f"(void fraction down to {1 - RANDOM_CLOSE_PACKING:.2f}); allowed (0, {1 - RANDOM_CLOSE_PACKING:.2f}]")
    if problems:
        raise SceneError(problems)

    if len(blocks) == 1:
        blocks = [(0.0, g.tank_length, cells["geometry.tank_length"], 1.0)]
    nx, nz = sum(b[2] for b in blocks), cells["fluid.tank_height"]
    gate = None
    if f.gate_in_fluid and not scene.closed_box:
        z_bottom, _ = gate_span(scene)
        gate_speed = _gate_speed(scene)
        gate = {"x": g.column_length, "z_bottom": z_bottom, "z_top": f.tank_height, "velocity": gate_speed,
                "gone_after_s": (f.water_depth + GATE_EXIT_CELLS * f.cell - z_bottom) / gate_speed
                if gate_speed else None}
    incline = None
    if g.kind == "slide":
        incline = {"top": scene.slide_top, "toe": g.slope_toe}
    sin_theta = 1.0 if g.kind == "collapse" else math.sin(math.radians(g.slope_angle_deg))
    return FluidPlan(
        cell=f.cell,
        cells=(nx, 1, nz),
        dt=dt,
        coupling_interval=interval,
        coupling_text=_coupling_text(scene, interval),
        exchanges_per_cfd_step=k,
        exchange_dt=exchange_dt,
        end_time=release_steps * dt_dem,
        write_interval=f.write_every_T * t_unit,
        velocity_scale=u_scale,
        courant=courant,
        capillary_dt=capillary,
        relaxation_time=tau,
        void_fraction_relaxation_time=relax,
        filter_text=_filter_text(scene, relax),
        averaging=averaging,
        grid=cfd_grid(nranks, nx, nz),
        x_blocks=blocks,
        gate=gate,
        incline=incline,
        models={"void_fraction": f.void_fraction_model, "drag": f.drag,
                "drag_form": "face" if f.face_drag else "cell", "turbulence": f.turbulence,
                "free_surface": "VOF (MULES)", "pressure": f"{f.pressure_solver} to {f.pressure_tolerance:g}",
                "gate_in_fluid": f.gate_in_fluid},
        regime=physics.regime_numbers(m.diameter, m.density, f.water_density, f.water_viscosity, sin_theta),
        water_depth=f.water_depth,
        water_x=water_x,
        gauges=[gauge_column(scene, x, nz) for x in f.gauges_x],
        gauge_every_steps=max(1, int(round(f.gauge_every_T * t_unit / dt))),
        pore_probes=pore_pressure_probes(scene),
    )


def grains_reach(scene: Scene) -> float:
    """The furthest x [m] a collapse's grains may reach by the longest runout law (REACH_*)."""
    g = scene.geometry
    a = g.column_height / g.column_length
    return g.column_length * (1 + max(REACH_LINEAR * a, REACH_POWER * a**REACH_EXPONENT))


def fine_until(scene: Scene) -> float:
    """Where in x the cells of fluid.cell end [m]: a whole number of them beyond the grains' reach
    and FINE_BEYOND_GAUGE_DEPTHS water depths beyond the last gauge."""
    f = scene.fluid
    need = max([grains_reach(scene)] + [x + FINE_BEYOND_GAUGE_DEPTHS * f.water_depth for x in f.gauges_x])
    return math.ceil(need / f.cell - 1e-9) * f.cell


def x_blocks(scene: Scene) -> list[tuple[float, float, int, float]]:
    """The mesh's blocks along x, (from, to, cells, last cell / first cell): one of fluid.cell
    throughout, or with fluid.far_cell the cells of fluid.cell up to fine_until(), then cells
    growing by a constant ratio (at most MAX_CELL_GROWTH) to fluid.far_cell, then cells of at most
    fluid.far_cell to the end wall. One block where the tank has no room for the growth."""
    f, length = scene.fluid, scene.geometry.tank_length
    uniform = [(0.0, length, round(length / f.cell), 1.0)]
    if f.far_cell is None or f.far_cell <= f.cell:
        return uniform
    x0 = fine_until(scene)
    steps = math.ceil(math.log(f.far_cell / f.cell) / math.log(MAX_CELL_GROWTH) - 1e-9)
    r = (f.far_cell / f.cell) ** (1 / steps)
    grown = f.cell * r * (r**steps - 1) / (r - 1)  # cells of cell r, ..., cell r^steps = far_cell
    rest = length - x0 - grown
    if rest < f.far_cell:
        return uniform
    return [(0.0, x0, round(x0 / f.cell), 1.0), (x0, x0 + grown, steps, r ** (steps - 1)),
            (x0 + grown, length, math.ceil(rest / f.far_cell - 1e-9), 1.0)]


def x_faces(blocks: list[tuple[float, float, int, float]]) -> np.ndarray:
    """The x of every mesh face across x, as blockMesh places them (a block's cells in geometric
    progression from its first to its last)."""
    faces = [blocks[0][0]]
    for x0, x1, n, expansion in blocks:
        if expansion == 1.0:
            faces += list(x0 + (x1 - x0) * np.arange(1, n + 1) / n)
        else:
            r = expansion ** (1 / (n - 1))
            faces += list(x0 + (x1 - x0) * (1 - r ** np.arange(1, n + 1)) / (1 - r**n))
    return np.array(faces)


def _far_cell_problems(scene: Scene) -> list[str]:
    f, g = scene.fluid, scene.geometry
    if f.far_cell is None:
        return []
    if g.kind != "collapse":
        return ["fluid.far_cell: growing far cells are planned for a collapse only (no law here bounds a slide's "
                "reach); unset it"]
    if not f.cell <= f.far_cell <= MAX_FAR_CELL_RATIO * f.cell:
        return [f"fluid.far_cell: {f.far_cell:.4g} m must lie in [fluid.cell, {MAX_FAR_CELL_RATIO:g} fluid.cell] = "
                f"[{f.cell:.4g}, {MAX_FAR_CELL_RATIO * f.cell:.4g}] m (larger ones are not measured)"]
    return []


def water_span(scene: Scene) -> tuple[float, float]:
    """Where in x the still water starts and ends [m]: fluid.water_x, or the whole tank."""
    f = scene.fluid
    return tuple(f.water_x) if f.water_x is not None else (0.0, scene.geometry.tank_length)


def runs_into_water(scene: Scene) -> bool:
    """The mass starts dry and runs into the water: the water lies only in front of the gate, or
    (a slide) below the mass's foot at the gate."""
    return water_span(scene)[0] > 0 or scene.fluid.water_depth <= gate_span(scene)[0]


def _water_problems(scene: Scene, span: tuple[float, float]) -> list[str]:
    """The water must be held at rest until the release: by the back wall or the gate behind it,
    by the end wall ahead of it; none over the mass behind the gate."""
    f, g = scene.fluid, scene.geometry
    if f.water_x is None:
        return []
    x0, x1 = span
    allowed = f"allowed [0, {g.tank_length:.4g}] or [{g.column_length:.4g}, {g.tank_length:.4g}] (from the gate)"
    if not 0 <= x0 < x1 <= g.tank_length + 1e-9:
        return [f"fluid.water_x: [{x0:.4g}, {x1:.4g}] m lies outside the tank [0, {g.tank_length:.4g}] m; {allowed}"]
    problems = []
    if 0 < x0 < g.column_length - 1e-9:
        problems.append(f"fluid.water_x: water from x = {x0:.4g} m lies over the mass behind the gate "
                        f"(x < {g.column_length:.4g} m); {allowed}")
    elif x0 > g.column_length + 1e-9:
        problems.append(f"fluid.water_x: water from x = {x0:.4g} m has nothing holding it before the release (the gate "
                        f"stands at {g.column_length:.4g} m); {allowed}")
    if x1 < g.tank_length - 1e-9:
        problems.append(f"fluid.water_x: water up to x = {x1:.4g} m has nothing holding it (the end wall is at "
                        f"{g.tank_length:.4g} m); {allowed}")
    if x0 > 0 and not (f.gate_in_fluid and not scene.closed_box):
        problems.append("fluid.gate_in_fluid: water that starts at the gate needs the gate in the fluid to hold it "
                        "until the release (set it true)")
    return problems


def _gauge_problems(scene: Scene, span: tuple[float, float]) -> list[str]:
    f = scene.fluid
    lo = max(span[0], scene.geometry.column_length)
    problems = []
    for x in f.gauges_x:
        if not lo < x < span[1]:
            problems.append(f"fluid.gauges_x: a gauge at x = {x:.4g} m must stand in the water ahead of the gate "
                            f"(allowed ({lo:.4g}, {span[1]:.4g}) m)")
        elif float(floor_height(scene, np.array([x]))[0]) >= f.water_depth:
            problems.append(f"fluid.gauges_x: a gauge at x = {x:.4g} m stands on the incline above the still water")
    return problems


def pore_pressure_probes(scene: Scene) -> list[dict]:
    """Where a submerged collapse's pore pressure is probed: the cell centres on the floor under the
    column at a quarter, half and three quarters of its length, and at the middle of the column. A
    slide's floor is the staircase of the incline, a column that runs into water stands dry: none."""
    g, cell = scene.geometry, scene.fluid.cell
    if g.kind != "collapse" or runs_into_water(scene):
        return []

    def centre(length: float) -> float:
        return (math.floor(length / cell + 1e-9) + 0.5) * cell

    y = 0.5 * g.width
    probes = [{"name": f"floor_{q:g}l0", "point": (centre(q * g.column_length), y, 0.5 * cell)}
              for q in (0.25, 0.5, 0.75)]
    probes.append({"name": "inside_0.5l0_0.5h0", "point": (centre(0.5 * g.column_length), y,
                                                           centre(0.5 * g.column_height))})
    return probes


def gauge_column(scene: Scene, x: float, nz: int) -> dict:
    """The cell column under a gauge: its centre in x, the floor under it (a slide's staircase
    removes the cells whose centre is under the incline) and the cell centres above it."""
    cell, w = scene.fluid.cell, scene.geometry.width
    xc = (math.floor(x / cell + 1e-9) + 0.5) * cell
    floor = float(floor_height(scene, np.array([xc]))[0])
    first = math.ceil(floor / cell - 0.5) if floor > 0 else 0  # lowest cell whose centre is above the floor
    points = [(xc, 0.5 * w, (k + 0.5) * cell) for k in range(first, nz)]
    return {"x": x, "x_cell": xc, "floor": first * cell, "points": points}


def model_spread(scene: Scene) -> float:
    """Standard deviation per direction [m] of the void fraction model's own kernel on the scene's cells."""
    f = scene.fluid
    spread_radius = {"centre": 0.0, "divided": 0.5 * scene.material.diameter,
                     "bigParticle": BIG_PARTICLE_RADIUS_CELLS * f.cell}[f.void_fraction_model]
    return math.sqrt(f.cell**2 / 12 + spread_radius**2 / 5)


def bed_kept_at_half_height(smoothing: float, height: float, method: str = "explicit") -> float:
    """The fraction of a bed's solid fraction that the smoothing over `smoothing` [m] leaves at half
    the height of a bed `height` [m] high on the floor: the floor a mirror, the kernel's tails beyond
    the bed's top (h/2 away) and beyond its mirror image (3h/2 away). The implicit kernel is the
    exponential exp(-|x|/L)/2L, the explicit one near the Gaussian of the same variance, 2 L^2."""
    if smoothing <= 0:
        return 1.0
    if method == "implicit":
        return 1.0 - 0.5 * (math.exp(-height / (2 * smoothing)) + math.exp(-1.5 * height / smoothing))
    return 1.0 - 0.5 * (math.erfc(height / (4 * smoothing)) + math.erfc(3 * height / (4 * smoothing)))


def averaging_of(scene: Scene) -> dict:
    """The averaging length in metres, the model's spread, the smoothing length the solver is given
    and what it leaves of the mass's bed; 'problems' the preflight's lines."""
    f, d = scene.fluid, scene.material.diameter
    spread, sigma, height = model_spread(scene), f.averaging_length * d, scene.height_scale
    problems = []
    if 0 < sigma < spread:
        problems.append(
            f"fluid.averaging_length: {f.averaging_length:g} d is below the spread of the '{f.void_fraction_model}' "
            f"void fraction model on {f.cell:.4g} m cells ({spread / d:.2f} d): allowed 0 (no smoothing) or "
            f">= {spread / d:.2f} d (less needs finer cells)")
    smoothing = math.sqrt(max(sigma**2 - spread**2, 0.0) / 2) if sigma > 0 else 0.0
    kept = bed_kept_at_half_height(smoothing, height, f.smoothing)
    if kept < MIN_BED_KEPT_AT_HALF_HEIGHT:
        widest = physics.increasing_root(lambda L: 1 - bed_kept_at_half_height(L, height, f.smoothing),
                                         1 - MIN_BED_KEPT_AT_HALF_HEIGHT, hi=height)
        problems.append(
            f"fluid.averaging_length: {f.averaging_length:g} d smears the mass ({1e3 * height:.3g} mm high) over its "
            f"own height: half way up, the bed keeps {100 * kept:.1f} % of its solid fraction (at least "
            f"{100 * MIN_BED_KEPT_AT_HALF_HEIGHT:g} %, or the drag there falls by a quarter); allowed "
            f"<= {math.sqrt(2 * widest**2 + spread**2) / d:.2f} d")
    return {"length_m": sigma, "diameters": f.averaging_length, "model_spread_m": spread,
            "smoothing_length_m": smoothing, "smoothing": f.smoothing, "bed_kept_at_half_height": kept,
            "problems": problems}


def _gate_speed(scene: Scene) -> float:
    return 0.0 if scene.gate.held else scene.gate.speed


def velocity_scale(scene: Scene) -> float:
    """The fastest flow expected [m/s]: free fall from the top of the mass, or the gate lifted
    through the fluid."""
    drop = scene.height_scale if scene.geometry.kind == "collapse" else scene.slide_top
    return max(_gate_speed(scene) if scene.fluid.gate_in_fluid else 0.0, math.sqrt(2 * physics.G * drop))


def capillary_dt(scene: Scene) -> float:
    """Brackbill's limit on the CFD step for capillary waves on the scene's cells [s]."""
    f = scene.fluid
    if f.surface_tension <= 0:
        return math.inf
    return math.sqrt(0.5 * (f.water_density + f.air_density) * f.cell**3 / (2 * math.pi * f.surface_tension))


def coupling_interval(scene: Scene, dt_dem: float) -> int:
    """The scene's DEM steps per exchange, or for 'auto' the most, up to AUTO_COUPLING_INTERVAL and within
    MAX_COUPLING_OVER_RELAXATION of the grains' relaxation time, whose CFD step (one exchange, or the
    scene's fixed number of them) keeps the pore pressure coupling number within
    AUTO_PORE_PRESSURE_COUPLING (1 if none does: the DEM step is then the limit, and the plan warns). The
    limit was measured with the void fraction filter on; with it off, 'auto' is AUTO_COUPLING_INTERVAL
    and the bed coupling number's refusal applies as to any interval."""
    f = scene.fluid
    if f.coupling_interval != "auto":
        return f.coupling_interval
    # never an exchange the preflight refuses against the grains' response time
    most = min(AUTO_COUPLING_INTERVAL, max(1, math.floor(MAX_COUPLING_OVER_RELAXATION * grain_relaxation_time(scene)
                                                         / dt_dem)))
    if void_fraction_relaxation_time(scene) == 0:
        return most
    per_step = 1 if f.exchanges_per_cfd_step == "auto" else f.exchanges_per_cfd_step
    return _largest_within(scene, per_step * dt_dem, most, AUTO_PORE_PRESSURE_COUPLING)


def grain_relaxation_time(scene: Scene) -> float:
    """A grain's Stokes response time to the liquid, rho_p d^2 / (18 mu) [s]."""
    m = scene.material
    return m.density * m.diameter**2 / (18 * scene.fluid.water_viscosity)


def _coupling_text(scene: Scene, interval: int) -> str:
    if scene.fluid.coupling_interval != "auto":
        return f"{interval} DEM steps"
    if interval == AUTO_COUPLING_INTERVAL:
        return f"{interval} DEM steps (auto)"
    return (f"{interval} DEM steps (auto: fewer than {AUTO_COUPLING_INTERVAL} in a {scene.fluid.water_viscosity:.3g} "
            f"Pa s liquid, its pore pressure coupling number within {AUTO_PORE_PRESSURE_COUPLING} and the exchange "
            f"within {MAX_COUPLING_OVER_RELAXATION} of the grains' relaxation time)")


def exchanges_per_cfd_step(scene: Scene, dt_dem: float) -> int:
    """The scene's exchanges per CFD step, or for 'auto' the most that keep the CFD step within
    AUTO_COURANT (or fluid.max_courant if lower) at the velocity scale, the capillary limit and,
    with the void fraction filter off, the bed coupling limit; at most AUTO_MAX_EXCHANGES."""
    f = scene.fluid
    if f.exchanges_per_cfd_step != "auto":
        return f.exchanges_per_cfd_step
    exchange_dt = coupling_interval(scene, dt_dem) * dt_dem
    limits = [AUTO_MAX_EXCHANGES,
              min(AUTO_COURANT, f.max_courant) * f.cell / (velocity_scale(scene) * exchange_dt),
              capillary_dt(scene) / exchange_dt]
    if void_fraction_relaxation_time(scene) == 0:  # the bed coupling limit holds without the filter
        limits.append(MAX_BED_COUPLING / bed_coupling_number(scene, exchange_dt))
    return _largest_within(scene, exchange_dt, max(1, int(min(limits))), AUTO_PORE_PRESSURE_COUPLING)


def pore_pressure_coupling_number(scene: Scene, dt: float) -> float:
    """Ergun's drag rate of the packed bed per unit grain mass over a CFD step, times the share of the
    step's change of eps that the void fraction filter passes on, 1 - exp(-dt / tau) (all of it with
    the filter off): the bed coupling number with the grain size in place of the cell."""
    tau = void_fraction_relaxation_time(scene)
    passed = 1.0 - math.exp(-dt / tau) if tau > 0 else 1.0
    m = scene.material
    return physics.ergun_drag_rate(m.diameter, 1.0 - bed_packing(scene), m.density, scene.fluid.water_viscosity) \
        * dt * passed


def _within_pore_pressure_limit(scene: Scene, dt_dem: float, step_key: str, limit: float) -> str:
    """The largest setting of step_key whose CFD step keeps the pore pressure coupling number within limit."""
    interval = coupling_interval(scene, dt_dem)
    if step_key == "fluid.exchanges_per_cfd_step":
        unit, now = interval * dt_dem, exchanges_per_cfd_step(scene, dt_dem)
    else:
        unit, now = dt_dem, interval
    return f"{step_key} <= {_largest_within(scene, unit, now, limit)}"


def _largest_within(scene: Scene, unit: float, n: int, limit: float) -> int:
    """The largest whole number of units, from n down to 1, whose CFD step keeps the pore pressure
    coupling number within limit (1 if none does)."""
    while n > 1 and pore_pressure_coupling_number(scene, n * unit) > limit:
        n -= 1
    return n


def bed_packing(scene: Scene) -> float:
    """The settled bed's solid fraction: the packing asked for, else the one the insertion is sized for."""
    return scene.numerics.packing or scene.numerics.expected_packing


def bed_coupling_number(scene: Scene, dt: float) -> float:
    """Ergun's viscous term for a bed at the scene's packing (pressure gradient per superficial
    velocity), 150 mu (1 - eps)^2 / (eps^3 d^2), times dt / rho_p and (d / cell)^2: the grain
    size cancels."""
    eps = 1.0 - bed_packing(scene)
    f = scene.fluid
    return 150 * (1 - eps) ** 2 / eps**3 * f.water_viscosity / scene.material.density * dt / f.cell**2


def void_fraction_relaxation_time(scene: Scene) -> float:
    """The scene's filter time constant [s], or the longer of RELAXATION_PER_PORE_TIME pore water
    relaxation times of the bed at the scene's packing and CONTACT_TIMES_PER_FILTER contact times."""
    f = scene.fluid
    if f.void_fraction_relaxation_time is not None:
        return f.void_fraction_relaxation_time
    return max(_default_filter_times(scene))


def _default_filter_times(scene: Scene) -> tuple[float, float]:
    """The filter times the two rules give [s]: of the pore water, of the contacts."""
    return RELAXATION_PER_PORE_TIME * pore_water_time(scene), CONTACT_TIMES_PER_FILTER * contact_time(scene)


def _filter_text(scene: Scene, relax: float) -> str:
    if relax == 0:
        return "off (fluid.void_fraction_relaxation_time = 0)"
    if scene.fluid.void_fraction_relaxation_time is not None:
        return f"{1e3 * relax:.3g} ms (fluid.void_fraction_relaxation_time)"
    pore, contact = _default_filter_times(scene)
    return (f"{1e3 * relax:.3g} ms, the longer of {RELAXATION_PER_PORE_TIME:g} pore water relaxation times "
            f"({1e3 * pore:.3g} ms) and {CONTACT_TIMES_PER_FILTER} contact times ({1e3 * contact:.3g} ms)")


def pore_water_time(scene: Scene) -> float:
    """The pore water's relaxation time in the bed at the scene's packing [s]."""
    f = scene.fluid
    return physics.pore_water_relaxation_time(scene.material.diameter, 1.0 - bed_packing(scene), f.water_density,
                                              f.water_viscosity)


def contact_time(scene: Scene) -> float:
    """Hertz's contact time of two grains meeting at the speed of a fall through the mass's height [s]."""
    m = scene.material
    return physics.hertz_contact_time(m.diameter, m.density, m.youngs_modulus, m.poisson_ratio,
                                      math.sqrt(2 * physics.G * scene.height_scale))


def cfd_grid(nranks: int, nx: int, nz: int) -> tuple[int, int, int]:
    """Slabs along the longer direction of the 2D mesh (simple decomposition)."""
    return (nranks, 1, 1) if nx >= nz else (1, 1, nranks)
