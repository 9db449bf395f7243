"""The plan: everything decided from a Scene before anything is launched.

Pure Python and fast: which engines run, the DEM step from the Rayleigh criterion, how many
particles, the stages and their step counts, the processor grids, and which outputs are
computed. ``check_plan`` turns unstable or impossible settings into SceneErrors.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field

from cfdemrun import machine, physics
from cfdemrun.disk import OutputSize, human
from cfdemrun.errors import SceneError

from .fluid_plan import (AUTO_PORE_PRESSURE_COUPLING, FluidPlan, contact_time, coupling_interval,
                         exchanges_per_cfd_step, make_fluid_plan, pore_pressure_coupling_number, runs_into_water)
from .packing import preparation, settle_friction
from .packing import problems as packing_problems
from .scene import Scene

# Memory of one LIGGGHTS particle with its neighbour list and contact history, measured on
# the collapse preset (about 35 k particles): the log's "Memory usage per processor".
BYTES_PER_PARTICLE = 2500
# Fewest DEM steps per Hertz collision at the fastest impact (grains landing after the
# settling fall): the stress map lost grains at 2.31 and was stable at 2.44.
MIN_STEPS_PER_CONTACT = 2.4
RELAX_TIME = 0.02  # s of settling after the top is trimmed flat
# The settling must last at least this share of the time the top of the loose fill takes to fall to the
# mass's top (a free fall), or the grains still in the air are trimmed off and the column stands short and
# loose. Measured on the collapse into water at twice its size (10 x 20 cm, 2 mm beads, its fill's top 35 cm
# above the column's, a 0.267 s fall; Dec 25): settle_time 0.2 s (0.75 of it) left the column 0.159 m high
# and its interior packed to 0.49, 0.24 s (0.90) 0.195 m and 0.60, 0.3 s (1.12) 0.202 m and 0.62; the
# preset's column (1.04) settled to 0.63 and the quick validation's small one (0.94) to 0.62.
MIN_SETTLE_OVER_LANDING = 0.92
# Diameters between the raised gate's lower edge and the column top: the gate stops there
# and stays (LIGGGHTS loses a mesh wall that is re-created mid-run, so it is never removed).
GATE_CLEARANCE = 5
# Ranks from which a dry release re-chooses its processor grid at every restart, as its mass moves
# (balance.py). Each segment costs a fresh engine, 0.6-1.0 s: 1.5 % of the slide to rest on 2
# ranks, where the best grid of each moment would win 2 %; on 4 ranks it wins 10 % (bench
# balance, docs/design.md).
REGRID_MIN_RANKS = 4


@dataclass(frozen=True)
class Box:
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def size(self, axis: int) -> float:
        return self.hi[axis] - self.lo[axis]


@dataclass
class Stage:
    name: str
    box: Box
    grid: tuple[int, int, int]
    balance: float  # ideal 1.0: the largest rank's share of the particles times the rank count
    steps: int


@dataclass
class Event:
    """Something the release stage does at a given time after the gate opens."""

    time: float
    step: int
    actions: list[str]
    label: str


@dataclass
class Plan:
    engines: list[str]
    models: dict
    np: int
    timestep: float
    rayleigh_time: float
    rayleigh_fraction: float
    contact_time: float
    steps_per_contact: float
    impact_overlap_fraction: float
    time_unit: float
    release_time: float
    gate_clear_time: float
    gate_lift: float
    particles_kept: int
    particles_inserted: int
    memory_mb: float
    cutoff: float
    fill_top: float
    trim_height: float
    stages: list[Stage]
    events: list[Event]
    runout_every_steps: int
    rest: dict
    outputs: dict
    fluid: FluidPlan | None = None
    warnings: list[str] = field(default_factory=list)
    regrid: bool = False  # a dry release re-chooses its processor grid at every restart (stages.py)
    settle_friction: float | None = None  # every contact's while the mass settles (None: the material's)
    preparation: str = ""  # how the mass is packed, in words (packing.py)

    def to_dict(self) -> dict:
        return asdict(self)

    def gate_stop_step(self) -> int | None:
        """The release step where the gate stops (None for a held gate)."""
        return next((ev.step for ev in self.events if "gate_stop" in ev.actions), None)

    def estimated_wall_s(self) -> dict[str, float]:
        """Wall time [s] of each stage on a machine like the reference one, by the cost model
        below; a release that stops at rest takes at most its estimate."""
        settle, release = self.stages
        ranks = settle.grid[0] * settle.grid[1] * settle.grid[2]
        out = {"settle": self.particles_inserted * settle.steps / _rate(ranks, SETTLE_RATE_PER_CORE, SETTLE_PARALLEL_EFFICIENCY)}
        out["release"] = self.particles_kept * release.steps / _rate(self.np)
        if self.fluid is not None:
            f = self.fluid
            cfd_steps = release.steps / (f.coupling_interval * f.exchanges_per_cfd_step)
            exchanges = release.steps / f.coupling_interval
            work = (f.cells[0] * f.cells[1] * f.cells[2] * cfd_steps * CFD_CELL_STEP_S
                    + self.particles_kept * exchanges * EXCHANGE_PARTICLE_S)
            out["release"] += work / (_rate(self.np) / DEM_RATE_PER_CORE)
        return out

    def output_size(self) -> OutputSize:
        """What the run writes at most [bytes], by the sizes measured below: the front and the
        snapshot dumps, the contact dumps, the restarts (a coupled release keeps all of its own
        until it ends, a dry one the newest two), the fluid fields at every write (twice on more
        than one rank: the processor directories and the reconstructed times), the coupled
        solver's logs, the VTK files and figures. A release that stops at rest writes less."""
        settle, release = self.stages
        n = self.particles_inserted
        snapshots = len(self.outputs["snapshots_T"]) + (1 if self.rest.get("stop") else 0)
        restarts = 1 + (sum("restart" in e.actions for e in self.events) if self.fluid else 2)
        restart = n * RESTART_BYTES_PER_PARTICLE
        total = (n * (release.steps // self.runout_every_steps + 1) * FRONT_BYTES_PER_PARTICLE
                 + n * snapshots * (SNAPSHOT_BYTES_PER_PARTICLE + (VTK_BYTES_PER_PARTICLE if self.outputs["vtk"] else 0))
                 + n * len(self.outputs["forces_T"]) * FORCES_BYTES_PER_PARTICLE
                 + restarts * restart + RUN_FIXED_BYTES)
        figures = 2 + snapshots + len(self.outputs["forces_T"])  # runout, profiles, velocity and force maps
        largest = restart
        if self.fluid is not None:
            f = self.fluid
            cells = f.cells[0] * f.cells[1] * f.cells[2]
            write = cells * FIELD_BYTES_PER_CELL
            copies = 2 if self.np > 1 else 1
            total += (math.ceil(f.end_time / f.write_interval) + 1) * write * copies + cells * MESH_BYTES_PER_CELL * copies
            total += release.steps / (f.coupling_interval * f.exchanges_per_cfd_step) * LOG_BYTES_PER_CFD_STEP
            figures += 2 + snapshots
            largest = max(largest, write)
        if self.outputs["plots"]:
            total += figures * FIGURE_BYTES
        return OutputSize(total, largest)

    def rows(self) -> list[tuple[str, str]]:
        """The plan as a person reads it: one (label, text) row per decision."""
        settle, release = self.stages
        rows = [("engines", " + ".join(ENGINE_NAMES[e] for e in self.engines)),
                ("particles", f"{self.particles_inserted:,} inserted, {self.particles_kept:,} kept in the mass"),
                ("contact", f"{self.models['contact']}, rolling resistance {self.models['rolling_resistance']}"),
                ("DEM step", f"{self.timestep:.3g} s = {self.rayleigh_fraction:g} Rayleigh time, "
                             f"{self.steps_per_contact:.1f} steps per contact, impact overlap "
                             f"{100 * self.impact_overlap_fraction:.1f} % of d"),
                ("time unit", f"T = sqrt(h0/g) = {self.time_unit:.4g} s; release to T = "
                              f"{self.release_time / self.time_unit:g}"
                              + (" at most (stops at rest)" if self.rest.get("stop") else ""))]
        for st in self.stages:
            rows.append((f"{st.name} stage", f"{st.steps:,} DEM steps on {_grid(st.grid)} ranks "
                                             f"(load balance {st.balance:.2f}; 1 is even)"
                                             + ("; the grid re-chosen at every restart from where the grains are"
                                                if st is release and self.regrid else "")))
        if self.fluid is not None:
            f = self.fluid
            x0, x1 = f.water_x
            gauges = ", ".join(f"{g['x']:g}" for g in f.gauges)
            rows += [("water", f"{1e3 * f.water_depth:g} mm deep from x = {x0:g} m"
                               + (" (the gate, which holds it)" if x0 > 0 else " (the back wall)")
                               + f" to {x1:g} m, air above" + (f"; gauges at x = {gauges} m" if gauges else ""))]
            mesh = f"{_grid(f.cells, ' x ')} cells of {1e3 * f.cell:g} mm on {_grid(f.grid)} ranks"
            if len(f.x_blocks) > 1:
                (_, fine, _, _), (_, _, grown, _), (x0, x1, n, _) = f.x_blocks
                mesh = (f"{_grid(f.cells, ' x ')} cells on {_grid(f.grid)} ranks: of {1e3 * f.cell:g} mm to x = {fine:.4g} m "
                        f"(beyond the grains' reach and the gauges), growing over {grown} cells to "
                        f"{1e3 * (x1 - x0) / n:.3g} mm beyond")
            rows += [("fluid mesh", mesh),
                     ("CFD step", f"{f.dt:.3g} s (Courant {f.courant:.2f}; capillary limit {f.capillary_dt:.2g} s), "
                                  f"{f.exchanges_per_cfd_step} exchange{'s' if f.exchanges_per_cfd_step > 1 else ''} "
                                  f"per CFD step, one every {f.coupling_text}"),
                     ("models", ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in f.models.items()
                                          if not isinstance(v, bool))),
                     ("averaging", _averaging(f.averaging, f.models["void_fraction"])),
                     ("void fraction filter", f.filter_text)]
        rows.append(("packing", self.preparation))
        rows.append(("memory", f"~{self.memory_mb:.0f} MB for the particles"))
        wall = self.estimated_wall_s()
        rows.append(("wall time", ("at most " if self.rest.get("stop") else "")
                     + f"~{_minutes(sum(wall.values()))} on a machine like the 2-core reference one "
                       f"(settle {_minutes(wall['settle'])}, release {_minutes(wall['release'])})"))
        size = self.output_size()
        rows.append(("disk", f"~{human(size.total)} written at most (dumps, restarts"
                             + (", fluid fields" if self.fluid else "") + f"); {human(size.reserve)} kept free"))
        o = self.outputs
        rows.append(("outputs", f"snapshots at T = {', '.join(f'{t:g}' for t in o['snapshots_T'])}; runout every "
                                f"T = {o['runout_every_T']:g}" + ("; vtk" if o["vtk"] else "")
                                + ("; plots" if o["plots"] else "")))
        rows += [("warning", w) for w in self.warnings]
        return rows


ENGINE_NAMES = {"dem": "LIGGGHTS (DEM)", "cfd": "cfdemSolverVOF (OpenFOAM VOF coupled to the DEM)"}

# The cost model of estimated_wall_s, measured on the 2-core reference machine (Dec 20-21 2026,
# Debian's engine). The DEM of a release does about 1.4e6 particle-steps/s per core and 2 ranks do
# 0.95 of twice that: the default submerged collapse to rest on 2 ranks (`bench dem_limit`, T =
# 0-40.5) ran its DEM at 1.40e6 per core, and `bench dem_speed` gave 2-rank / 1-rank ratios of
# 0.81-1.09 (dry release, coupled). In a coupled release the fluid costs ~8.3e-6 core-s per cell and
# CFD step and the coupling ~6.4e-7 core-s per particle and exchange: that run's 382 s outside the
# DEM, split as measured at T = 0-4 (9.4 % of it coupling). The settling, a loose fill, steps at
# 2.6e6 per core serially (2.4-2.9e6 measured) and 0.7 of twice that on 2 ranks (1.65-2.05e6 per
# core). The model against its runs: release to rest 3,043 s for 3,045 s measured; the first T = 1
# of the submerged collapse 143 / 75 s on 1 / 2 ranks for 169 / 81 s; the dry release to T = 2
# 257 / 135 s for 203 / 126 s; the machine's own spread is +-15-20 % from one hour to the next.
# (Fitted Dec 2026 on the first T = 4 alone, 2.6e6 per core, the model took 1.7x too little for a
# run to rest on the machine of Dec 20.)
DEM_RATE_PER_CORE = 1.4e6
PARALLEL_EFFICIENCY = 0.95
SETTLE_RATE_PER_CORE = 2.6e6
SETTLE_PARALLEL_EFFICIENCY = 0.7
CFD_CELL_STEP_S = 8.3e-6
EXCHANGE_PARTICLE_S = 6.4e-7


# What a run writes, measured with du -sb (Dec 2026) on the tiny dry collapse of the tests (771
# grains inserted, 688 kept, T = 0-2: 1.48 MB), the small submerged collapses and slide of the
# tests (2.7 k grains, 36 x 16 and 120 x 32 cells, 1 and 2 ranks: 13.2-19.7 MB) and two submerged
# collapses that stopped at rest at T = 20 and 24 (32.9 and 38.5 MB). Per grain or cell: a front
# dump (id x y z, every runout sample) 23.4 kB / 688 and 93 kB / 2,417 grains; a snapshot (id type
# x y z v r f) 73 kB / 688, 299 kB / 2,417; the contact dump of a force output with its table
# 223 kB / 688, 1.06 MB / 2,417; a restart 248 kB / 688, 1.12 MB / 2,708; one write of the fluid
# fields (alpha, U, p, p_rgh, phi, Ksl, voidfraction) 147 kB / 576 cells; the mesh 140 kB / 576
# cells; the logs of the coupled release (the solver's and LIGGGHTS') 6.39 MB over 1,900 CFD steps;
# a figure 35-160 kB; a .vtp the base64 of 112 bytes per grain. The estimate is generous: 2.84 MB
# for the tiny collapse, 1.3-1.7 times the small ones, 144 MB for the two that stopped at rest
# (their cap is T = 50).
FRONT_BYTES_PER_PARTICLE = 40
SNAPSHOT_BYTES_PER_PARTICLE = 130
FORCES_BYTES_PER_PARTICLE = 450
RESTART_BYTES_PER_PARTICLE = 450
VTK_BYTES_PER_PARTICLE = 160
FIELD_BYTES_PER_CELL = 260
MESH_BYTES_PER_CELL = 250
LOG_BYTES_PER_CFD_STEP = 3400
FIGURE_BYTES = 100e3
RUN_FIXED_BYTES = 500e3  # scene, plan, the DEM logs, the tables


def _rate(ranks: int, per_core: float = DEM_RATE_PER_CORE, efficiency: float = PARALLEL_EFFICIENCY) -> float:
    """Particle-steps/s on ranks ranks: per_core serially, efficiency of ranks times that on more."""
    return per_core * ranks * (efficiency if ranks > 1 else 1.0)


def _grid(grid, sep: str = "x") -> str:
    return sep.join(str(n) for n in grid)


def _averaging(a: dict, model: str) -> str:
    """The fluid's averaging kernel as a person reads it."""
    if a["length_m"] == 0:
        return f"the cells alone ({model}, spread {1e3 * a['model_spread_m']:.2g} mm), no smoothing"
    return (f"{a['diameters']:g} d = {1e3 * a['length_m']:.3g} mm: {model} on the cells "
            f"{1e3 * a['model_spread_m']:.2g} mm and {a['smoothing']} smoothing over {1e3 * a['smoothing_length_m']:.3g} mm "
            f"(the bed keeps {100 * a['bed_kept_at_half_height']:.1f} % of its solid fraction half way up)")


def _minutes(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


def _mass_area(scene: Scene) -> float:
    g = scene.geometry
    if g.kind == "collapse":
        return g.column_length * g.column_height
    return 0.5 * g.column_length * scene.slide_mass_height


def _mass_box(scene: Scene) -> tuple[tuple[float, float], tuple[float, float]]:
    """x and z extent of the initial granular mass."""
    g = scene.geometry
    if g.kind == "collapse":
        return (0.0, g.column_length), (0.0, g.column_height)
    top = scene.slide_top
    return (0.0, g.column_length), (top - scene.slide_mass_height, top)


def processor_grid(nranks: int, box: Box, mass_lo, mass_hi, cutoff: float, shift_x: bool = False):
    """The uniform grid that spreads the initial mass best (LIGGGHTS 3.8 has no balancer), and the
    box it cuts.

    Each axis is cut into equal slices. A rank's load is its largest share of the mass extent
    (uniform density assumed) plus the ghosts it copies from its neighbours: within the cutoff of
    each cut face, 2 cutoff / slice width of its own, at most all of them. A slab 1.2 mm wide
    across the 2.4 mm periodic width is all ghosts: every rank then holds every particle. With
    shift_x the box may reach below its low x end, so that two slices along x cut the mass in
    the middle (the back half of a collapsing column stays where it is). Cells thinner than the
    cutoff are not allowed; ties go to the grid with the thickest cells. Returns (grid, balance
    = the largest rank's share of the particles x nranks, box).
    """
    best = None
    for grid in itertools.product(range(1, nranks + 1), repeat=3):
        if math.prod(grid) != nranks:
            continue
        cut = box
        if shift_x and grid[0] == 2 and mass_lo[0] + mass_hi[0] < box.lo[0] + box.hi[0]:
            cut = Box((mass_lo[0] + mass_hi[0] - box.hi[0], *box.lo[1:]), box.hi)
        widths = [cut.size(a) / grid[a] for a in range(3)]
        if min(widths) < cutoff:
            continue
        share, ghosts = 1.0, 1.0
        for a in range(3):
            lo, hi = mass_lo[a], mass_hi[a]
            extent = max(hi - lo, 1e-300)
            slices = [
                max(0.0, min(hi, cut.lo[a] + (k + 1) * widths[a]) - max(lo, cut.lo[a] + k * widths[a]))
                for k in range(grid[a])
            ]
            share *= max(slices) / extent
            if grid[a] > 1:
                ghosts *= 1.0 + min(1.0, 2.0 * cutoff / widths[a])
        key = (round(share * ghosts, 9), -min(w / cutoff for w in widths))
        if best is None or key < best[0]:
            best = (key, grid, share, cut)
    if best is None:
        return (1, 1, 1), 1.0, box
    return best[1], best[2] * nranks, best[3]


def insertion(scene: Scene) -> tuple[int, int, float]:
    """Particles kept after trimming, particles inserted, and the top of the loose fill."""
    d, g, num = scene.material.diameter, scene.geometry, scene.numerics
    v_p = physics.sphere_volume(d)
    kept = int(round(num.expected_packing * _mass_area(scene) * g.width / v_p))
    inserted = int(math.ceil(kept * num.fill_excess))
    (mx0, mx1), (mz0, mz1) = _mass_box(scene)
    fill_height = inserted * v_p / (num.fill_fraction * ((mx1 - mx0) - d) * g.width)
    fill_bottom = mz1 if g.kind == "slide" else mz0
    return kept, inserted, fill_bottom + d / 2 + fill_height


def settle_fall_height(scene: Scene) -> float:
    """Largest free fall of a grain: from the top of the loose fill to the lowest floor."""
    return insertion(scene)[2] - _mass_box(scene)[1][0]


def dem_timestep(scene: Scene) -> float:
    """The DEM step [s]: numerics.timestep, else numerics.rayleigh_fraction of the Rayleigh time."""
    m, num = scene.material, scene.numerics
    if num.timestep is not None:
        return num.timestep
    return num.rayleigh_fraction * physics.rayleigh_time(m.diameter, m.density, m.youngs_modulus, m.poisson_ratio)


def make_plan(scene: Scene, nranks: int = 1, regrid: bool | None = None) -> Plan:
    """regrid: force a dry release's re-gridding on or off (None: on from REGRID_MIN_RANKS)."""
    check_scene(scene, nranks)
    m, g, num = scene.material, scene.geometry, scene.numerics
    d = m.diameter
    t_r = physics.rayleigh_time(d, m.density, m.youngs_modulus, m.poisson_ratio)
    dt = dem_timestep(scene)
    t_unit = physics.time_unit(scene.height_scale)
    v_impact = math.sqrt(2 * physics.G * scene.height_scale)
    t_c = contact_time(scene)
    overlap = physics.hertz_impact_overlap(d, m.density, m.youngs_modulus, m.poisson_ratio, v_impact)

    kept, inserted, fill_top = insertion(scene)
    (mx0, mx1), (mz0, mz1) = _mass_box(scene)
    cutoff = d * (1 + num.skin_fraction)

    gate_top = mz1 + 2 * d
    lift = (mz1 - mz0) + GATE_CLEARANCE * d
    gate_clear = math.inf if scene.gate.held else lift / scene.gate.speed
    release_top = gate_top + lift + 2 * d
    release_time = scene.last_T * t_unit

    settle_box = Box((0.0, 0.0, mz0 - d if g.kind == "slide" else 0.0), (mx1, g.width, fill_top + d))
    release_box = Box((0.0, 0.0, 0.0), (g.tank_length, g.width, release_top))
    # the settling mass falls into the column it ends as: split what it ends as
    settle_grid, settle_bal, settle_box = processor_grid(nranks, settle_box, (mx0, 0, mz0), (mx1, g.width, mz1), cutoff)
    # A collapse's back half stays where it is: cut the column in the middle. A slide's whole mass
    # moves down the incline onto the rank ahead (2 ranks, T = 0-4: 104 s against 78 s split
    # across the width), so it keeps the split that shares every stretch of the mass.
    release_grid, release_bal, release_box = processor_grid(nranks, release_box, (mx0, 0, mz0), (mx1, g.width, mz1),
                                                            cutoff, shift_x=g.kind == "collapse")
    settle_steps = int(math.ceil((num.settle_time + RELAX_TIME) / dt))
    # A submerged release is driven by the CFD: DEM events fall on CFD steps.
    quantum = coupling_interval(scene, dt) * exchanges_per_cfd_step(scene, dt) if scene.fluid else 1
    release_steps = int(math.ceil(release_time / dt / quantum)) * quantum
    fluid = make_fluid_plan(scene, dt, release_steps, mz1, t_unit, nranks) if scene.fluid else None
    stages = [
        Stage("settle", settle_box, settle_grid, settle_bal, settle_steps),
        Stage("release", release_box, release_grid, release_bal, release_steps),
    ]
    # A coupled run restarts where the DEM restart and the CFD fields were written together.
    restart_every = scene.fluid.write_every_T if fluid else None
    every = max(1, int(round(scene.outputs.runout_every_T * t_unit / dt)))
    rest = rest_check(scene, every, quantum, dt, t_unit)
    events = release_events(scene, dt, t_unit, gate_clear, release_steps, quantum, restart_every,
                            rest["check_every_steps"])

    warnings = []
    if max(settle_bal, release_bal) > 1.3 and nranks > 1:
        warnings.append(
            f"processor grid: the best uniform split leaves one rank {max(settle_bal, release_bal):.2f}x "
            "its fair share of particles")
    if overlap / d > 0.05:
        warnings.append(f"material.youngs_modulus: impact overlap {overlap / d:.1%} of a diameter exceeds 5 %")

    if scene.fluid and scene.height_scale > scene.fluid.water_depth and not runs_into_water(scene):
        warnings.append(f"fluid.water_depth: {scene.fluid.water_depth:.3g} m leaves the top of the mass dry")
    if fluid and fluid.regime["regime"] == "viscous" and scene.stops_at_rest:
        r = scene.rest
        warnings.append(f"end_T: 'auto' in the viscous regime (St {fluid.regime['St']:.2g}) stops where the front moves "
                        f"less than {r.front_diameters_per_T:g} d per T and the grains' rms speed stays below "
                        f"{r.speed_fraction:g} sqrt(g h0): a dense column that creeps slower was stopped so (the small "
                        "collapse at 20 mPa s, 'at rest' at T = 3.1 moving 0.4 d per T; docs/physics.md, the viscous "
                        "regime); set end_T")
    if fluid and fluid.void_fraction_relaxation_time > 0:
        pore = pore_pressure_coupling_number(scene, fluid.dt)
        if pore > AUTO_PORE_PRESSURE_COUPLING:
            warnings.append(f"fluid.coupling_interval: the pore pressure coupling number {pore:.2g} of the CFD step "
                            f"exceeds {AUTO_PORE_PRESSURE_COUPLING}: the runout depends on the step (at 0.15 it was "
                            "12 % above the converged one at 10 mPa s, 33 % at 20 mPa s; docs/physics.md, the viscous "
                            "regime); " + ("at one exchange a DEM step and one exchange a CFD step the DEM step is "
                                           "the limit" if fluid.coupling_interval * fluid.exchanges_per_cfd_step == 1
                                           else "fluid.coupling_interval=auto and fluid.exchanges_per_cfd_step=auto "
                                                "keep within it"))

    return Plan(
        engines=["dem", "cfd"] if fluid else ["dem"],
        models={"contact": "hertz, tangential history (Coulomb limit)",
                "rolling_resistance": (f"{m.rolling_model} {m.rolling_friction:g}"
                                       + (f", damping {m.rolling_damping:g}" if m.rolling_model == "epsd" else "")
                                       if m.rolling_friction > 0 else "none"),
                "gravity": True,
                "fluid": fluid.models if fluid else None},
        np=nranks,
        timestep=dt,
        rayleigh_time=t_r,
        rayleigh_fraction=dt / t_r,
        contact_time=t_c,
        steps_per_contact=t_c / dt,
        impact_overlap_fraction=overlap / d,
        time_unit=t_unit,
        release_time=release_time,
        gate_clear_time=gate_clear,
        gate_lift=lift,
        particles_kept=kept,
        particles_inserted=inserted,
        memory_mb=inserted * BYTES_PER_PARTICLE / 1e6,
        cutoff=cutoff,
        fill_top=fill_top,
        trim_height=mz1 - d / 2,
        stages=stages,
        events=events,
        runout_every_steps=every,
        rest=rest,
        outputs={
            "runout_every_T": scene.outputs.runout_every_T,
            "snapshots_T": sorted({0.0, *scene.outputs.profiles_T, *scene.outputs.velocity_T, scene.last_T}),
            "forces_T": sorted(set(scene.outputs.forces_T)),
            "vtk": scene.outputs.vtk,
            "plots": scene.outputs.plots,
        },
        fluid=fluid,
        warnings=warnings,
        regrid=fluid is None and nranks > 1 and (nranks >= REGRID_MIN_RANKS if regrid is None else regrid),
        settle_friction=settle_friction(scene),
        preparation=preparation(scene),
    )


def rest_check(scene: Scene, runout_every: int, quantum: int, dt: float, t_unit: float) -> dict:
    """The rest criterion in the engines' terms: checked every check_every_steps (the runout
    sampling, on a multiple of quantum), at rest after window_checks checks in a row in which
    the rms grain speed stayed below max_rms_speed_m_s and the foremost grain moved less than
    max_front_move_m since the window began."""
    r, d = scene.rest, scene.material.diameter
    every = max(quantum, int(round(runout_every / quantum)) * quantum)
    return {
        "check_every_steps": every,
        "check_every_T": every * dt / t_unit,
        "window_checks": max(1, int(round(r.window_T * t_unit / (every * dt)))),
        "max_rms_speed_m_s": r.speed_fraction * math.sqrt(physics.G * scene.height_scale),
        "max_front_move_m": r.front_diameters_per_T * d * r.window_T,
        "stop": scene.stops_at_rest,
        "cap_T": scene.last_T,
    }


def nearest_step(t: float, dt: float, quantum: int = 1) -> int:
    """The multiple of quantum DEM steps nearest to time t, by OpenFOAM's rule for the time steps
    at which runTime-controlled writes happen (the first step with t_step + dt_cfd / 2 >= t), so
    that a coupled run's DEM output, restarts and fluid fields land on the same steps."""
    return quantum * max(0, math.ceil(t / (quantum * dt) - 0.5 - 1e-9))


def release_events(scene: Scene, dt: float, t_unit: float, gate_clear: float, release_steps: int,
                   quantum: int = 1, restart_every_T: float | None = None,
                   rest_every: int | None = None) -> list[Event]:
    """Snapshots, force dumps, the gate's stop, restart points and rest checks, in time order,
    on steps that are multiples of quantum (the coupling interval of a submerged run). Restarts
    come every restart_every_T (a submerged run: where the fluid fields are written) or else every
    unit of T once the gate has stopped; rest checks every rest_every steps."""
    acts: dict[int, set[str]] = {}

    def add(T: float, action: str):
        step = nearest_step(T * t_unit, dt, quantum)
        # the end of the release is a whole number of exchanges: what falls within one goes there
        acts.setdefault(release_steps if step >= release_steps - quantum else step, set()).add(action)

    for T in {0.0, *scene.outputs.profiles_T, *scene.outputs.velocity_T}:
        add(T, "snapshot")
    for T in scene.outputs.forces_T:
        add(T, "forces")
    if not scene.gate.held:
        acts.setdefault(min(int(math.ceil(gate_clear / dt / quantum)) * quantum, release_steps), set()).add("gate_stop")
    every = restart_every_T or 1.0
    k = 1
    while k * every < scene.last_T - 1e-9:
        if restart_every_T or scene.gate.held or k * every * t_unit > gate_clear:
            add(k * every, "restart")
        k += 1
    acts.setdefault(release_steps, set()).update({"snapshot", "restart"})
    for step in range(rest_every or release_steps + 1, release_steps, rest_every or 1):
        acts.setdefault(step, set()).add("rest_check")
    order = ["gate_stop", "snapshot", "forces", "restart", "rest_check"]
    return [
        Event(step * dt, step, sorted(a, key=order.index), f"T{step * dt / t_unit:.2f}")
        for step, a in sorted(acts.items())
    ]


def check_scene(scene: Scene, nranks: int) -> None:
    """Cross-field checks that pydantic's per-field ranges cannot express."""
    m, g, num = scene.material, scene.geometry, scene.numerics
    d = m.diameter
    problems = packing_problems(scene)
    if nranks < 1 or nranks > 1024:
        problems.append(f"np: {nranks} must lie in [1, 1024]")
    t_r = physics.rayleigh_time(d, m.density, m.youngs_modulus, m.poisson_ratio)
    if num.timestep is not None and num.timestep > t_r:
        problems.append(
            f"numerics.timestep: {num.timestep:.3g} s exceeds the Rayleigh limit {t_r:.3g} s "
            f"(allowed (0, {t_r:.3g}]; 0.1-0.3 of it is usual)")
    if g.width < 2 * d:
        problems.append(f"geometry.width: {g.width:.3g} m must be at least 2 particle diameters ({2 * d:.3g} m)")
    if g.kind == "collapse":
        if g.column_length >= g.tank_length and not scene.closed_box:
            problems.append(
                f"geometry.column_length: {g.column_length:.3g} m must be shorter than "
                f"geometry.tank_length ({g.tank_length:.3g} m), or equal to it with gate.held (a closed box)")
        for key in ("column_length", "column_height"):
            if getattr(g, key) < 4 * d:
                problems.append(f"geometry.{key}: {getattr(g, key):.3g} m must be at least 4 diameters ({4 * d:.3g} m)")
    else:
        if g.column_length >= g.slope_toe:
            problems.append(
                f"geometry.column_length: the gate ({g.column_length:.3g} m) must stand on the incline, "
                f"before its toe (geometry.slope_toe = {g.slope_toe:.3g} m)")
        if g.slope_toe >= g.tank_length:
            problems.append(
                f"geometry.slope_toe: {g.slope_toe:.3g} m must lie inside the tank "
                f"(geometry.tank_length = {g.tank_length:.3g} m)")
        if scene.slide_mass_height < 4 * d:
            problems.append("geometry.column_length: the mass must be at least 4 diameters high")
    if not problems:
        problems += _collision_resolution(scene, t_r) + _settles_in_time(scene) + _fits_the_machine(scene)
    if problems:
        raise SceneError(problems)


# A run may take this share of the machine's memory (LIGGGHTS, OpenFOAM and the OS need the rest).
MEMORY_SHARE = 0.5


def _fits_the_machine(scene: Scene) -> list[str]:
    """The particles' memory (BYTES_PER_PARTICLE, measured) against this machine's."""
    _, inserted, _ = insertion(scene)
    limit = int(MEMORY_SHARE * machine.memory_mb() * 1e6 / BYTES_PER_PARTICLE)
    if inserted <= limit:
        return []
    # the count goes as d^-3: the smallest diameter that fits this scene's geometry
    d_min = scene.material.diameter * (inserted / limit) ** (1 / 3)
    return [f"material.diameter: {scene.material.diameter:.3g} m needs {inserted:.3g} particles "
            f"({inserted * BYTES_PER_PARTICLE / 1e6:.3g} MB); {limit:.3g} fit in half of this machine's "
            f"{machine.memory_mb() / 1e3:.0f} GB (material.diameter >= {d_min:.2g} m for this geometry)"]


def _settles_in_time(scene: Scene) -> list[str]:
    """The settling lasts long enough for the top of the loose fill to land on the mass (MIN_SETTLE_OVER_LANDING)."""
    fall = insertion(scene)[2] - _mass_box(scene)[1][1]
    landing = math.sqrt(2 * max(fall, 0.0) / physics.G)
    settle = scene.numerics.settle_time
    if settle >= MIN_SETTLE_OVER_LANDING * landing:
        return []
    return [f"numerics.settle_time: {settle:.3g} s ends before the top of the loose fill, {fall:.3g} m above the "
            f"mass, has fallen onto it ({landing:.3g} s); the grains still in the air would be trimmed off, the "
            f"column left short and loose (allowed >= {MIN_SETTLE_OVER_LANDING * landing:.3g} s)"]


def _collision_resolution(scene: Scene, t_r: float) -> list[str]:
    """A step must resolve the fastest collision, not only the Rayleigh wave."""
    m, num = scene.material, scene.numerics
    dt = dem_timestep(scene)
    fall = settle_fall_height(scene)
    t_c = physics.hertz_contact_time(m.diameter, m.density, m.youngs_modulus, m.poisson_ratio,
                                     math.sqrt(2 * physics.G * fall))
    if t_c / dt < MIN_STEPS_PER_CONTACT:
        key = "numerics.timestep" if num.timestep is not None else "numerics.rayleigh_fraction"
        return [f"{key}: the DEM step {dt:.3g} s resolves a collision at the settling impact speed in only "
                f"{t_c / dt:.2f} steps; at least {MIN_STEPS_PER_CONTACT} are needed "
                f"(step <= {t_c / MIN_STEPS_PER_CONTACT:.3g} s)"]
    return []
