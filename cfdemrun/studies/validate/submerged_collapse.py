"""Validation case submerged_collapse: the small column submerged and dry, each until at rest."""
from __future__ import annotations

from pathlib import Path

from cfdemrun.post.reference import LUBE_RUNOUT_COEFF

from .checks import (RUNOUT_LAMBDA, SMALL_COLUMN, SMALL_SUBMERGED, Check, _pyplot, _runs_to_rest, _runs_until_rest,
                     _save)


# Bougouin & Lacaze 2018: in the free-fall and inertial regimes an immersed column runs out as far as a
# dry one, lambda 2.7 +/- 0.3 for both: their ratio within 0.3 / 2.7 for each, sqrt(2) x 0.11.
SUBMERGED_TO_DRY_RUNOUT = (1 - 0.157, 1 + 0.157)
# Each preset's frictions: wall 0.1 under water (the thesis's fit: water lowers it), 0.4 dry. In cdt,
# the rolling resistance before Dec 24, the submerged front crept on along that floor to 1.34 times the
# dry runout (a known failure then); in epsd 1.09 (seed 5731), 0.96 +- 0.12 over three seeds (bench dem_step).


def submerged_collapse(out: Path, quick: bool) -> list[Check]:
    """The small column (3 x 1.5 cm, 2.4 k beads) dry and submerged (each preset's frictions), each
    until at rest: the submerged runout against the published law and the dry one, and when each
    comes to rest."""
    profiles = ["outputs.profiles_T=[0,2,4]"]
    runs, scenes, rest = _runs_until_rest(out, (("dry", "collapse", SMALL_COLUMN + profiles),
                                                ("submerged", "collapse_submerged", SMALL_SUBMERGED + profiles)))
    dry, wet = runs["dry"], runs["submerged"]
    a = wet["aspect_ratio"]
    lo, hi = RUNOUT_LAMBDA
    figure = "submerged_collapse.png"
    regime = wet["regime"]
    checks = [
        Check("submerged_collapse", f"final runout, submerged ({regime['regime']} regime, St {regime['St']:.2g})",
              wet["final_runout"], LUBE_RUNOUT_COEFF * a, lo * a, hi * a, "-",
              "lambda a as dry: Bougouin & Lacaze 2018 find the dry law in the free-fall and inertial regimes",
              figure),
        Check("submerged_collapse", "final runout, submerged / dry (each its preset's frictions)",
              wet["final_runout"] / dry["final_runout"], 1.0, *SUBMERGED_TO_DRY_RUNOUT, "-",
              "Bougouin & Lacaze 2018: lambda 2.7 +/- 0.3, dry and inertial alike", figure),
        Check("submerged_collapse", "time of rest, submerged", rest["submerged"], rest["dry"], rest["dry"],
              scenes["submerged"].rest.max_T, "T", "later than the dry column's (the thesis: decelerating from T ~ 8 against "
              "3 dry), before the cap", figure),
    ]
    _submerged_plot(out / figure, out, checks, a, rest)
    return checks


def _submerged_plot(path: Path, out: Path, checks: list[Check], a: float, rest: dict) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    _runs_to_rest(ax, out, {"dry": "dry (LIGGGHTS)", "submerged": "submerged (LIGGGHTS + cfdemSolverVOF)"}, rest)
    ax.axhspan(RUNOUT_LAMBDA[0] * a, RUNOUT_LAMBDA[1] * a, color="C1", alpha=0.15,
               label=f"published final runout, lambda a, a = {a:.2f}")
    ax.set_xlabel("T = t / sqrt(h0 / g)")
    ax.set_ylabel("(L - l0) / l0")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"submerged collapse: runout {checks[0].measured:.3g}, {checks[1].measured:.3g} x dry, at rest from "
                 f"T = {rest['submerged']:.3g}; {sum(c.passed for c in checks)} of {len(checks)} PASS", fontsize=8)
    _save(plt, fig, path)
