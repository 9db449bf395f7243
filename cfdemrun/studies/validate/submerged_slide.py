"""Validation case submerged_slide: the small slide submerged and dry, each until at rest."""
from __future__ import annotations

from pathlib import Path

from .checks import Check, _pyplot, _runs_to_rest, _runs_until_rest, _save


# Pilvar et al. 2019 (the thesis's laboratory, 45 degree slides of glass beads): their submerged
# slides moved for longer and stopped shorter than the same slides in air.
# A small slide that comes to rest within --full: base and height 3 cm, toe 0.1 m, 0.15 m of water.
SMALL_SLIDE = ["geometry.column_length=0.03", "geometry.slope_toe=0.1", "geometry.tank_length=0.35",
               "numerics.settle_time=0.12", "outputs.profiles_T=[2]", "outputs.velocity_T=[2]", "outputs.forces_T=[2]"]
SMALL_SUBMERGED_SLIDE = SMALL_SLIDE + ["fluid.water_depth=0.15", "fluid.tank_height=0.18"]
SUBMERGED_FRICTIONS = ["material.friction_wall=0.1", "material.friction_gate=0.4"]
PILVAR = "Pilvar et al. 2019: submerged slides run out shorter"


def submerged_slide(out: Path, quick: bool) -> list[Check]:
    """The small slide (base 3 cm, 2.2-2.4 k beads) dry and submerged, each until at rest: dry with
    its preset's frictions and with the submerged one's, the ratios of the final runouts against
    Pilvar et al.'s experiments, when each comes to rest, the slide's regime numbers."""
    runs, scenes, rest = _runs_until_rest(out, (("dry", "slide", SMALL_SLIDE),
                                                ("dry_wall_0.1", "slide", SMALL_SLIDE + SUBMERGED_FRICTIONS),
                                                ("submerged", "slide_submerged", SMALL_SUBMERGED_SLIDE)))
    wet, regime = runs["submerged"], runs["submerged"]["regime"]
    # on a floor of friction 0.1 the dry grains run on to the tank's end wall (a tank twice as
    # long does not stop them either): their runout, and so the ratio, is then a bound
    g = scenes["submerged"].geometry  # the three runs share it
    end_wall = (g.tank_length - g.column_length) / g.column_length
    at_wall = runs["dry_wall_0.1"]["final_runout"] >= end_wall - 0.1
    figure = "submerged_slide.png"
    # refdata granular_fluid_regime_numbers.csv, "submerged slide 45deg" (water at 20 C; the scene
    # has 1000 kg/m3 and 1e-3 Pa s): St 4.53, r 1.58, the inertial regime
    checks = [
        # each preset's frictions (wall 0.1 under water, 0.4 dry): 1.05 in cdt, the rolling resistance
        # before Dec 24 (a known failure then), 0.83 in epsd
        Check("submerged_slide", "final runout, submerged / dry (each its preset's frictions)",
              wet["final_runout"] / runs["dry"]["final_runout"], 1.0, 0.0, 1.0, "-", PILVAR, figure),
        Check("submerged_slide", "final runout, submerged / dry (both wall 0.1, gate 0.4"
              + ("; the dry one stopped by the end wall: at most this)" if at_wall else ")"),
              wet["final_runout"] / runs["dry_wall_0.1"]["final_runout"], 1.0, 0.0, 1.0, "-", PILVAR, figure),
        Check("submerged_slide", "time of rest, submerged", rest["submerged"], rest["dry"], rest["dry"],
              scenes["submerged"].rest.max_T, "T", "later than the dry slide's (Pilvar et al. 2019: longer runout time), "
              "before the cap", figure),
        Check("submerged_slide", "grains lost, submerged", wet["particles"]["initial"] - wet["particles"]["final"],
              0, 0, 0, "-", "every grain inserted stays (count)"),
        Check("submerged_slide", f"Stokes number St on the incline (regime: {regime['regime']})", regime["St"],
              4.52723, 0.98 * 4.52723, 1.02 * 4.52723, "-", "Courrech du Pont et al. 2003, as tabulated in refdata"),
    ]
    _submerged_slide_plot(out / figure, out, checks, rest, end_wall)
    return checks


def _submerged_slide_plot(path: Path, out: Path, checks: list[Check], rest: dict, end_wall: float) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.axhline(end_wall, color="k", lw=0.8, ls="--", label="the tank's end wall")
    _runs_to_rest(ax, out, {"dry": "dry, wall 0.4 (LIGGGHTS)", "dry_wall_0.1": "dry, wall 0.1 (LIGGGHTS)",
                            "submerged": "submerged, wall 0.1 (LIGGGHTS + cfdemSolverVOF)"}, rest)
    ax.set_xlabel("T = t / sqrt(h_g / g)")
    ax.set_ylabel("(l - l_g) / l_g")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"submerged slide: {checks[0].measured:.3g} x dry (wall 0.4), {checks[1].measured:.3g} x dry "
                 f"(wall 0.1); {sum(c.passed for c in checks)} of {len(checks)} PASS", fontsize=8)
    _save(plt, fig, path)
