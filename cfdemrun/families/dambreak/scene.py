"""The dam-break Scene (SCENES.md scene 3): Lobovsky et al. (2014), H = 300 mm, VOF only.

Every field is SI and has a range, so a bad value is refused with one line naming the
dotted field and the range (same formatting as cfdemrun.scenefile). Cross-field checks
(column inside the tank, probes inside the tank) live in dambreak.plan.check_scene.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, ValidationError

from cfdemrun.errors import SceneError
from cfdemrun.scenefile import Strict, format_validation_error, name_field


class Tank(Strict):
    """Lobovsky's tank; x along the tank from the upstream wall, z up, y across."""

    length: float = Field(1.61, gt=0, le=20, description="[m] downstream wall at x = length")
    height: float = Field(0.6, gt=0, le=20, description="[m]")
    width: float = Field(0.15, gt=0, le=5, description="[m] used by the 3D option only")
    column_length: float = Field(0.6, gt=0, le=20, description="[m] water column against x = 0")
    column_height: float = Field(0.3, gt=0, le=20, description="H [m]: the height scale of p* and T")
    dims: Literal["2d", "3d"] = "2d"
    top: Literal["open", "closed"] = Field(
        "closed", description="closed: a lid at tank.height (the wall run-up reaches 2H > 0.6 m at T ~ 3.5, "
                              "an open top lets ~1 % of the water out); open: an atmosphere patch")


class Fluids(Strict):
    water_density: float = Field(997.0, gt=0, le=1e5, description="[kg/m3]")
    water_nu: float = Field(8.9e-7, gt=0, le=1, description="kinematic viscosity [m2/s]")
    air_density: float = Field(1.0, gt=0, le=1e5, description="[kg/m3]")
    air_nu: float = Field(1.48e-5, gt=0, le=1, description="[m2/s]")
    surface_tension: float = Field(0.072, ge=0, le=10, description="[N/m]")


class Mesh(Strict):
    cell: float = Field(0.01, ge=0.001, le=0.05, description="uniform cell size [m] (mesh study 0.015/0.01/0.005)")


class Numerics(Strict):
    """interFoam's time-step control and PIMPLE/MULES settings (Courant numbers measured, not guessed)."""

    max_courant: float = Field(
        0.2, gt=0, le=1,
        description="maxCo (explicit MULES needs <= 1). The sensor-1 impact peak depends on it: at 10 mm, "
                    "p* 1.49 / 2.06 / 2.29 for 0.5 / 0.2 / 0.1; 0.2 at 5 mm gives 2.66, inside Lobovsky's band")
    max_alpha_courant: float = Field(0.2, gt=0, le=1, description="maxAlphaCo, interface Courant number")
    n_correctors: int = Field(
        2, ge=1, le=10,
        description="PISO pressure correctors; 2 and 3 give the same sensor peaks at 5 mm (S1 2.68 / 2.66)")
    n_alpha_subcycles: int = Field(1, ge=1, le=10)
    n_alpha_corrections: int = Field(
        2, ge=1, le=5,
        description="MULES corrections of alpha per step (nAlphaCorr); 1 lowers the 5 mm sensor-1 peak to 2.49, "
                    "out of Lobovsky's band")
    pressure_tolerance: float = Field(
        1e-6, gt=0, le=1e-3,
        description="absolute residual of the last p_rgh solve of each step (p_rghFinal): 1e-6 and 1e-7 give the "
                    "same peaks at 5 mm (S1-S4 within 0.02), 1e-6 in 23 % less time")
    c_alpha: float = Field(1.0, ge=0, le=4, description="interface compression coefficient")
    momentum_predictor: bool = False
    pressure_solver: Literal["GAMG", "PCG"] = Field(
        "GAMG", description="p_rgh solver, to the same tolerances: GAMG (multigrid) or PCG with DIC")


class Sensors(Strict):
    """Lobovsky's instruments (lobovsky2014_setup.csv)."""

    pressure_heights: list[float] = Field(
        default_factory=lambda: [0.003, 0.015, 0.03, 0.08], min_length=1, max_length=16,
        description="heights of the pressure sensors on the downstream wall [m]")
    wave_probe_x: list[float] = Field(
        default_factory=lambda: [0.3, 0.865, 1.114, 1.3625], min_length=1, max_length=16,
        description="x of the water-level probes [m]")


class Outputs(Strict):
    """Times are dimensionless, T = t sqrt(g / H)."""

    profiles_T: list[float] = Field(default_factory=lambda: [0.0, 0.91, 2.13, 3.27, 4.93, 5.85], max_length=20)
    sample_every_T: float = Field(0.02, gt=0, le=1, description="water level / floor sampling interval")
    write_every_T: float = Field(1.0, gt=0, le=100, description="full field writes (restart, ParaView)")
    rmse_window_T: tuple[float, float] = Field((0.0, 7.0), description="T window of the RMSE against measurement")
    plots: bool = True


class DamBreakScene(Strict):
    name: str = name_field("dambreak")
    tank: Tank = Tank()
    fluids: Fluids = Fluids()
    mesh: Mesh = Mesh()
    numerics: Numerics = Numerics()
    sensors: Sensors = Sensors()
    outputs: Outputs = Outputs()
    end_T: float = Field(7.0, gt=0, le=100, description="end time in units of sqrt(H / g)")


def build_scene(data: dict) -> DamBreakScene:
    """Validate a mapping into a DamBreakScene; every problem at once, one line each."""
    try:
        return DamBreakScene.model_validate(data)
    except ValidationError as exc:
        raise SceneError(format_validation_error(exc)) from None
