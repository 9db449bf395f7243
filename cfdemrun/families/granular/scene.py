"""The Scene: a typed, validated description of one simulation (the single source of truth).

Every field is SI. Presets (presets/*.yaml) give the thesis's values; YAML files and
``--set key.path=value`` override any field. Unknown keys and out-of-range values are
refused with one line per problem naming the dotted field and the allowed range.
"""
from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import Field, ValidationError, field_validator, model_validator

from cfdemrun.errors import SceneError
from cfdemrun.scenefile import (Strict, coerce_numbers, format_validation_error, name_field, pressure_solver_field,
                                pressure_tolerance_field)

Pos = dict(gt=0)


class Material(Strict):
    """Glass beads (thesis Tables 2-1 and 4-1). Friction is per pair of materials."""

    diameter: float = Field(8e-4, gt=0, le=0.05, description="particle diameter [m]")
    density: float = Field(2500.0, gt=0, description="particle density [kg/m3]")
    youngs_modulus: float = Field(
        5e6, ge=5e6, le=1e12,
        description="Young's modulus [Pa]; the thesis ran a value far below the 60 GPa of glass "
                    "to afford a larger DEM step; LIGGGHTS refuses values below 5 MPa in SI units",
    )
    poisson_ratio: float = Field(0.45, gt=0, lt=0.5)
    restitution: float = Field(0.9, gt=0, le=1)
    friction_particle: float = Field(0.4, ge=0, le=10, description="particle-particle")
    friction_wall: float = Field(0.4, ge=0, le=10, description="particle-wall (floor, walls, incline)")
    friction_gate: float = Field(0.6, ge=0, le=10, description="particle-gate")
    rolling_friction: float = Field(
        0.0, ge=0, le=1,
        description="rolling resistance coefficient (of rolling_model) for every contact; "
                    "0 switches the rolling resistance off",
    )
    # cdt: a torque of fixed size against the relative rotation, whose direction flips step to step near
    # rest; epsd: an elastic-plastic spring and dashpot (Ai et al. 2011 recommend this type), the spring
    # limited by the same coefficient; epsd2: Iwashita & Oda's spring, its stiffness from the tangential
    # one, with no dashpot: a small column held 1 s behind its gate still crept at 2-3e-4 m/s in it,
    # against 1e-5 in cdt (validate --full, heap_at_rest). epsd by default (issue 40): it shows no trend in
    # the DEM step, where cdt under water lost 9.5 % of the final runout on halving it (bench dem_step)
    rolling_model: Literal["cdt", "epsd", "epsd2"] = Field(
        "epsd", description="rolling resistance model (LIGGGHTS rolling_friction cdt, epsd or epsd2)")
    rolling_damping: float = Field(
        0.3, ge=0, le=1, description="epsd only: the rolling dashpot's damping, a ratio to its critical value")


class Geometry(Strict):
    """A quasi-2D slab of the lab tank: periodic across its width, walls elsewhere.

    collapse: a rectangular column (column_length x column_height) against the back wall
    x = 0 of a flat tank, held by a gate at x = column_length.
    slide: a triangular mass in the corner between the back wall and a 45 degree incline
    whose toe is at x = slope_toe (the incline runs from height slope_toe * tan(angle) at x = 0
    to the floor); the gate stands at x = column_length, the mass fills up to the
    incline's top height.
    """

    kind: Literal["collapse", "slide"] = "collapse"
    column_length: float = Field(0.0975, gt=0, description="l0 [m]: column length / gate position")
    column_height: float = Field(0.049, gt=0, description="h0 [m] (collapse); for a slide it follows from the incline")
    tank_length: float = Field(0.2925, gt=0, description="[m]")
    width: float = Field(3.2e-3, gt=0, description="periodic slab width [m]")
    slope_angle_deg: float = Field(45.0, gt=0, lt=90)
    slope_toe: float = Field(0.2, gt=0, description="x of the incline's toe [m] (slide)")


class Gate(Strict):
    speed: float = Field(1.0, gt=0, le=100, description="upward gate speed [m/s]")
    held: bool = Field(
        False, description="the gate never opens: the mass stays behind it for the whole run (a bed at rest, "
                           "the static-bed check); a collapse with geometry.tank_length = column_length has no "
                           "gate at all, the column fills a closed box")


class Numerics(Strict):
    """How the DEM is integrated; the step follows from the Rayleigh criterion unless set."""

    rayleigh_fraction: float = Field(0.2, gt=0, le=1, description="DEM step / Rayleigh time")
    timestep: float | None = Field(None, gt=0, description="explicit DEM step [s]; must stay below the Rayleigh limit")
    skin_fraction: float = Field(0.25, gt=0, le=2, description="neighbour skin / diameter")
    fill_fraction: float = Field(0.25, gt=0, le=0.35, description="solid fraction of the random insertion before settling")
    fill_excess: float = Field(1.12, ge=1.0, le=2.0, description="particles inserted / particles kept after trimming the top")
    expected_packing: float = Field(0.6, gt=0.3, lt=0.74, description="settled solid fraction used to size the insertion")
    settle_time: float = Field(0.2, gt=0, description="settling stage duration [s]")
    packing: float | None = Field(
        None, gt=0.3, lt=0.74,
        description="solid fraction the mass is to settle to, in its interior (2 d inside its walls, floor and "
        "top); reached by the sliding friction while settling that packing.CALIBRATION gives (0.5604-0.6551 with "
        "the presets' beads); None: as settle_friction leaves it")
    settle_friction: float | None = Field(
        None, ge=0, le=1.0,
        description="sliding friction of every contact while the column settles (None: the material's); "
        "lower packs denser, the release always uses the material's")
    settle_rolling_friction: float | None = Field(
        None, ge=0, le=1,
        description="rolling resistance of every contact while the column settles (None: the material's); with "
        "settle_friction 1 the presets' 0.45 packs the loosest the settling reaches, from which grains that roll "
        "freely once released relax to 0.58 in the interior (0.60 settled at their own); the relaxation and the "
        "release use the material's")
    seed: int = Field(5731, gt=0, lt=2**31)


class Outputs(Strict):
    """What post-processing computes; times are dimensionless T = t / sqrt(h0 / g)."""

    runout_every_T: float = Field(0.1, gt=0, description="sampling of the runout time series")
    profiles_T: list[float] = Field(default_factory=lambda: [0.0, 2.0, 4.0])
    velocity_T: list[float] = Field(default_factory=lambda: [1.0, 2.0, 3.0])
    forces_T: list[float] = Field(default_factory=lambda: [2.0])
    vtk: bool = True
    plots: bool = True


class Rest(Strict):
    """When the granular mass counts as at rest, checked while the release runs (every
    outputs.runout_every_T): over window_T the front (the foremost grain) has moved less than
    front_diameters_per_T diameters per unit T and the rms grain speed has stayed below
    speed_fraction x sqrt(g h0). With end_T 'auto' the run stops there; else it only reports it."""

    front_diameters_per_T: float = Field(0.5, gt=0, le=100, description="[diameters per unit T]")
    speed_fraction: float = Field(0.01, gt=0, lt=1, description="rms grain speed limit / sqrt(g h0) (the "
                                                               "static cells' limit of the velocity maps)")
    window_T: float = Field(1.0, gt=0, le=100, description="how long both must hold [T]")
    max_T: float = Field(30.0, gt=0, le=1000, description="end_T 'auto' stops here if the mass is still moving [T]")


class Fluid(Strict):
    """Water with air above it, solved by cfdemSolverVOF on a 2D mesh one cell thick in y.

    The mesh has cells of `cell` in x and z and the slab width in y; the tank must be a whole
    number of cells long and high and the gate must stand on a mesh face. With `far_cell`, a
    collapse's tank beyond the grains' reach and the last gauge grows its cells in x up to it.
    """

    water_depth: float = Field(0.07, gt=0, description="still-water level above the floor [m]")
    water_x: tuple[float, float] | None = Field(
        None, description="[from, to] in x of the still water [m]: from the back wall (0) or from the gate, "
                          "which holds it until it rises (a dry mass running into water), to the end wall; "
                          "None: the whole tank")
    gauges_x: list[float] = Field(
        default_factory=list, description="x of the water-level gauges [m]: waves.csv, the leading wave at each "
                                          "(amplitude, arrival, length) and the grains' front Froude number")
    gauge_every_T: float = Field(0.01, gt=0, le=1, description="sampling of the wave gauges and the pore pressure probes [T] (at least every CFD step)")
    tank_height: float = Field(0.1, gt=0, description="height of the CFD box, open to the atmosphere on top [m]")
    water_density: float = Field(1000.0, gt=0, description="[kg/m3]")
    water_viscosity: float = Field(1e-3, gt=0, description="dynamic viscosity [Pa s]")
    air_density: float = Field(1.0, gt=0, description="[kg/m3]")
    air_viscosity: float = Field(1e-5, gt=0, description="dynamic viscosity [Pa s]")
    surface_tension: float = Field(0.07, ge=0, description="[N/m]")
    cell: float = Field(2.5e-3, gt=0, description="CFD cell size in x and z [m]")
    far_cell: float | None = Field(
        None, gt=0,
        description="largest cell in x [m] of a collapse's tank beyond the grains' reach and the last gauge, where "
                    "the cells grow from `cell` by at most 10 % a cell (fluid_plan.x_blocks); None: `cell` "
                    "throughout")
    coupling_interval: int | Literal["auto"] = Field(
        20,
        description="DEM steps per exchange; 'auto': 10, fewer where a viscous liquid's pore pressure needs a "
                    "shorter CFD step to converge (fluid_plan.coupling_interval)")
    exchanges_per_cfd_step: int | Literal["auto"] = Field(
        "auto",
        description="exchanges per CFD step: the CFD step is this many coupling intervals, the fluid solved "
                    "less often than the grains are exchanged; 'auto': as many as the fluid's own limits allow "
                    "(fluid_plan.exchanges_per_cfd_step)")
    max_courant: float = Field(0.5, gt=0, le=1, description="largest Courant number allowed at the gate speed "
                                                            "or the fastest expected flow")
    void_fraction_model: Literal["divided", "centre", "bigParticle"] = "divided"
    void_fraction_min: float = Field(
        0.2, gt=0, lt=1,
        description="floor of the void fraction; below the densest packing a cell reaches (about 0.28 "
                    "at 2.5 mm): a floor that clips turns the grains' motion into spurious d(eps)/dt")
    drag: Literal["DiFelice", "SchillerNaumann", "Gidaspow"] = "DiFelice"
    # The face form is the consistent one in steady states (a packed bed is the Darcy flow of its own void
    # fraction field to 1 %, the cell form's 0.82 of Ergun; no cell-to-cell drift), converges in the CFD step
    # and has its error budget measured (docs/physics.md); since the solver hands a resumed run's particles
    # the velocity they saw (Useen), a killed run resumes to the bit in it too (Dec 22).
    face_drag: bool = Field(
        True,
        description="the drag enters the pressure equation at the faces and the cell velocity is the flux's "
                    "(the face form, every coupled scene's default; docs/physics.md); false: in the cells' 1/A "
                    "(the cell form, the thesis's)")
    averaging_length: float = Field(
        4.5, ge=0, le=100,
        description="width of the kernel through which the fluid sees the grains (void fraction and drag), in "
                    "grain diameters: its standard deviation per direction, the void fraction model's own "
                    "spread over the cells plus the smoothing the solver adds to reach it, so that a mesh can be "
                    "refined at a fixed averaging length (fluid_plan.averaging); 0: no smoothing, the cells alone")
    # explicit, not implicit (Dec 24): the same second moment, so the same averaging length, in five
    # matrix products and no global sum, where the implicit solve took seven PCG iterations with two each:
    # the smoothing from 8.2 % to 1.4 % of the collapse into water, its five seeds' wave amplitudes,
    # runouts and rest times within their scatter of the implicit's (docs/physics.md)
    smoothing: Literal["explicit", "implicit"] = Field(
        "explicit",
        description="how the solver smooths the void fraction and drag fields to the averaging length: explicit "
                    "heat-equation steps (a near-Gaussian kernel) or one implicit diffusion solve (an exponential "
                    "kernel); both of the same standard deviation")
    void_fraction_relaxation_time: float | None = Field(
        None, ge=0, le=1,
        description="time constant of the filter through which the fluid sees the grains' void fraction [s]; "
                    "None: the longer of twice the pore water's relaxation time rho k / (mu eps) of the packed "
                    "bed (Carman-Kozeny) and 10 contact times (fluid_plan), 0: off (a packed bed under still water "
                    "then jitters at mm/s)")
    pressure_solver: Literal["GAMG", "PCG"] = pressure_solver_field("GAMG")
    # 1e-8 by default (docs/physics.md, the pressure solve): the packed bed held under still water on 2 ranks
    # moves at a mean 8.5e-5 / 9.1e-5 / 1.2e-4 m/s at 1e-8 / 1e-7 / 1e-6 (bench pressure_tolerance, Dec 25;
    # issue 11's bound 1e-4), and where the pressure is 2 % of the run (the submerged collapse) nothing is
    # gained. The slides, whose pressure is half their time, solve to 1e-7 (their presets).
    pressure_tolerance: float = pressure_tolerance_field(1e-8)
    gate_in_fluid: bool = Field(True, description="the gate is an impermeable plate lifted through the fluid too "
                                                  "(false: the thesis's set-up, gate in the DEM only)")
    turbulence: Literal["laminar", "kEpsilon"] = "laminar"
    write_every_T: float = Field(1.0, gt=0, description="interval of the fluid fields written [T]")

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data):
        if isinstance(data, dict) and "smoothing_length" in data:
            raise ValueError("fluid.smoothing_length: replaced by fluid.averaging_length, in grain diameters "
                             "(4.5 is the former one-cell smoothing of 2.5 mm cells, 0 no smoothing)")
        return data

    @field_validator("coupling_interval", "exchanges_per_cfd_step", mode="before")
    @classmethod
    def _auto_or_count(cls, value, info):
        if value == "auto":
            return value
        top = 100_000 if info.field_name == "coupling_interval" else 100
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= top:
            raise ValueError(f"must be 'auto' or a whole number in [1, {top}]")
        return value


class Scene(Strict):
    name: str = name_field("collapse")
    material: Material = Material()
    geometry: Geometry = Geometry()
    gate: Gate = Gate()
    numerics: Numerics = Numerics()
    outputs: Outputs = Outputs()
    end_T: float | Literal["auto"] = Field(
        "auto", description="end time in units of sqrt(h0/g) after the gate opens, or 'auto': when the mass "
                            "comes to rest (see rest), at most rest.max_T")
    rest: Rest = Rest()
    fluid: Fluid | None = Field(None, description="absent: dry (DEM only); present: submerged (CFD-DEM)")

    @field_validator("end_T", mode="before")
    @classmethod
    def _end_T(cls, value):
        if value == "auto":
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value <= 1000:
            raise ValueError("must be 'auto' or a number in (0, 1000]")
        return float(value)

    @model_validator(mode="after")
    def _times_inside_run(self):
        last = "rest.max_T" if self.stops_at_rest else "end_T"
        for key in ("profiles_T", "velocity_T", "forces_T"):
            for t in getattr(self.outputs, key):
                if not 0 <= t <= self.last_T:
                    raise ValueError(f"outputs.{key}: {t} must lie in [0, {last} = {self.last_T}]")
        return self

    @property
    def stops_at_rest(self) -> bool:
        return self.end_T == "auto"

    @property
    def last_T(self) -> float:
        """The planned end of the release [T]: end_T, or the cap rest.max_T of end_T 'auto'."""
        return self.rest.max_T if self.stops_at_rest else self.end_T

    # ---- derived geometry (one place, used by plan, render and post) ----
    @property
    def closed_box(self) -> bool:
        """A held collapse column that fills its tank: end wall, no gate."""
        g = self.geometry
        return self.gate.held and g.kind == "collapse" and abs(g.tank_length - g.column_length) <= 1e-9
    @property
    def height_scale(self) -> float:
        """h0 for T = t / sqrt(h0 / g): the column height (collapse) or the mass height (slide)."""
        g = self.geometry
        return g.column_height if g.kind == "collapse" else self.slide_mass_height

    @property
    def slide_top(self) -> float:
        import math
        g = self.geometry
        return g.slope_toe * math.tan(math.radians(g.slope_angle_deg))

    @property
    def slide_mass_height(self) -> float:
        import math
        g = self.geometry
        return g.column_length * math.tan(math.radians(g.slope_angle_deg))


def build_scene(data: dict) -> Scene:
    try:
        return Scene.model_validate(data)
    except ValidationError as exc:
        raise SceneError(format_validation_error(exc)) from None


def load_preset(name: str) -> dict:
    path = Path(__file__).with_name("presets") / f"{name}.yaml"
    if not path.exists():
        raise SceneError([f"preset: unknown scene {name!r}"])
    return coerce_numbers(yaml.safe_load(path.read_text()) or {})
