"""Validation case fluidisation: water pushed up through a bed, against Ergun, the bed's weight and Wen-Yu."""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from cfdemrun import physics
from cfdemrun.families.bead import stages as bead
from cfdemrun.families.bead.scene import FluidisedBedScene

from .checks import Check, _pyplot, _save


# ---- fluidisation: water pushed up through a bed ----------------------------------------------------
# The references are written in Ergun's packed-bed law, which the solver's Gidaspow drag (Ergun below
# eps = 0.8) shares: that run checks the coupling (void fraction, exchange, pressure). Di Felice, the
# thesis's law and the coupled scenes' default, runs beside it for what it gives a dense bed.
FLUIDISATION_LAWS = ("Gidaspow", "DiFelice")
DENSE_DRAG = ("Di Felice's voidage function eps^-chi with the fluid's eps grad p gives a packed bed of eps "
              "0.47 about 0.8 of Ergun's drag (the 0.2 mm beads at Re 0.1)")
# The fluid's force on the beads against the pressure drop times the area: the exchange keeps
# momentum within this (the beads see the fluid of the last step: a few % while the bed moves)
MOMENTUM_BAND = 0.05
# The packed bed against the Darcy flow through its own void fraction field, which leaves out the wall
# shear and the water's inertia (under 1 %). Measured (Dec 22, 22 d column): 0.990-0.995 in the
# face form; 1.012-1.026 before its faces kept their own flux's inertia, which also put the bed at
# 0.97-0.98 of Ergun at its mean void fraction instead of 0.95 (docs/physics.md)
NETWORK_BAND = 0.02
# Issue 38's bands: a packed bed with Gidaspow at 0.97-1.03 of Ergun (Ergun at the bed's mean void
# fraction: the 22 d column's looser ring along the walls gave 0.97), a fluidised bed's pressure
# drop within 2 % of its weight, and no cell-to-cell mode in a still bed: every cell layer's mean
# eps U_z within 5 % of the inflow, in the bed and in the clear water under and over it
PACKED_BAND = 0.03
# On cells of 3.75 d the kernel smears the packed bed's ends over a cell each (the layer on the grid
# at eps 0.63, the top one at 0.45-0.48 against 0.43 in its core) and Ergun at the bed's mean void
# fraction overstates its resistance: the solver's drop is 0.989 of the Darcy flow through its own
# field, and that field with each layer made uniform gives 0.91 of Ergun at the mean (Dec 22). The
# face form's cells of 1.25 d resolve the ends (0.95 of Ergun) but open channels once fluidised
COARSE_ENDS = ("on cells of 3.75 d the kernel smears the bed's two ends over a cell each: 0.886 of Ergun at "
               "the mean void fraction, 0.989 of its own field's Darcy flow (Dec 22)")
FLUIDISED_BAND = 0.02
LAYER_BAND = 0.05


def ergun(u: float, eps: float, height: float, d: float, fluid) -> float:
    """Ergun's pressure drop [Pa] over a packed bed of spheres at superficial velocity u."""
    return height * (150 * fluid.mu * u * (1 - eps) ** 2 / (eps ** 3 * d ** 2)
                     + 1.75 * fluid.rho * u ** 2 * (1 - eps) / (eps ** 3 * d))


def wen_yu_umf(d: float, rho_p: float, fluid) -> float:
    """Minimum fluidisation velocity of Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7."""
    ar = d ** 3 * fluid.rho * (rho_p - fluid.rho) * physics.G / fluid.mu ** 2
    return (math.sqrt(33.7 ** 2 + 0.0408 * ar) - 33.7) * fluid.mu / (fluid.rho * d)


def fluidisation(out: Path, quick: bool) -> list[Check]:
    """A bed of 13,500 beads of 0.2 mm (5.2 mm high in a 4.5 x 4.5 mm column, on a grid, cells of
    0.75 mm), water pushed up through it in steps, once per drag law: the pressure drop across the
    bed against Ergun while it stays packed and against its buoyant weight once fluidised, the
    packed bed's flux layer by layer, and the minimum fluidisation velocity (where the packed bed's
    pressure drop, fitted through zero, reaches the weight) against Ergun and Wen-Yu."""
    checks, runs = [], {}
    for law in FLUIDISATION_LAWS:
        scene = FluidisedBedScene(drag_model=law)
        s = bead.run(scene, out / law, np=1, force=True, progress=False).summary
        found, runs[law] = _fluidisation_checks(scene, s, law)
        checks += found
    runs["Gidaspow"].to_csv(out / "fluidisation.csv", index=False)
    _fluidisation_plot(out / "fluidisation.png", runs, checks)
    return checks


def _fluidisation_checks(scene: FluidisedBedScene, s: dict, law: str) -> tuple[list[Check], pd.DataFrame]:
    steps = pd.DataFrame(s["steps"])
    weight, eps0, h0 = s["bed_buoyant_weight_Pa"], s["bed_void_fraction_settled"], s["bed_height_settled_m"]
    d, water = scene.diameter, scene.water
    packed = steps[steps["dp_Pa"] < 0.9 * weight]
    u_mf = weight * float((packed["u_m_s"] ** 2).sum() / (packed["u_m_s"] * packed["dp_Pa"]).sum()) \
        if len(packed) else math.nan
    # Ergun's u_mf for the settled bed: where its pressure drop reaches the weight
    u_ergun = physics.increasing_root(lambda u: ergun(u, eps0, h0, d, water), weight)
    u_wy = wen_yu_umf(d, scene.density, water)
    steps["ergun_Pa"] = [ergun(r.u_m_s, r.bed_void_fraction, r.bed_height_m, d, water) for r in steps.itertuples()]
    steps.attrs.update(weight=weight, u_mf=u_mf, u_ergun=u_ergun, u_wy=u_wy)
    known = DENSE_DRAG if law == "DiFelice" else ""
    known_packed = DENSE_DRAG if law == "DiFelice" else COARSE_ENDS
    figure = "fluidisation.png"
    checks = []
    for r in steps.itertuples():
        if r.u_m_s <= 0.7 * u_mf:
            checks.append(Check("fluidisation", f"packed-bed pressure drop at u = {r.u_m_s * 1e3:g} mm/s ({law})",
                                r.dp_Pa, r.ergun_Pa, (1 - PACKED_BAND) * r.ergun_Pa, (1 + PACKED_BAND) * r.ergun_Pa,
                                "Pa",
                                f"Ergun 1952 at the bed's eps = {r.bed_void_fraction:.3f}, height "
                                f"{r.bed_height_m * 1e3:.2f} mm", figure, known_failure=known_packed))
            for side, value in (("least", r.layer_flux_min), ("largest", r.layer_flux_max)):
                checks.append(Check("fluidisation", f"packed bed: the {side} layer mean of eps U_z / inflow at "
                                    f"u = {r.u_m_s * 1e3:g} mm/s ({law})", value, 1.0, 1 - LAYER_BAND,
                                    1 + LAYER_BAND, "-", "a still bed: every cell layer carries the inflow (the "
                                    "cell form's velocity held a cell-to-cell mode, 0.63-1.44)", figure))
            if law == "Gidaspow" and not math.isnan(r.darcy_dp_Pa):
                checks.append(Check("fluidisation", f"packed-bed pressure drop / its own void fraction field's "
                                    f"Darcy flow at u = {r.u_m_s * 1e3:g} mm/s ({law})", r.dp_Pa / r.darcy_dp_Pa,
                                    1.0, 1 - NETWORK_BAND, 1 + NETWORK_BAND, "-",
                                    "the face form, cell for cell: Gidaspow's resistance of each cell, the faces' "
                                    "averaged, solved as a network (families/bead/darcy.py)", figure))
        elif r.u_m_s >= 1.5 * u_mf:
            checks.append(Check("fluidisation", f"fluidised-bed pressure drop at u = {r.u_m_s * 1e3:g} mm/s ({law})",
                                r.dp_Pa, weight, (1 - FLUIDISED_BAND) * weight, (1 + FLUIDISED_BAND) * weight,
                                "Pa",
                                f"the bed's buoyant weight per area, {s['particles_first']} beads", figure))
        checks.append(Check("fluidisation", f"fluid force on the beads / pressure drop at u = {r.u_m_s * 1e3:g} mm/s "
                            f"({law})", r.fluid_force_Pa / r.dp_Pa, 1.0, 1 - MOMENTUM_BAND, 1 + MOMENTUM_BAND, "-",
                            "momentum: the force on the beads (less their buoyancy) equals the pressure drop "
                            "times the area", figure))
    checks.append(Check("fluidisation", f"minimum fluidisation velocity ({law})", u_mf, u_ergun,
                        0.8 * min(u_ergun, u_wy), 1.2 * max(u_ergun, u_wy), "m/s",
                        f"Ergun at the settled bed (eps = {eps0:.3f}): {u_ergun * 1e3:.3g} mm/s; Wen & Yu 1966: "
                        f"{u_wy * 1e3:.3g} mm/s; band +/- 20 %", figure, known_failure=known))
    return checks, steps


def _fluidisation_plot(path: Path, runs: dict[str, pd.DataFrame], checks: list[Check]) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ref = runs["Gidaspow"]
    a = ref.attrs
    for k, (law, steps) in enumerate(runs.items()):
        ax.plot(steps["u_m_s"] * 1e3, steps["dp_Pa"], "o-", color=f"C{k}", label=f"cfdemSolverVOF, {law} drag")
        ax.axvline(steps.attrs["u_mf"] * 1e3, color=f"C{k}", lw=0.8,
                   label=f"u_mf measured, {law}: {steps.attrs['u_mf'] * 1e3:.2f} mm/s")
    ax.plot(ref["u_m_s"] * 1e3, ref["ergun_Pa"], "s--", mfc="none", color="k", label="Ergun at the bed's void fraction")
    ax.axhspan((1 - FLUIDISED_BAND) * a["weight"], (1 + FLUIDISED_BAND) * a["weight"], color="C1", alpha=0.2,
               label=f"buoyant weight of the bed +/- {FLUIDISED_BAND:.0%}")
    ax.axvline(a["u_ergun"] * 1e3, color="k", lw=0.8, ls=":", label=f"u_mf Ergun {a['u_ergun'] * 1e3:.2f} mm/s")
    ax.axvline(a["u_wy"] * 1e3, color="C2", lw=0.8, ls=":", label=f"u_mf Wen-Yu {a['u_wy'] * 1e3:.2f} mm/s")
    ax.set_ylim(0, 2 * a["weight"])
    ax.set_xlabel("superficial velocity [mm/s]")
    ax.set_ylabel("pressure drop across the bed [Pa]")
    ax.legend(fontsize=6)
    passed, known = sum(c.passed for c in checks), sum(bool(c.known_failure) and not c.passed for c in checks)
    ax.set_title(f"fluidisation: {passed} of {len(checks)} checks PASS; {known} known failures (the packed bed "
                 f"against Ergun)", fontsize=9)
    _save(plt, fig, path)
