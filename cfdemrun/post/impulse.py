"""The impulse product method: the near-field wave of a granular slide entering still water in a
channel, from the slide's state at impact (Heller 2007; Heller & Hager 2010; the laws and their
range in shared/refdata/impulse_wave_laws.csv).

The inputs are the slide's centroid velocity, thickness, mass and width at impact, its impact angle
and the still-water depth. The laws were fitted to 2D channel tests inside a range of each
dimensionless input; a prediction outside it is still computed, and every input outside is named
beside it, because a user comparing a run with the laws must know when the laws are extrapolated.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from cfdemrun.physics import G

# The 2D laws' range (Heller 2007, 434 tests; VAW 254 Table 3-2), per dimensionless input.
RANGE = {"F": (0.86, 6.83), "S": (0.09, 1.64), "M": (0.11, 10.02), "P": (0.17, 8.13), "alpha_deg": (30.0, 90.0)}


@dataclass(frozen=True)
class ImpulseWave:
    """The dimensionless inputs, the impulse product parameter P and the laws' prediction."""
    F: float              # v_s / sqrt(g h): the slide Froude number
    S: float              # s / h: the relative slide thickness
    M: float              # m_s / (rho_w b h^2): the relative slide mass
    alpha_deg: float      # impact angle
    P: float              # F S^(1/2) M^(1/4) cos(6 alpha / 7)^(1/2)
    crest: float          # a_M / h, the largest crest above still water (4/9 P^(4/5))
    height: float         # H_M / h, crest to trough (5/9 P^(4/5))
    location: float       # x_M / h from the impact point (11/2 P^(1/2))
    period: float         # T_M sqrt(g / h) (9 P^(1/2))
    first_crest_volume: float  # V_c / (b h^2) (P^(6/5))
    wave_type: str        # 'Stokes-like', 'cnoidal or solitary' or 'bore'
    outside: list[str] = field(default_factory=list)  # each input outside the laws' range, with the range

    def as_dict(self) -> dict:
        return asdict(self)


def wave_type(F: float, S: float, M: float, alpha_deg: float) -> str:
    """Heller 2007's criterion on q = S^(1/3) M cos(6 alpha / 7) against F."""
    q = S ** (1 / 3) * M * math.cos(math.radians(6 * alpha_deg / 7))
    if q < 4 / 5 * F ** (-7 / 5):
        return "Stokes-like"
    return "cnoidal or solitary" if q <= 11 * F ** (-5 / 2) else "bore"


def near_field(P: float) -> dict:
    """The laws' near-field wave from the impulse product parameter P alone (relative to the depth h)."""
    return {"crest": 4 / 9 * P ** 0.8, "height": 5 / 9 * P ** 0.8, "location": 11 / 2 * P ** 0.5,
            "period": 9 * P ** 0.5, "first_crest_volume": P ** 1.2}


def impulse_wave(F: float, S: float, M: float, alpha_deg: float) -> ImpulseWave:
    """The laws evaluated on the dimensionless slide quantities at impact."""
    for name, value in (("F", F), ("S", S), ("M", M)):
        if not value > 0:
            raise ValueError(f"{name} = {value:g}: the impulse product needs a positive {name}")
    if not 0 < alpha_deg <= 90:
        raise ValueError(f"alpha_deg = {alpha_deg:g}: the impact angle must lie in (0, 90] degrees")
    P = F * S ** 0.5 * M ** 0.25 * math.cos(math.radians(6 * alpha_deg / 7)) ** 0.5
    values = {"F": F, "S": S, "M": M, "P": P, "alpha_deg": alpha_deg}
    outside = [f"{k} = {v:.3g} outside {lo:g}-{hi:g}" for k, v in values.items()
               for lo, hi in [RANGE[k]] if not lo <= v <= hi]
    return ImpulseWave(F=F, S=S, M=M, alpha_deg=alpha_deg, P=P, **near_field(P),
                       wave_type=wave_type(F, S, M, alpha_deg), outside=outside)


def slide_impulse_wave(velocity: float, thickness: float, mass: float, width: float, alpha_deg: float,
                       depth: float, water_density: float = 1000.0) -> ImpulseWave:
    """The laws on a slide's dimensional state at impact: centroid velocity v_s [m/s], thickness s [m],
    mass m_s [kg] over the channel width b [m], impact angle, still-water depth h [m]."""
    if not depth > 0 or not width > 0:
        raise ValueError(f"depth = {depth:g} m, width = {width:g} m: both must be positive")
    return impulse_wave(F=velocity / math.sqrt(G * depth), S=thickness / depth,
                        M=mass / (water_density * width * depth ** 2), alpha_deg=alpha_deg)


def wave_train_energy(t, eta, speed: float, water_density: float, width: float) -> float:
    """The energy [J] of the waves that pass a gauge over the times t [s] of its record eta [m] above
    still water: rho g b c times the integral of eta^2 over time, the long-wave flux with its kinetic
    and potential parts equal, c the waves' speed [m/s] and b the channel's width [m]. On a solitary
    wave at its own speed this is its whole energy to first order in a / h, 8 / (3 sqrt 3) rho g b
    h^(3/2) a^(3/2) (tests/test_impulse.py)."""
    import numpy as np

    t, eta = np.asarray(t, float), np.asarray(eta, float)
    return float(water_density * G * width * speed * np.trapezoid(eta ** 2, t))


def crest_decay(P: float, X: float) -> float:
    """a(x) / h at X = x / h from the impact, 10 <= X <= 59: (3/5) (P X^(-1/3))^(4/5) (Heller 2007 Eq. 5.20;
    the refdata file calls it the weaker reference, one quoting source placing the exponent otherwise)."""
    return 3 / 5 * (P * X ** (-1 / 3)) ** 0.8
