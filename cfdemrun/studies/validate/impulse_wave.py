"""A dry column collapsing into water: the impulse wave against shallow-water theory, the runout
against the same column dry, the water and the grains kept. --quick: a small column (2 x 4 cm,
~700 beads of 2 mm, 1.5 cm of water); --full: the preset over four water depths, with lighter
grains and two more seeds, and the column dry (studies/bench/waves.py, 40 min on 2 cores)."""
from __future__ import annotations

from pathlib import Path

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from ..bench.waves import DEPTHS, LIGHT, bench_waves
from .checks import NO_PICTURES, Check

CASE = "impulse_wave"
# The small column into water of the quick case (tests/test_into_water.py runs it too): 2 x 4 cm of 2 mm
# beads (~700), water 1.5 cm deep from the gate, gauges 5 and 9 cm beyond the column's dry runout, 101 x 24
# cells: of 2.5 mm to 0.21 m, growing to 6.6 mm beyond (the far cells at 3 cells, where the preset's 4
# find no room); the void fraction filter within 0.2 T of this short column (the default, two pore-water
# times of 2 mm beads, is 0.0198 s).
SMALL_INTO_WATER = [
    "geometry.column_length=0.02", "geometry.column_height=0.04", "geometry.tank_length=0.3",
    "fluid.water_x=[0.02,0.3]", "fluid.water_depth=0.015", "fluid.tank_height=0.06", "fluid.far_cell=0.0075",
    "fluid.gauges_x=[0.12,0.18]", "fluid.void_fraction_relaxation_time=0.012", "numerics.settle_time=0.12",
    "end_T=10", "outputs.profiles_T=[0,2]", "outputs.velocity_T=[2]",
]
SPEED_BAND = 0.15       # the wave's arrival speed against sqrt(g (h0 + A)), over the gauges' 6 cm
VOLUME_TOLERANCE = 1e-9
# A granular front is a porous wedge, not a wall across the depth: its wave stays below the piston's bore.
PISTON = "vertical piston in shallow water (Stoker 1957): the bore's A/h0 at the same Fr_f, an upper bound"
DENSITY_BAND = 0.10     # ours: Robbe-Saule et al. 2021 found the density's effect negligible (their scatter unread)
MIN_LINEAR_R2 = 0.95    # A/h0 against Fr_f over the 4 depths: Robbe-Saule et al. 2021 found it linear
# Measured (`cfdemrun bench waves`, Dec 2026): 1500 kg/m3 grains make A/h0 0.60 against 0.72 at 2.5 cm of water
# (-17 %; three insertion seeds scatter it by 0.6 %), their front slower in the water (Fr_f 0.68 against
# 0.94-1.02): buoyancy and drag brake the lighter front. The papers' columns stand about four times taller,
# the grains entering faster; whether the effect goes at their scale is not yet measured.
DENSITY_EFFECT = ("lighter grains' front is braked in the water (Fr_f 0.68 against 0.98): A/h0 -17 % on this "
                  "10 cm column; the papers' columns are ~4x taller (docs/physics.md)")


def impulse_wave(out: Path, quick: bool) -> list[Check]:
    return _quick(out) if quick else _full(out)


def _quick(out: Path) -> list[Check]:
    scene = build_scene(apply_sets(load_preset("collapse_into_water"), NO_PICTURES + SMALL_INTO_WATER))
    s = granular.run(scene, out / "small", np=2, force=True, progress=False).summary
    w = s["waves"]
    return [
        Check(CASE, "wave arrival speed, small column (m/s)", w["arrival_speed_m_s"], w["crest_speed_shallow_water_m_s"],
              (1 - SPEED_BAND) * w["crest_speed_shallow_water_m_s"], (1 + SPEED_BAND) * w["crest_speed_shallow_water_m_s"],
              "m/s", "sqrt(g (h0 + A)), the speed of a solitary wave or bore of height A"),
        Check(CASE, f"A/h0 at Fr_f = {w['froude_front']:.2f}, small column", w["A_over_h0"],
              w["A_over_h0_piston_bore"], 0.0, w["A_over_h0_piston_bore"], "-", PISTON),
        Check(CASE, "water volume, largest relative change", s["fluid"]["water_volume"]["max_relative_departure"],
              0.0, 0.0, VOLUME_TOLERANCE, "-", "conservation"),
        Check(CASE, "grains lost", s["particles"]["initial"] - s["particles"]["final"], 0, 0, 0, "-", "conservation"),
    ]


def _full(out: Path) -> list[Check]:
    table, info = bench_waves(out, 2)
    wet = table[~table["dry"]]
    figure = "waves_law.png"
    checks = [Check(CASE, "A/h0 increases with Fr_f (4 depths, 1 if it does)",
                    float(info["A_over_h0_increases_with_froude"]), 1.0, 1.0, 1.0, "-",
                    "Robbe-Saule et al. 2021, Sarlin et al. 2021: A/h0 grows with Fr_f", figure)]
    for _, r in wet[wet["material.density"] != LIGHT].iterrows():
        checks.append(Check(CASE, f"A/h0, h0 = {1e3 * r['fluid.water_depth']:.0f} mm (Fr_f {r['froude_front']:.2f})",
                            r["A_over_h0"], r["A_over_h0_piston_bore"], 0.0, r["A_over_h0_piston_bore"], "-",
                            PISTON, figure))
    fit = info["linear_fit"]
    checks.append(Check(CASE, f"A/h0 linear in Fr_f: R^2 of the fit ({fit['slope']:.2f} Fr_f {fit['intercept']:+.2f})",
                        fit["r2"], 1.0, MIN_LINEAR_R2, 1.0, "-", "Robbe-Saule et al. 2021: A/h0 linear in Fr_f", figure))
    checks.append(Check(CASE, f"A/h0, grains {LIGHT:.0f} / 2500 kg/m3 - 1 (h0 = {1e3 * DEPTHS[1]:.0f} mm)",
                        info["density_change_of_A_over_h0"], 0.0, -DENSITY_BAND, DENSITY_BAND, "-",
                        "Robbe-Saule et al. 2021: the grains' density barely changes A", figure,
                        known_failure=DENSITY_EFFECT))
    checks.append(Check(CASE, "largest runout into water / dry runout", max(info["wet_runouts"]) / info["dry_runout"],
                        1.0, 0.0, 1.0 - 1e-9, "-", "runout shorter in water than dry (Viroulet et al. 2014)", figure))
    checks.append(Check(CASE, "water volume, largest relative change", info["water_volume_max_departure"], 0.0, 0.0,
                        VOLUME_TOLERANCE, "-", "conservation"))
    checks.append(Check(CASE, "every grain kept (1 if so)", float(info["grains_kept"]), 1.0, 1.0, 1.0, "-",
                        "conservation"))
    return checks
