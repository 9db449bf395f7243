"""Closed-form physics used to plan runs and to check results (SI units)."""
import math

G = 9.81


def increasing_root(f, target: float, hi: float = 1.0) -> float:
    """The x >= 0 where the increasing function f reaches target, by bisection (hi doubled until
    it brackets the root)."""
    lo = 0.0
    while f(hi) < target:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


def sphere_volume(d: float) -> float:
    return math.pi * d**3 / 6.0


def shear_modulus(youngs: float, poisson: float) -> float:
    return youngs / (2.0 * (1.0 + poisson))


def rayleigh_time(d: float, density: float, youngs: float, poisson: float) -> float:
    """Rayleigh wave time of a sphere: the largest stable DEM step scale (SCENES.md, 4.2.7)."""
    g_mod = shear_modulus(youngs, poisson)
    return math.pi * (d / 2) * math.sqrt(density / g_mod) / (0.1631 * poisson + 0.8766)


def hertz_contact_time(d: float, density: float, youngs: float, poisson: float, v_impact: float) -> float:
    """Duration of a Hertz collision of two equal spheres at relative speed v_impact."""
    r_eff = d / 4.0
    y_eff = youngs / (2.0 * (1.0 - poisson**2))
    m_eff = density * sphere_volume(d) / 2.0
    return 2.87 * (m_eff**2 / (r_eff * y_eff**2 * max(v_impact, 1e-9))) ** 0.2


def hertz_impact_overlap(d: float, density: float, youngs: float, poisson: float, v_impact: float) -> float:
    """Largest overlap of a Hertz collision of two equal spheres (relative to nothing: metres)."""
    r_eff = d / 4.0
    y_eff = youngs / (2.0 * (1.0 - poisson**2))
    m_eff = density * sphere_volume(d) / 2.0
    return (15.0 * m_eff * v_impact**2 / (16.0 * y_eff * math.sqrt(r_eff))) ** 0.4


def time_unit(height: float) -> float:
    """sqrt(h / g): the time scale of a collapsing column of height h."""
    return math.sqrt(height / G)


def carman_kozeny_permeability(d: float, porosity: float) -> float:
    """Permeability [m2] of a bed of spheres of diameter d: d^2 eps^3 / (180 (1 - eps)^2)."""
    return d**2 * porosity**3 / (180.0 * (1.0 - porosity) ** 2)


def pore_water_relaxation_time(d: float, porosity: float, rho_f: float, mu_f: float) -> float:
    """rho_f k / (mu_f eps): how long the water in a packed bed's pores keeps its momentum against
    the bed's resistance. Slower changes move it as Darcy flow, faster ones only through its inertia."""
    return rho_f * carman_kozeny_permeability(d, porosity) / (mu_f * porosity)


def ergun_drag_rate(d: float, porosity: float, rho_p: float, mu_f: float) -> float:
    """150 (1 - eps)^2 / eps^3 x mu / (rho_p d^2) [1/s]: Ergun's viscous resistance of a packed bed
    (its pressure gradient per superficial velocity) over the grains' density times d^2. Times a
    CFD step it is the pore pressure coupling number of docs/physics.md: how far a pore pressure
    the grains build and feel one step later moves them within that step."""
    return 150.0 * (1.0 - porosity) ** 2 / porosity**3 * mu_f / (rho_p * d**2)


def darcy_drainage_speed(d: float, packing: float, rho_p: float, rho_f: float, mu_f: float) -> float:
    """k (1 - eps) (rho_p - rho_f) g / mu [m/s], k Carman-Kozeny's at eps = 1 - packing: the Darcy
    flux through a bed that its grains' buoyant weight drives, the speed at which a column drains
    (or draws in) its pore liquid as it contracts (or dilates)."""
    return carman_kozeny_permeability(d, 1.0 - packing) * packing * (rho_p - rho_f) * G / mu_f


def regime_numbers(d: float, rho_p: float, rho_f: float, mu_f: float, sin_theta: float = 1.0) -> dict:
    """Courrech du Pont et al. (2003) Stokes number St, density ratio r and Re = St / r."""
    st = math.sqrt(rho_p * (rho_p - rho_f) * G * sin_theta * d**3) / (18.0 * math.sqrt(2.0) * mu_f)
    r = math.sqrt(rho_p / rho_f)
    re = st / r
    if st > 10 and r > 4:
        regime = "free-fall"
    elif re > 2.5:
        regime = "inertial"
    else:
        regime = "viscous"
    return {"St": st, "r": r, "Re": re, "regime": regime}
