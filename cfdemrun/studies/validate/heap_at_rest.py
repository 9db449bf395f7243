"""Validation case heap_at_rest: a settled column held behind its gate, dry, stays at rest in either
rolling resistance model."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.io.logs import thermo_rows
from cfdemrun.physics import sphere_volume
from cfdemrun.scenefile import apply_sets

from .checks import NO_PICTURES, SMALL_COLUMN, Check, _pyplot, _save

# The column settles for SETTLE_S, then is held for HOLD_S behind the shut gate (the settling stage
# run on: its log's kinetic energy every 5 ms), and a release of a few steps ends the run
SETTLE_S, HOLD_S = 0.2, 1.0
ROLLING_MODELS = ("cdt", "epsd", "epsd2")
# Issue 40's criterion: the grains' mean speed at most 1e-4 m/s over the hold's end and not growing.
# The speed here is the rms of the grains' translational speeds (from the kinetic energy), which is
# at least their mean speed; growing: the last 0.2 s's mean over the first 0.2 s's after settling
AT_REST_M_S = 1e-4
NO_DASHPOT = ("epsd2 is Iwashita & Oda's spring without a dashpot (LIGGGHTS disables its viscous torque): a second "
              "after settling the column still moves at about 2e-4 m/s; no preset uses it")
WINDOW_S = 0.2
GROWTH = 1.5


def heap_at_rest(out: Path, quick: bool) -> list[Check]:
    """The small column (3 x 1.5 cm, 2.4 k beads) settled 0.2 s behind its gate and held 1 s, once
    in each rolling resistance model at the preset's coefficient: the grains' rms speed at the
    end, and its trend over the hold."""
    checks, series = [], {}
    for model in ROLLING_MODELS:
        sets = NO_PICTURES + SMALL_COLUMN + [f"numerics.settle_time={SETTLE_S + HOLD_S}", "end_T=0.2",
                                             f"material.rolling_model={model}", "outputs.profiles_T=[0]",
                                             "outputs.velocity_T=[]", "outputs.forces_T=[]"]
        scene = build_scene(apply_sets(load_preset("collapse"), sets))
        granular.run(scene, out / model, np=1, force=True, progress=False)
        t, v = held_speeds(scene, out / model)
        series[model] = (t, v)
        early = float(np.mean(v[t <= SETTLE_S + WINDOW_S]))
        late = float(np.mean(v[t >= SETTLE_S + HOLD_S - WINDOW_S]))
        figure = "heap_at_rest.png"
        checks += [
            Check("heap_at_rest", f"grains' rms speed over the hold's last {WINDOW_S:g} s ({model})", late, 0.0, 0.0,
                  AT_REST_M_S, "m/s", "a heap at rest: mean grain speed at most 1e-4 m/s (issue 40); the rms "
                  "bounds the mean", figure, known_failure=NO_DASHPOT if model == "epsd2" else ""),
            Check("heap_at_rest", f"the same / its first {WINDOW_S:g} s after settling ({model})", late / early, 1.0,
                  0.0, GROWTH, "-", "not growing while held", figure),
        ]
    _plot(out / "heap_at_rest.png", series, checks)
    return checks


def held_speeds(scene, run: Path) -> tuple[np.ndarray, np.ndarray]:
    """Time [s] and the grains' rms translational speed [m/s] while the settled column is held:
    the settling log's thermo lines from SETTLE_S to the trim of its top (every grain inserted)."""
    dt = make_plan(scene, 1).timestep
    mass = scene.material.density * sphere_volume(scene.material.diameter)
    rows = np.array(thermo_rows(run / "log.settle"), dtype=float)
    full = rows[:, 1] == rows[:, 1].max()
    t = rows[:, 0] * dt
    keep = full & (t >= SETTLE_S) & (t <= SETTLE_S + HOLD_S + 1e-9)
    return t[keep], np.sqrt(2 * rows[keep, 2] / (rows[keep, 1] * mass))


def _plot(path: Path, series: dict, checks: list[Check]) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for model, (t, v) in series.items():
        ax.semilogy(t, v, lw=1, label=f"rolling resistance {model}")
    ax.axhline(AT_REST_M_S, color="k", ls="--", lw=0.8, label="1e-4 m/s")
    ax.set_xlabel("time [s] (settled at 0.2 s, gate shut throughout)")
    ax.set_ylabel("grains' rms speed [m/s]")
    ax.legend(fontsize=7)
    passed = sum(c.passed for c in checks)
    ax.set_title(f"heap at rest: {passed} of {len(checks)} checks PASS", fontsize=9)
    _save(plt, fig, path)

