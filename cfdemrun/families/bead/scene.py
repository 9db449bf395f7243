"""The bead scenes (thesis 4.4.1 and the many-bead check): one glass bead falling from air into
water (`settle`), a suspension of beads settling to a bed in a closed column (`suspension`).

Every field is SI and bounded; the bounds are wide on purpose: they catch signs, zeros and unit
slips, not physics. Cross-field checks (whole cells, the release point in the air, the mesh that
fits the machine) follow the field checks, every problem on its own line naming its field.
"""
from __future__ import annotations

import math
from typing import ClassVar, Literal

from pydantic import Field, ValidationError, model_validator

from cfdemrun import physics
from cfdemrun.errors import SceneError
from cfdemrun.scenefile import (Strict, deep_merge, format_validation_error, pressure_solver_field,
                                pressure_tolerance_field)

# A bed settled from a suspension of these beads: the 22 d fluidised column's interior packed at
# eps 0.44 (docs/physics.md, the face form's packed bed)
BED_PACKING = 0.56
# The pore pressure a settled bed's grains build, felt one CFD step later, diverges above this
# coupling number (physics.ergun_drag_rate x the CFD step). The granular scenes' measured limit
# (fluid_plan.MAX_PORE_PRESSURE_COUPLING: ran at 0.50, diverged from 0.73); here the tall fluidised
# bed with Gidaspow drag at 1e-4 s (0.55 at BED_PACKING) diverged 1.39 s into its settling, a
# bed-wide oscillation of 2.5 ms that grew 1.4 times a period once the bed had consolidated
MAX_PORE_PRESSURE_COUPLING = 0.5
# Cells a bead case may have (a bound, not a measurement: OpenFOAM takes of the order of 1 kB a
# cell, so this is a few GB)
MAX_CELLS = 2_000_000


class FluidProperties(Strict):
    rho: float = Field(gt=0, le=2e4, description="density [kg/m3]")
    mu: float = Field(gt=0, le=10.0, description="dynamic viscosity [Pa s]")

    @property
    def nu(self) -> float:
        return self.mu / self.rho


WATER = FluidProperties(rho=1000.0, mu=1e-3)
AIR = FluidProperties(rho=1.0, mu=1e-5)


class BeadScene(Strict):
    """What both bead scenes share: the box and its mesh, the fluids, the coupling, the contact law."""

    name: str
    box: tuple[float, float, float] = Field(description="x, y, z extent of the closed box [m], each in (0, 1]")
    water_depth: float = Field(gt=0, le=1.0)
    cell: float = Field(0.25e-3, gt=0, le=0.1, description="uniform CFD cell [m]")
    diameter: float = Field(2e-4, gt=0, le=0.01)
    density: float = Field(2500.0, gt=1.0, le=2e4)
    water: FluidProperties = WATER
    air: FluidProperties = AIR
    sigma: float = Field(0.07, ge=0, le=1.0, description="surface tension [N/m]")
    dt_dem: float = Field(gt=0, le=1e-3)
    coupling_interval: int = Field(ge=1, le=10_000, description="DEM steps per exchange")
    cfd_steps_per_coupling: int = Field(1, ge=1, le=1000)
    exchanges_per_cfd_step: int = Field(1, ge=1, le=100)
    end_time: float = Field(gt=0, le=100.0)
    write_interval: float = Field(gt=0, le=100.0)
    void_fraction_model: Literal["centre", "divided", "bigParticle"] = "bigParticle"
    smoothing_radius: float = Field(gt=0, le=0.1, description="bigParticle's smoothing radius [m]")
    drag_model: Literal["DiFelice", "SchillerNaumann", "Gidaspow"] = "DiFelice"
    # The cell form (false) gave a packed bed 0.82 of Ergun's pressure drop with Ergun's own law and
    # a single bead 1.8 % faster than its drag law (docs/physics.md, drag in the pressure equation)
    face_drag: bool = Field(True, description="the drag enters the pressure equation at the faces and the cell "
                                               "velocity is the flux's; false: in the cells' 1/A")
    two_way: bool = True
    void_fraction_min: float = Field(0.3, gt=0, le=1.0)
    youngs: float = Field(5e6, ge=1e3, le=1e12)
    poisson: float = Field(0.45, gt=0, le=0.5)
    restitution: float = Field(gt=0, le=1.0)
    friction: float = Field(0.4, ge=0, le=10.0)
    n_correctors: int = Field(2, ge=1, le=10)
    # PCG to 1e-9: on these small meshes the solve's cost hardly depends on either (Dec 25: the suite's
    # fluidised bed 84 s of pressure with PCG 1e-9, 79 s with 1e-7, 136 s with GAMG 1e-9, 63 s with GAMG
    # 1e-6; hindered settling and still water within a few seconds of each other), so nothing is bought
    # with a looser solve
    pressure_solver: Literal["GAMG", "PCG"] = pressure_solver_field("PCG")
    pressure_tolerance: float = pressure_tolerance_field(1e-9)

    @property
    def dt_cfd(self) -> float:
        return self.coupling_interval * self.dt_dem * self.exchanges_per_cfd_step / self.cfd_steps_per_coupling

    @property
    def cells(self) -> tuple[int, int, int]:
        return tuple(int(round(b / self.cell)) for b in self.box)

    def _problems(self) -> list[str]:
        if any(not 0 < b <= 1.0 for b in self.box):
            return [f"box: {self.box} must be three lengths in 0 < x <= 1 m"]
        problems = []
        if any(abs(b / self.cell - round(b / self.cell)) > 1e-6 for b in self.box):
            problems.append(f"cell: the box {self.box} is not a whole number of cells of {self.cell:g} m")
        elif math.prod(self.cells) > MAX_CELLS:
            problems.append(f"cell: {self.cell:g} m gives {math.prod(self.cells):.3g} cells; at most {MAX_CELLS:.0e} "
                            f"fit (cell >= {max(self.box) / round(MAX_CELLS ** (1 / 3)):.2g} m for this box)")
        if self.void_fraction_model == "bigParticle" and self.smoothing_radius < max(self.cell, self.diameter):
            problems.append(f"smoothing_radius: {self.smoothing_radius:g} m must be at least the cell "
                            f"({self.cell:g} m) and the diameter ({self.diameter:g} m)")
        if self.cfd_steps_per_coupling > 1 and self.exchanges_per_cfd_step > 1:
            problems.append("exchanges_per_cfd_step: with cfd_steps_per_coupling > 1 it must be 1 (one of the two)")
        if self.end_time < self.dt_cfd:
            problems.append(f"end_time: {self.end_time:g} s is shorter than one CFD step ({self.dt_cfd:g} s)")
        return problems

    @model_validator(mode="after")
    def _cross_field(self):
        problems = self._problems()
        if problems:
            raise ValueError("\n".join(problems))
        return self


class SettleScene(BeadScene):
    """One bead released in air above a water pool (thesis 4.4.1)."""

    name: Literal["settle"] = "settle"
    box: tuple[float, float, float] = (4e-3, 4e-3, 8e-3)
    water_depth: float = Field(4e-3, gt=0, le=1.0)
    drop_height: float = Field(1e-3, gt=0, le=1.0, description="the centre's height above the free surface at release")
    dt_dem: float = Field(1e-5, gt=0, le=1e-3)
    # 10 x 1e-5 s = 1e-4 s per exchange and CFD step (capillary limit on 0.25 mm: ~1.3e-4 s)
    coupling_interval: int = Field(10, ge=1, le=10_000)
    end_time: float = Field(0.2, gt=0, le=100.0)
    write_interval: float = Field(0.02, gt=0, le=100.0)
    # bigParticle over 5 cells: a lone bead then keeps eps ~ 1 and sees little of its own wake
    # (terminal velocity +5.2 % at 3 cells, +2.5 % at 4, +1.8 % at 5 on the 0.25 mm mesh)
    smoothing_radius: float = Field(1.25e-3, gt=0, le=0.1)
    restitution: float = Field(0.9, gt=0, le=1.0)

    @property
    def release_height(self) -> float:
        return self.water_depth + self.drop_height

    def _problems(self) -> list[str]:
        problems = super()._problems()
        if problems[:1] and problems[0].startswith("box:"):
            return problems
        if not self.release_height < self.box[2] - self.diameter:
            problems.append(f"drop_height: the release point ({self.release_height:g} m) must lie below the "
                            f"top of the box less a diameter ({self.box[2] - self.diameter:g} m)")
        if not self.water_depth < self.box[2]:
            problems.append(f"water_depth: {self.water_depth:g} m must be below the top of the box ({self.box[2]:g} m)")
        return problems


class SuspensionScene(BeadScene):
    """Beads inserted as a suspension layer in a closed water column settle to a bed."""

    name: Literal["suspension"] = "suspension"
    box: tuple[float, float, float] = (2e-3, 2e-3, 4e-3)
    water_depth: float = Field(3e-3, gt=0, le=1.0)
    n_particles: int = Field(200, ge=1, le=100_000)
    fill_z: tuple[float, float] = Field((1.2e-3, 2.2e-3), description="the suspension layer at t = 0 [m]")
    dt_dem: float = Field(5e-6, gt=0, le=1e-3)
    # 10 x 5e-6 s = 5e-5 s = one CFD step: the settled bed's pore pressure coupling number 0.28
    coupling_interval: int = Field(10, ge=1, le=10_000)
    end_time: float = Field(0.3, gt=0, le=100.0)
    write_interval: float = Field(0.05, gt=0, le=100.0)
    smoothing_radius: float = Field(0.75e-3, gt=0, le=0.1)  # 3 cells
    restitution: float = Field(0.5, gt=0, le=1.0)
    n_outer: int = Field(2, ge=1, le=10)
    seeds: tuple[int, int, int] = (15485863, 32452843, 86028121)

    def _problems(self) -> list[str]:
        problems = super()._problems()
        if problems[:1] and problems[0].startswith("box:"):
            return problems
        lo, hi = self.fill_z
        if not self.diameter < lo < hi <= self.water_depth - self.diameter:
            problems.append(f"fill_z: {self.fill_z} must lie in the water, above the floor: "
                            f"{self.diameter:g} < low < high <= {self.water_depth - self.diameter:g} m")
        if self.closed and not self.water_depth < self.box[2] - self.cell:
            problems.append(f"water_depth: leave an air layer of at least one cell under the lid "
                            f"(water_depth < {self.box[2] - self.cell:g} m)")
        rate = physics.ergun_drag_rate(self.diameter, 1 - BED_PACKING, self.density, self.water.mu)
        if rate * self.dt_cfd > MAX_PORE_PRESSURE_COUPLING:
            fits = int(MAX_PORE_PRESSURE_COUPLING / (rate * self.dt_cfd / self.coupling_interval))
            problems.append(f"coupling_interval: a CFD step of {self.dt_cfd:.3g} s gives the settled bed (packed "
                            f"{BED_PACKING}) a pore pressure coupling number of {rate * self.dt_cfd:.2f}, above "
                            f"{MAX_PORE_PRESSURE_COUPLING} where its pore pressure diverges; coupling_interval <= "
                            f"{max(fits, 1)} fits")
        return problems

    closed: ClassVar[bool] = True  # a closed column (no inflow): the water needs air above it


class FluidisedBedScene(SuspensionScene):
    """A bed of beads, settled from a suspension with the water at rest onto a grid, then water
    pushed up through it from the floor at a sequence of superficial velocities, each held for step_time;
    the column is full of water and open at the top."""

    name: Literal["fluidise"] = "fluidise"
    # A bed many cells high on cells of several diameters. With the drag at the faces a fluidised bed
    # on cells of 1.25 d opened channels a cell wide (0.95 of its weight at 5 mm/s, grains at up to
    # 39 mm/s); on cells of 3.75 d a bed of five diameters was under two cells high and its kernel
    # spread it over the grid. This one, 26 d high and 22 d wide, is seven cells of 3.75 d high
    # (docs/physics.md, "The fluidised bed held longer").
    box: tuple[float, float, float] = (4.5e-3, 4.5e-3, 15e-3)
    cell: float = Field(0.75e-3, gt=0, le=0.1, description="uniform CFD cell [m]")
    water_depth: float = Field(15e-3, gt=0, le=1.0, description="the whole column: no air")
    n_particles: int = Field(13500, ge=1, le=100_000)
    fill_z: tuple[float, float] = Field((1.25e-3, 12e-3), description="the suspension the bed settles from [m]")
    # The beads rest on a grid that lets the water through, high enough that neither the beads nor
    # their drag (spread over smoothing_radius) reach the lower pressure probe.
    grid_z: float = Field(1e-3, ge=0, le=1.0, description="height of the grid the bed rests on [m]")
    # The pore water carries part of a fresh bed's weight until it has drained: this bed's suspension
    # reached the bed by about 1 s and its mean height stopped falling by 1.15 s (Gidaspow drag);
    # at 1 s the water still carried 31 % of its weight
    settle_time: float = Field(1.5, gt=0, le=10.0, description="the beads settle with the water at rest [s]")
    # two packed steps (u_mf about 0.77 mm/s), two fluidised
    velocities: tuple[float, ...] = Field((2e-4, 4e-4, 3e-3, 5e-3), min_length=1, max_length=20,
                                          description="superficial inflow velocities, each held for step_time [m/s]")
    # a fluidised step's pressure drop overshoots the weight by 2 % in its first 0.05 s and is
    # steady after 0.1 s; each step is read over its second half
    step_time: float = Field(0.15, gt=0, le=10.0)
    probe_z: tuple[float, float] = Field((0.125e-3, 14e-3), description="p_rgh probes below and above the bed [m]")
    end_time: float = Field(2.1, gt=0, le=100.0)
    # the least the kernel may be: the cell (and over the diameter)
    smoothing_radius: float = Field(0.76e-3, gt=0, le=0.1)

    closed: ClassVar[bool] = False

    def probe_points(self) -> list[tuple[float, float, float]]:
        """The two p_rgh probes, below and above the bed: cell centres on the column's axis [m]."""
        return [(self.box[0] / 2 + self.cell / 2, self.box[1] / 2 + self.cell / 2, z) for z in self.probe_z]

    def _problems(self) -> list[str]:
        problems = super()._problems()
        if problems[:1] and problems[0].startswith("box:"):
            return problems
        if abs(self.water_depth - self.box[2]) > 1e-12:
            problems.append(f"water_depth: the fluidised column is full of water ({self.box[2]:g} m)")
        need = self.settle_time + len(self.velocities) * self.step_time
        if self.end_time < need - 1e-12:
            problems.append(f"end_time: {self.end_time:g} s is shorter than the settling and the velocity steps "
                            f"({need:g} s)")
        if any(v <= 0 or v > 1.0 for v in self.velocities):
            problems.append("velocities: each in 0 < u <= 1 m/s")
        if not self.grid_z + self.diameter < self.fill_z[0]:
            problems.append(f"fill_z: the suspension must start above the grid (grid_z + diameter = "
                            f"{self.grid_z + self.diameter:g} m)")
        lo, hi = self.probe_z
        if not 0 < lo < hi < self.box[2]:
            problems.append(f"probe_z: ({lo:g}, {hi:g}) must be two heights in the column, 0 < below < above "
                            f"< {self.box[2]:g} m")
        return problems

    def inflow_table(self) -> list[tuple[float, float]]:
        """(time, superficial velocity): zero while the bed settles, then steps (1 ms ramps)."""
        table, t = [(0.0, 0.0), (self.settle_time, 0.0)], self.settle_time
        for u in self.velocities:
            table += [(t + 1e-3, u), (t + self.step_time, u)]
            t += self.step_time
        return table


SCENES = {"settle": SettleScene, "suspension": SuspensionScene, "fluidise": FluidisedBedScene}


def build_scene(data: dict) -> BeadScene:
    """A bead scene from a mapping ('name' picks settle or suspension; default settle)."""
    model = SCENES.get(data.get("name", "settle"))
    if model is None:
        raise SceneError([f"name: {data.get('name')!r} is not a bead scene ({', '.join(SCENES)})"])
    try:
        # onto the defaults, so that --set water.mu=... changes one property of the default water
        return model.model_validate(deep_merge(model().model_dump(), data))
    except ValidationError as exc:
        raise SceneError(format_validation_error(exc)) from None
