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
# Rondon's grains were glass spheres, which roll freely: the presets' rolling resistance of 0.45 is the
# thesis's dry calibration of its beads' deposit angle, and with it the critical state lies below the
# loosest packing a settling reaches (until Dec 25 that column, 0.56 in its interior, dilated as it
# failed, read -7 Pa on the floor and ran out 1.37 times as far as dense). Free-rolling grains of the
# same sliding friction (0.4) have theirs between the two packings below. Small column at 20 mPa s, seed
# 5731, to T = 3, loose / dense (docs/physics.md): rolling resistance 0: floor +1.9 / -29 Pa over T = 0-3,
# runout 1.91 times; 0.02: -3.7 / -30 Pa, 1.85; 0.05: -5.9 / -27 Pa, 1.41.
GRAINS = {"material.rolling_friction": 0.0}
# The two preparations (docs/physics.md, the packing): loose settled rough (sliding friction 1 and the
# presets' rolling resistance 0.45, then relaxed free-rolling: 0.536-0.539 in bulk, 0.580-0.582 in the
# interior on the case's 2 ranks) and dense settled at sliding friction 0.1 (0.601-0.606 in bulk,
# 0.627-0.629); Rondon's were 0.55 and 0.60, each the column's mass over its volume, as the bulk is.
PACKINGS = {"loose": {"numerics.settle_friction": 1.0, "numerics.settle_rolling_friction": 0.45},
            "dense": {"numerics.settle_friction": 0.1}}
# 20 mPa s: Stokes number 0.27 with these 0.8 mm beads, the viscous regime of Rondon's experiments
# (Courrech du Pont et al. 2003's diagram). A CFD step of 5e-5 s for both columns (pore pressure coupling
# number 0.03 dense, 0.015 loose): one discretisation for the pair. 'auto' would give each its own, 4 and 7
# DEM steps; before it, the plan's 1e-4 s sat at 0.06, where the runout already depends on the step.
VISCOUS = ["fluid.water_viscosity=0.02", "fluid.coupling_interval=5"]
# Not at rest by then in the liquid (its columns creep on for tens of T; docs/physics.md), nor dry: free-rolling
# grains roll on along the floor (the dry pair was still moving at T = 50), so both pairs are compared at T = 20
END_T = 20.0
DRY_TANK = ["geometry.tank_length=0.15"]  # 5 l0: room for the dry runout (1.8-2.3 at T = 20)
EARLY_T = (2.0, 4.0)
# The insertion seeds (the preset's first). Free-rolling (Dec 25), at T = 20 the loose / dense ratio was 1.36, 1.40,
# 1.37, 1.47 and 1.33 (sd 0.05); on the presets' rolling beads 1.62, 1.45, 1.49, 1.32 and 1.40
# (loose 0.58).
SEEDS = (5731, 1234, 4242, 98765, 777)
PORE_WINDOW_T = (0.0, 3.0)  # the first part of the collapse, where Rondon read the sign
PLOT_SMOOTHING_T = 0.5      # the figure's running mean: the contacts' jitter is +-20 Pa step to step
# Measured (Dec 25, docs/physics.md): the loose column leads by 1.7 from T = 2 to 8, while its floor is positive
# and the dense one's negative; once the loose column's excess pressure has drained (T = 8) both spread alike, at
# 0.014-0.016 l0 per T, and the ratio falls to 1.38 by T = 20, neither at rest. A floor of friction 0.4 instead
# of 0.1 gave 1.28 (two seeds). Run on to T = 100 (seed 5731) the ratio fell to 1.21 at T = 50 and 1.03 at 100,
# both fronts still creeping (0.1-0.3 d per T): the packing sets how fast, not where the deposit ends.
BOTH_CREEP = ("free-rolling, the loose column leads by 1.7 while the pore pressures differ (to T = 8); then both "
              "spread alike and the ratio falls, neither at rest: 1.03 at T = 100 (one seed; docs/physics.md, "
              "Rondon's grains)")
RONDON = "Rondon et al. 2011 (refdata impulse_wave_laboratory_statements.csv): the loose column runs about twice as far"


def loose_dense(out: Path, quick: bool) -> list[Check]:
    """Each packing in the liquid and dry, at every seed; the checks on the means over the seeds."""
    runs = {}
    for kind, preparation in PACKINGS.items():
        packed = [f"{key}={value}" for key, value in (GRAINS | preparation).items()]
        for wet in (True, False):
            for seed in SEEDS:
                name = _name(kind, wet, seed)
                sets = NO_PICTURES + packed + [f"numerics.seed={seed}"]
                sets += (SMALL_SUBMERGED + VISCOUS if wet else SMALL_COLUMN + DRY_TANK) + [f"end_T={END_T}"]
                sets += ["outputs.velocity_T=[]", "outputs.forces_T=[]"]
                data = apply_sets(load_preset("collapse_submerged"), sets)
                scene = build_scene(data if wet else data | {"fluid": None})  # dry: the same grains and frictions
                runs[name] = granular.run(scene, out / name, np=2, force=True, progress=False).summary
    runout = {name: pd.read_csv(out / name / "runout.csv") for name in runs}

    def mean(kind: str, wet: bool, of) -> float:
        return sum(of(_name(kind, wet, seed)) for seed in SEEDS) / len(SEEDS)

    def at_end(kind: str, wet: bool) -> float:
        return mean(kind, wet, lambda name: runs[name]["final_runout"])

    wet_ratio, dry_ratio = (at_end("loose", wet) / at_end("dense", wet) for wet in (True, False))
    floor = {name: floor_table(out / name) for name in runs if "_viscous_" in name}
    pore = {kind: mean(kind, True, lambda name: floor_excess(floor[name])) for kind in PACKINGS}
    st = runs[_name("loose", True, SEEDS[0])]["regime"]["St"]
    figure = "loose_dense.png"
    over = f"mean of {len(SEEDS)} seeds"
    checks = [Check(CASE, f"runout at T = {END_T:g}, loose / dense, 20 mPa s (St {st:.2g}; {over})", wet_ratio, 2.0,
                    1.5, math.inf, "-", RONDON, figure, known_failure=BOTH_CREEP)]
    checks += [Check(CASE, f"runout at T = {T:g}, loose / dense, 20 mPa s (the loose column ahead early; {over})",
                     mean("loose", True, lambda name: runout_at(runout[name], T))
                     / mean("dense", True, lambda name: runout_at(runout[name], T)), 2.0, 1.0, math.inf, "-",
                     RONDON + ", fast from the start", figure) for T in EARLY_T]
    lo, hi = PORE_WINDOW_T
    checks += [
        Check(CASE, f"excess pore pressure on the floor under the loose column, T = {lo:g}-{hi:g} ({over}, Pa)",
              pore["loose"], 0.0, 0.0, math.inf, "Pa", "Rondon et al. 2011: positive under a loose column", figure),
        Check(CASE, f"excess pore pressure on the floor under the dense column, T = {lo:g}-{hi:g} ({over}, Pa)",
              pore["dense"], 0.0, -math.inf, 0.0, "Pa", "Rondon et al. 2011: negative under a dense column", figure),
        Check(CASE, f"|loose / dense - 1| of the runouts at T = {END_T:g}, in the liquid less dry ({over})",
              abs(wet_ratio - 1) - abs(dry_ratio - 1), 0.0, 0.0, math.inf, "-",
              "Rondon et al. 2011: the packing controls the deposit under a liquid, the aspect ratio dry", figure),
    ]
    _plot(out / figure, runout, floor, runs, checks)
    return checks


def _name(kind: str, wet: bool, seed: int) -> str:
    return f"{kind}_{'viscous' if wet else 'dry'}_{seed}"


def runout_at(runout: pd.DataFrame, T: float) -> float:
    return float(runout.iloc[(runout["T"] - T).abs().argmin()]["runout"])


def floor_table(run: Path) -> pd.DataFrame:
    """T and the mean excess pore pressure of the floor probes [Pa]."""
    table = pd.read_csv(run / "pore_pressure.csv")
    floor = [c for c in table.columns if c.startswith("floor_")]
    return pd.DataFrame({"T": table["T"], "floor_Pa": table[floor].mean(axis=1)})


def floor_excess(table: pd.DataFrame) -> float:
    """The floor's mean excess pore pressure over PORE_WINDOW_T [Pa]."""
    lo, hi = PORE_WINDOW_T
    return float(table["floor_Pa"][(table["T"] >= lo) & (table["T"] <= hi)].mean())


def _plot(path: Path, runout: dict, floor: dict, runs: dict, checks: list[Check]) -> None:
    """Runout against T in the liquid and dry, and the floor's excess pore pressure (a running mean
    over PLOT_SMOOTHING_T), every seed (the preset's thicker)."""
    plt = _pyplot()
    fig, (wet_ax, dry_ax, pore_ax) = plt.subplots(1, 3, figsize=(12, 3.6))
    for k, kind in enumerate(PACKINGS):
        for seed in SEEDS:
            first = seed == SEEDS[0]
            for wet, ax in ((True, wet_ax), (False, dry_ax)):
                name = _name(kind, wet, seed)
                r = runout[name]
                ax.plot(r["T"], r["runout"], color=f"C{k}", lw=1.2 if first else 0.5,
                        label=f"{kind} ({runs[name]['initial_packing_fraction']:.3f})" if first else None)
            table = floor[_name(kind, True, seed)]
            window = max(1, int(round(PLOT_SMOOTHING_T * len(table) / max(float(table["T"].iloc[-1]), 1e-12))))
            pore_ax.plot(table["T"], table["floor_Pa"].rolling(window, center=True, min_periods=1).mean(),
                         color=f"C{k}", lw=1.0 if first else 0.4, label=f"{kind}, floor under the column" if first else None)
    pore_ax.axhline(0, color="k", lw=0.6)
    pore_ax.axvspan(*PORE_WINDOW_T, color="0.9", label="the window of the sign checks")
    for ax, title in ((wet_ax, "in 20 mPa s"), (dry_ax, "dry")):
        ax.set_xlabel("T = t / sqrt(h0 / g)")
        ax.set_ylabel("(L - l0) / l0")
        ax.set_title(title, fontsize=8)
        ax.legend(fontsize=7)
    pore_ax.set_xlabel("T")
    pore_ax.set_ylabel(f"excess pore pressure [Pa], mean over {PLOT_SMOOTHING_T:g} T")
    pore_ax.set_title("in 20 mPa s", fontsize=8)
    pore_ax.legend(fontsize=7)
    fig.suptitle(f"loose and dense columns, {len(SEEDS)} seeds each: {sum(c.passed for c in checks)} of {len(checks)} "
                 "PASS", fontsize=9)
    _save(plt, fig, path)
