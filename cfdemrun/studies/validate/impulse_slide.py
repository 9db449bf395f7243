"""Granular slides into still water against the impulse product laws of Heller 2007 and Heller & Hager
2010 (--full only): the largest crest and wave height at each slide inside the laws' range, the span of P,
where the largest crest stands and the wave's type, on the six small slides of studies/bench/impulse_slides.py
on cells of 1.25 mm (with its other eight runs, about 40 min on 2 cores). The other runs (the preset's
2.5 mm cells, 2 mm beads, no surface tension) are reported in docs/physics.md, not checked here."""
from __future__ import annotations

from pathlib import Path

from cfdemrun.post.reference import SOLITARY_LIMIT

from ..bench.impulse_slides import BAND, bench_impulse_slides, main_points
from .checks import Check

CASE = "impulse_slide"
FIGURE = "impulse_slides.png"
LAW = "Heller & Hager 2010 (Heller 2007 Eqs. 5.3-5.5), band ours: the fit's own scatter could not be read"
MIN_P_SPAN = 3.0       # the issue's: the points span P by at least a factor of 3
LOCATION_BAND = 0.5    # ours: the gauges stand 1-2.5 depths apart, and a crest that decays slowly has its largest
# value anywhere within such a step
# The wave type as a gauge sees it (our reading of Heller's three kinds): a crest at McCowan's limit or above is a
# bore; below it, a crest that holds at least two thirds of the wave's height is cnoidal or solitary, one that
# holds less Stokes-like (a Stokes wave stands about as far above still water as below)
CNOIDAL_CREST_SHARE = 2 / 3


def measured_wave_type(crest_over_h: float, crest_share_of_height: float) -> str:
    if crest_over_h >= SOLITARY_LIMIT:
        return "bore"
    return "cnoidal or solitary" if crest_share_of_height >= CNOIDAL_CREST_SHARE else "Stokes-like"


def _label(r) -> str:
    """'h 25 mm, mass 2 cm, toe 7 cm (P 0.46)'."""
    return (f"h {1e3 * r['fluid.water_depth']:.0f} mm, mass {1e2 * r['geometry.column_length']:.0f} cm, "
            f"toe {1e2 * r['geometry.slope_toe']:.3g} cm (P {r['P']:.2f})")


def impulse_slide(out: Path, quick: bool) -> list[Check]:
    table, info = bench_impulse_slides(out)
    done = table[(table["state"] == "done") & main_points(table)]
    checks = [Check(CASE, "P of the slides in the laws' range, largest / smallest", info["P_span"] or 0.0, MIN_P_SPAN,
                    MIN_P_SPAN, float("inf"), "-", "the issue's span (a factor of 3 at least)", FIGURE)]
    for _, r in done.iterrows():
        where = _label(r)
        checks += [
            Check(CASE, f"a_M/h, {where}", r["crest_over_h"], r["law_crest"], (1 - BAND) * r["law_crest"],
                  (1 + BAND) * r["law_crest"], "-", LAW, FIGURE),
            Check(CASE, f"H_M/h, {where}", r["height_over_h"], r["law_height"], (1 - BAND) * r["law_height"],
                  (1 + BAND) * r["law_height"], "-", LAW, FIGURE),
            Check(CASE, f"x_M/h, {where}", r["crest_at_x_over_h"], r["law_location"],
                  (1 - LOCATION_BAND) * r["law_location"], (1 + LOCATION_BAND) * r["law_location"], "-",
                  "Heller 2007 Eq. 5.4: x_M/h = 5.5 P^(1/2) from the impact; band ours (the gauges' spacing)", FIGURE),
            Check(CASE, f"wave type as the criterion's (1 if so), {where}",
                  float(measured_wave_type(r["crest_over_h"], r["crest_share_of_height"]) == r["law_wave_type"]),
                  1.0, 1.0, 1.0, "-", f"Heller 2007 Eqs. 5.25-5.27: {r['law_wave_type']}", FIGURE),
        ]
    checks.append(Check(CASE, "water volume, largest relative change", info["water_volume_max_departure"], 0.0, 0.0,
                        1e-9, "-", "conservation"))
    checks.append(Check(CASE, "every grain kept (1 if so)", float(info["grains_kept"]), 1.0, 1.0, 1.0, "-",
                        "conservation"))
    return checks
