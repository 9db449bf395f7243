"""Validation case loose_dense: a loose and a dense column in a viscous liquid, and the same pair dry,
against Rondon, Pouliquen & Aussillous (2011): under the liquid the loose column flows ahead on a
positive pore pressure, the dense one lags on a negative one, and the packing matters more than dry."""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from .checks import NO_PICTURES, SMALL_COLUMN, SMALL_SUBMERGED, Check, _pyplot, _save

CASE = "loose_dense"
# The small column at the two ends of what its preparation reaches (docs/physics.md, the packing:
# 0.570-0.652 by the settling friction): Rondon's columns were 0.55 and 0.60; the contrast fits, the
# loose end does not.
PACKINGS = {"loose": 0.58, "dense": 0.63}
# 20 mPa s: Stokes number 0.5 with these 0.8 mm beads, the viscous regime of Rondon's experiments
# (Courrech du Pont et al. 2003's diagram). A CFD step of 5e-5 s (pore pressure coupling number 0.04):
# the plan's 'auto' 1e-4 s sits at 0.07, where the runout already depends on the step.
VISCOUS = ["fluid.water_viscosity=0.02", "fluid.coupling_interval=5"]
# Not at rest by then in the liquid (its columns creep on for tens of T; docs/physics.md), at rest dry.
END_T = 20.0
DRY_TANK = ["geometry.tank_length=0.15"]  # 5 l0: room for the dry runout (about 1.55)
EARLY_T = (2.0, 4.0)
PORE_WINDOW_T = (0.0, 3.0)  # the first part of the collapse, where Rondon read the sign
RONDON = "Rondon et al. 2011 (refdata impulse_wave_laboratory_statements.csv): the loose column runs about twice as far"
# Measured (docs/physics.md): the loose column's floor reads -33 Pa over T = 0-1 and about zero after: 0.58
# is near the critical state, not the contracting loose state of Rondon's 0.55, out of this preparation's reach.
NOT_LOOSE_ENOUGH = ("the loosest packing the settling reaches with these beads is 0.57-0.58, near the critical "
                    "state; Rondon's loose columns (0.55) contract, this one does not (docs/physics.md, the packing)")


def loose_dense(out: Path, quick: bool) -> list[Check]:
    runs = {}
    for kind, packing in PACKINGS.items():
        packed = [f"numerics.packing={packing}", "numerics.settle_friction=null"]
        for wet in (True, False):
            name = f"{kind}_{'viscous' if wet else 'dry'}"
            sets = NO_PICTURES + packed + (SMALL_SUBMERGED + VISCOUS + [f"end_T={END_T}"] if wet
                                           else SMALL_COLUMN + DRY_TANK)
            preset = "collapse_submerged" if wet else "collapse"
            scene = build_scene(apply_sets(load_preset(preset), sets + ["outputs.velocity_T=[]", "outputs.forces_T=[]"]))
            runs[name] = granular.run(scene, out / name, np=2, force=True, progress=False).summary
    runout = {name: pd.read_csv(out / name / "runout.csv") for name in runs}
    pore = {kind: _floor_excess(out / f"{kind}_viscous") for kind in PACKINGS}
    wet_ratio = runs["loose_viscous"]["final_runout"] / runs["dense_viscous"]["final_runout"]
    dry_ratio = runs["loose_dry"]["final_runout"] / runs["dense_dry"]["final_runout"]
    st = runs["loose_viscous"]["regime"]["St"]
    figure = "loose_dense.png"
    checks = [Check(CASE, f"runout at T = {END_T:g}, loose / dense, 20 mPa s (St {st:.2g})", wet_ratio, 2.0, 1.5,
                    math.inf, "-", RONDON, figure)]
    checks += [Check(CASE, f"runout at T = {T:g}, loose / dense, 20 mPa s (the loose column ahead early)",
                     _at(runout["loose_viscous"], T) / _at(runout["dense_viscous"], T), 2.0, 1.0, math.inf, "-",
                     RONDON + ", fast from the start", figure) for T in EARLY_T]
    lo, hi = PORE_WINDOW_T
    checks += [
        Check(CASE, f"excess pore pressure on the floor under the loose column, mean over T = {lo:g}-{hi:g} (Pa)",
              pore["loose"], 0.0, 0.0, math.inf, "Pa", "Rondon et al. 2011: positive under a loose column", figure,
              known_failure=NOT_LOOSE_ENOUGH),
        Check(CASE, f"excess pore pressure on the floor under the dense column, mean over T = {lo:g}-{hi:g} (Pa)",
              pore["dense"], 0.0, -math.inf, 0.0, "Pa", "Rondon et al. 2011: negative under a dense column", figure),
        Check(CASE, f"|loose / dense - 1| at T = {END_T:g} in the liquid less that of the final runouts dry",
              abs(wet_ratio - 1) - abs(dry_ratio - 1), 0.0, 0.0, math.inf, "-",
              "Rondon et al. 2011: the packing controls the deposit under a liquid, the aspect ratio dry", figure),
    ]
    _plot(out / figure, runout, {kind: _floor_table(out / f"{kind}_viscous") for kind in PACKINGS}, runs, checks)
    return checks


def _at(runout: pd.DataFrame, T: float) -> float:
    return float(runout.iloc[(runout["T"] - T).abs().argmin()]["runout"])


def _floor_table(run: Path) -> pd.DataFrame:
    """T and the mean excess pore pressure of the floor probes [Pa]."""
    table = pd.read_csv(run / "pore_pressure.csv")
    floor = [c for c in table.columns if c.startswith("floor_")]
    return pd.DataFrame({"T": table["T"], "floor_Pa": table[floor].mean(axis=1)})


def _floor_excess(run: Path) -> float:
    table = _floor_table(run)
    lo, hi = PORE_WINDOW_T
    return float(table["floor_Pa"][(table["T"] >= lo) & (table["T"] <= hi)].mean())


def _plot(path: Path, runout: dict, pore: dict, runs: dict, checks: list[Check]) -> None:
    plt = _pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6))
    for k, kind in enumerate(PACKINGS):
        for wet, style in ((True, "-"), (False, ":")):
            name = f"{kind}_{'viscous' if wet else 'dry'}"
            r = runout[name]
            left.plot(r["T"], r["runout"], style, color=f"C{k}",
                      label=f"{kind} ({runs[name]['initial_packing_fraction']:.3f}), {'20 mPa s' if wet else 'dry'}")
        table = pore[kind].assign(smooth=lambda t: t["floor_Pa"].rolling(25, center=True, min_periods=1).mean())
        right.plot(table["T"], table["smooth"], color=f"C{k}", label=f"{kind}, floor under the column")
    right.axhline(0, color="k", lw=0.6)
    right.axvspan(*PORE_WINDOW_T, color="0.9", label="the window of the sign checks")
    left.set_xlabel("T = t / sqrt(h0 / g)")
    left.set_ylabel("(L - l0) / l0")
    left.legend(fontsize=7)
    right.set_xlabel("T")
    right.set_ylabel("excess pore pressure [Pa]")
    right.legend(fontsize=7)
    fig.suptitle(f"loose and dense columns, 20 mPa s and dry: {sum(c.passed for c in checks)} of {len(checks)} PASS",
                 fontsize=9)
    _save(plt, fig, path)
