"""`cfdemrun validate`: cases run against their references, each number with its tolerance band,
pass or fail, and a figure; one report (report.md, report.html, results.csv).

A case that fails for a known, open reason is marked so in the registry (known_failure): it is
still run and reported - first, and in red - never dropped and never given a wider band.
"""
from __future__ import annotations

import html
import math
import os
import platform
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from cfdemrun import physics
from cfdemrun.claim import claim
from cfdemrun.engines.process import run_engine
from cfdemrun.families.bead import stages as bead
from cfdemrun.families.bead import analytic as bead_analytic
from cfdemrun.families.bead.plot import trajectory_plot
from cfdemrun.families.bead.report import read_stats
from cfdemrun.families.bead.scene import FluidisedBedScene, SettleScene, SuspensionScene
from cfdemrun.families.dambreak import reference as dambreak_reference
from cfdemrun.families.dambreak import stages as dambreak
from cfdemrun.families.dambreak.scene import build_scene as dambreak_scene
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.case import common_context
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.post.reference import LUBE_RUNOUT_COEFF
from cfdemrun.scenefile import apply_sets
from cfdemrun.templates import environment

CHECKOUT = Path(__file__).resolve().parents[2]


@dataclass
class Check:
    case: str
    quantity: str
    measured: float
    reference: float
    low: float
    high: float
    unit: str
    source: str                    # where the reference comes from
    figure: str = ""
    known_failure: str = ""        # the open reason, where this check is known to fail

    @property
    def passed(self) -> bool:
        return bool(self.low <= self.measured <= self.high)


@dataclass(frozen=True)
class Case:
    name: str
    what: str
    run: Callable[[Path, bool], list[Check]]   # (its directory, quick) -> its checks
    quick: bool = True                         # False: too costly for --quick (run by --full only)


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _verdicts(checks: list[Check], digits: int = 4) -> str:
    """'restitution 0.9025 PASS; contact time 0.0001025 PASS': a figure's title."""
    return "; ".join(f"{c.quantity} {c.measured:.{digits}g} {'PASS' if c.passed else 'FAIL'}" for c in checks)


# ---- DEM contact: a head-on impact of two beads against Hertz theory ------------------------------
def dem_contact(out: Path, quick: bool) -> list[Check]:
    """The collapse preset's beads and contact settings (Hertz with tangential history, e = 0.9),
    meeting at the speed of a fall from the column's height; no gravity, no rotation."""
    scene = build_scene(load_preset("collapse"))
    m, plan = scene.material, make_plan(scene, 1)
    speed = math.sqrt(2 * physics.G * scene.height_scale)
    t_c = physics.hertz_contact_time(m.diameter, m.density, m.youngs_modulus, m.poisson_ratio, speed)
    dt = plan.timestep
    # the presets' contact law without its rolling friction: a head-on impact does not roll
    ctx = common_context(scene, plan) | {
        "box": 4 * m.diameter, "start": m.diameter / 2 + 5 * dt * speed / 2, "speed": speed,
        "diameter": m.diameter, "density": m.density, "restitution": m.restitution,
        "friction": m.friction_particle, "contact_model": "model hertz tangential history",
        "steps": int(math.ceil(3 * t_c / dt)) + 40,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "in.impact").write_text(environment().get_template("liggghts/in.impact.j2").render(ctx))
    run_engine(["liggghts", "-in", "in.impact", "-log", "none", "-nocite"], out, out / "log.liggghts",
               "two-bead impact (DEM)", 1, show_progress=False)
    t, gap, v1, v2 = np.loadtxt(out / "impact.dat", comments="#", unpack=True)
    touching = gap < m.diameter
    rel = v2 - v1  # -speed before the impact
    e = rel[-1] / speed if not touching[-1] else math.nan
    contact = _crossing(t, gap, m.diameter, last=True) - _crossing(t, gap, m.diameter, last=False)
    figure = "dem_contact.png"
    checks = [
        Check("dem_contact", "restitution", e, m.restitution, 0.97 * m.restitution, 1.03 * m.restitution, "-",
              "coefficientRestitution of the contact law (LIGGGHTS hertz damping)", figure),
        Check("dem_contact", "contact time", contact, t_c, 0.95 * t_c, 1.05 * t_c, "s",
              f"Hertz theory for two equal spheres at the impact speed {speed:.3g} m/s", figure),
    ]
    title = _verdicts(checks)
    _contact_plot(out / figure, t, rel, speed, m.restitution, touching, t_c, title)
    return checks


def _crossing(t, gap, d, last: bool) -> float:
    """When the gap between the centres crosses d (first: coming in, last: going out), linear
    between the printed steps: the contact lasts ~10 steps, so counting steps would be 10 % off."""
    inside = np.nonzero(gap < d)[0]
    if not inside.size:
        return math.nan
    i = inside[-1] if last else inside[0]
    j = i + 1 if last else i - 1
    return float(t[i] + (d - gap[i]) * (t[j] - t[i]) / (gap[j] - gap[i]))


def _contact_plot(path: Path, t, rel, speed, e, touching, t_c, title: str) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t * 1e6, rel / speed, label="LIGGGHTS: (v2 - v1) / v0")
    ax.axhline(e, color="k", ls="--", lw=0.8, label=f"restitution set, e = {e:g}")
    start = t[np.argmax(touching)] if touching.any() else 0.0
    ax.axvspan(start * 1e6, (start + t_c) * 1e6, color="C1", alpha=0.2, label=f"Hertz contact time {t_c * 1e6:.1f} us")
    ax.set_xlabel("t [us]")
    ax.set_ylabel("relative velocity / impact speed")
    ax.legend(fontsize=8)
    ax.set_title(f"two-bead head-on impact: {title}", fontsize=9)
    _save(plt, fig, path)


# ---- one bead from air into water, both drag laws --------------------------------------------------
def bead_settling(out: Path, quick: bool) -> list[Check]:
    """Terminal velocity against the drag law's; the water entry (time, speed) and the whole height
    and velocity histories against an integration of the same force model (gravity, buoyancy, drag,
    no added mass)."""
    checks = []
    for law in ("DiFelice", "SchillerNaumann"):
        scene = SettleScene(drag_model=law, **({"end_time": 0.05, "write_interval": 0.025} if quick else {}))
        run_dir = out / law
        s = bead.run(scene, run_dir, np=1, force=True, progress=False).summary
        figure = f"bead_{law}.png"
        v_t = s["terminal_velocity_analytic_m_s"]
        found = [Check("bead_settling", f"terminal velocity, {law}", s["terminal_velocity_measured_m_s"], v_t,
                       0.97 * v_t, 1.03 * v_t, "m/s", f"{law} drag law, single sphere (analytic.py)", figure),
                 Check("bead_settling", f"height RMSE / release height, {law}", s["height_rmse_m"] / scene.release_height,
                       0.0, 0.0, 0.02, "-", "the same force model integrated (analytic.fall), until the floor", figure),
                 Check("bead_settling", f"velocity RMSE / terminal velocity, {law}", s["velocity_rmse_m_s"] / v_t,
                       0.0, 0.0, 0.05, "-", "the same force model integrated (analytic.fall), until 2 cells and a "
                       "diameter above the floor", figure)]
        if law == "DiFelice":   # the fall through the air is the same for both laws
            entry = [("water entry time", "entry_time_s", "entry_time_analytic_s", "s"),
                     ("water entry speed", "impact_speed_m_s", "impact_speed_analytic_m_s", "m/s")]
            found += [Check("bead_settling", what, s[key], s[ref], 0.99 * s[ref], 1.01 * s[ref], unit,
                            "the fall through the air integrated (analytic.fall): 1 %", figure)
                      for what, key, ref, unit in entry]
        trajectory_plot(out / figure, np.loadtxt(run_dir / "trajectory.csv", delimiter=",", skiprows=1),
                        scene.water_depth, v_t, f"cfdemSolverVOF, {law}", band=(found[0].low, found[0].high),
                        title=f"{sum(c.passed for c in found)} of {len(found)} PASS; " + _verdicts(found[:1]))
        checks += found
    return checks


# ---- dry collapse: the deposit against the published laws ------------------------------------------
# (L_inf - l0) / l0 = lambda a below a ~ 1.8, with lambda as published for quasi-2D channels
# (refdata granular_collapse_scaling_laws.csv): Lube et al. 2005 1.2 (another quote: 1.6),
# Lajeunesse et al. 2005 1.8 for glass beads, Bougouin & Lacaze 2018 2.7 +/- 0.3. The laws
# disagree by a factor of 2.5 (material, wall friction, release): the band is their spread.
RUNOUT_LAMBDA = (1.2, 3.0)
# Angle of repose of glass beads: 22 deg (Lajeunesse 2005), 23.5 repose / 25.5 avalanche (Mangeney
# 2010); the band adds 2 deg either side for the fit of a flank a few grains high.
REPOSE_DEG = (22.0, 25.5)
# Flow duration: 3 sqrt(h0/g) (Lube 2004/2005), 2.5 sqrt(2 h0/g) = 3.54 sqrt(h0/g) (Staron & Hinch
# 2005, DEM); taken as when the front reaches 95 % of its final runout.
DURATION_T = (3.0, 2.5 * math.sqrt(2.0))


# The small column (3 x 1.5 cm, 2.4 k beads) of the quick cases; submerged, in a 4 cm tank under 2.5 cm of water
SMALL_COLUMN = ["geometry.column_length=0.03", "geometry.column_height=0.015", "geometry.tank_length=0.09",
                "numerics.settle_time=0.12"]
SMALL_SUBMERGED = SMALL_COLUMN + ["outputs.velocity_T=[2]", "outputs.forces_T=[2]", "fluid.tank_height=0.04",
                                  "fluid.water_depth=0.025"]
NO_PICTURES = ["outputs.vtk=false", "outputs.plots=false"]


def dry_collapse(out: Path, quick: bool) -> list[Check]:
    """The collapse preset (a = 0.5) until at rest: quick, the small 3 x 1.5 cm column (2.4 k
    beads); full, the thesis's 9.75 x 4.9 cm (25 k beads)."""
    sets = NO_PICTURES + (SMALL_COLUMN + ["outputs.profiles_T=[0,2,4]"] if quick else [])
    scene = build_scene(apply_sets(load_preset("collapse"), sets))
    s = granular.run(scene, out / "run", np=2, force=True, progress=False).summary
    a = s["aspect_ratio"]
    runout = pd.read_csv(out / "run" / "runout.csv")
    final = float(runout["runout"].iloc[-1])
    duration = float(runout["T"][runout["runout"] >= 0.95 * final].iloc[0])
    lo, hi = RUNOUT_LAMBDA
    figure = "dry_collapse.png"
    checks = [
        Check("dry_collapse", f"final runout (L - l0)/l0 at a = {a:.2f}", final, LUBE_RUNOUT_COEFF * a, lo * a, hi * a,
              "-", "lambda a, lambda 1.2 (Lube 2005) to 3.0 (Bougouin & Lacaze 2018, 2.7 +/- 0.3)", figure),
        Check("dry_collapse", "final height / h0", s["final_height_ratio"], 1.0, 0.95, 1.05, "-",
              "H_inf = h0 below a ~ 0.7-1.15 (Lube 2005, Lajeunesse 2005)", figure),
        Check("dry_collapse", "deposit flank angle", s["deposit_angle_deg"], REPOSE_DEG[0], REPOSE_DEG[0] - 2,
              REPOSE_DEG[1] + 2, "deg", "repose angle of glass beads 22-25.5 deg (Lajeunesse 2005, Mangeney 2010)",
              figure),
        Check("dry_collapse", "flow duration (front at 95 % of its final runout)", duration, DURATION_T[0],
              0.8 * DURATION_T[0], 1.25 * DURATION_T[1], "T", "3 sqrt(h0/g) (Lube 2005), 2.5 sqrt(2 h0/g) "
              "(Staron & Hinch 2005)", figure),
        Check("dry_collapse", "grains lost", s["particles"]["initial"] - s["particles"]["final"], 0, 0, 0, "-",
              "every grain inserted stays (count)"),
    ]
    if not quick:
        checks += _regime_checks("dry_collapse", s["front_regimes"], figure)
    _runout_plot(out / figure, runout, checks[:1] + checks[3:4] + checks[5:], a, duration,
                 None if quick else s["front_regimes"])
    return checks


# The thesis states its regime boundaries as "T < 1", "T > 3" read off its runout curves: an
# agreement within half a unit of T is as close as such a reading goes. They belong to its
# geometry, so they are checked on the full-size scenes only.
REGIME_DT = 0.5


def _regime_checks(case: str, regimes: dict, figure: str) -> list[Check]:
    """The front's fitted regime boundaries (post.regimes) against the thesis's."""
    accel, decel = regimes["thesis_T"]
    source = "the thesis's runout curve, +/- {:g} T; measured: trapezoid fit of the front speed".format(REGIME_DT)
    return [Check(case, "end of the acceleration (fitted front speed)", regimes["accel_end_T"], accel,
                  accel - REGIME_DT, accel + REGIME_DT, "T", source, figure),
            Check(case, "start of the deceleration (fitted front speed)", regimes["decel_start_T"], decel,
                  decel - REGIME_DT, decel + REGIME_DT, "T", source, figure)]


def dry_slide(out: Path, quick: bool) -> list[Check]:
    """The slide preset (9.2 k beads on the 45 degree incline) until at rest: the runout curve, the
    regime boundaries of its front against the thesis's, every grain kept."""
    scene = build_scene(apply_sets(load_preset("slide"), NO_PICTURES))
    s = granular.run(scene, out / "run", np=2, force=True, progress=False).summary
    figure = "dry_slide.png"
    checks = _regime_checks("dry_slide", s["front_regimes"], figure) + [
        Check("dry_slide", "grains lost", s["particles"]["initial"] - s["particles"]["final"], 0, 0, 0, "-",
              "every grain inserted stays (count)")]
    runout = pd.read_csv(out / "run" / "runout.csv")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(runout["T"], runout["runout"], label="cfdemrun (LIGGGHTS)")
    _regime_lines(ax, s["front_regimes"])
    ax.set_xlabel("T = t / sqrt(h_g / g)")
    ax.set_ylabel("(l - l_g) / l_g")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"dry slide: final runout {s['final_runout']:.3g}, at rest from T = "
                 f"{s['rest']['time_of_rest_T']:.3g}; regime boundaries {sum(c.passed for c in checks[:2])} of 2 PASS", fontsize=8)
    _save(plt, fig, out / figure)
    return checks


def _regime_lines(ax, regimes: dict) -> None:
    """The fitted regime boundaries (solid) and the thesis's with their band (shaded)."""
    for k, (fitted, thesis) in enumerate(zip((regimes["accel_end_T"], regimes["decel_start_T"]), regimes["thesis_T"])):
        ax.axvspan(thesis - REGIME_DT, thesis + REGIME_DT, color="C3", alpha=0.1,
                   label="" if k else "thesis's regime boundaries +/- band")
        ax.axvline(fitted, color="C3", lw=0.8, label="" if k else "fitted: end of acceleration, start of deceleration")


def _runout_plot(path: Path, runout: pd.DataFrame, checks: list[Check], a: float, duration: float,
                 regimes: dict | None) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(runout["T"], runout["runout"], label="cfdemrun (LIGGGHTS)")
    band = checks[0]
    ax.axhspan(band.low, band.high, color="C1", alpha=0.15, label=f"published final runout, lambda a, a = {a:.2f}")
    ax.axhline(band.reference, color="C1", lw=0.8, ls="--", label="Lube 2005: 1.2 a")
    ax.axvspan(checks[1].low, checks[1].high, color="C2", alpha=0.1, label="published flow duration")
    ax.axvline(duration, color="C2", lw=0.8, label="front at 95 % of its final runout")
    if regimes and regimes["thesis_T"]:
        _regime_lines(ax, regimes)
    ax.set_xlabel("T = t / sqrt(h0 / g)")
    ax.set_ylabel("(L - l0) / l0")
    ax.legend(fontsize=7, loc="lower right")
    short = {"final runout": "runout", "flow duration": "duration", "end of the acceleration": "accel. ends",
             "start of the deceleration": "decel. starts"}
    ax.set_title("dry collapse: " + "; ".join(f"{short[c.quantity.split(' (')[0]]} {c.measured:.3g} "
                                              f"{'PASS' if c.passed else 'FAIL'}" for c in checks), fontsize=8)
    _save(plt, fig, path)


# ---- hindered settling: a suspension's settling speed against Richardson-Zaki ---------------------
# u_s = u_0 (1 - phi)^n. For the 0.2 mm glass bead in water, Re_t = 4.2 and Ar = 118:
# n = 4.45 Re^-0.1 = 3.85 (Richardson & Zaki 1954, unbounded; Khan & Richardson 1989 give the
# same), 4.46 (Garside & Al-Dibouni 1977), 4.89 with Richardson-Zaki's wall term 18 d/D for the
# 3 mm column. The band is their spread widened by 10 % either side.
RZ_N = {"Richardson-Zaki 1954, unbounded": 3.85, "Garside & Al-Dibouni 1977": 4.46,
        "Richardson-Zaki 1954, d/D = 0.067": 4.89}
SOLID_FRACTIONS = {True: (0.05, 0.15, 0.3), False: (0.05, 0.1, 0.15, 0.2, 0.3)}
BED_PACKING = 0.6  # the bed that grows from the floor (random packing of the beads)
# the column: 3 x 3 mm, the suspension from 0.25 to 3.75 mm, water to 4.5 mm, 5 mm high
SUSPENSION_BOX, SUSPENSION_FILL, SUSPENSION_WATER = (3e-3, 3e-3, 5e-3), (0.25e-3, 3.75e-3), 4.5e-3


def hindered_settling(out: Path, quick: bool) -> list[Check]:
    """Beads of 0.2 mm at several solid fractions in a closed water column: the mean settling speed
    of the beads in the middle of the layer, before the bed or the clear water reach it, against
    (1) the speed that the solver's own force model gives a uniform suspension (drag at the
    suspension's void fraction, buoyancy of the mixture, zero net volume flux: a verification) and
    (2) Richardson-Zaki's exponent fitted over the fractions (a validation)."""
    rows = []
    lo, hi = SUSPENSION_FILL
    layer = SUSPENSION_BOX[0] * SUSPENSION_BOX[1] * (hi - lo)
    bead_volume = physics.sphere_volume(SuspensionScene().diameter)
    for asked in SOLID_FRACTIONS[quick]:
        scene = SuspensionScene(box=SUSPENSION_BOX, water_depth=SUSPENSION_WATER, fill_z=SUSPENSION_FILL,
                                n_particles=int(round(asked * layer / bead_volume)), end_time=0.1, write_interval=0.05)
        run_dir = out / f"phi_{asked:g}"
        bead.run(scene, run_dir, np=1, force=True, progress=False)
        stats = read_stats(run_dir)
        # the beads placed (random insertion places fewer than asked near phi = 0.3)
        phi = stats[0, 1] * bead_volume / layer
        rows.append({"phi": phi, "beads": int(stats[0, 1]), **_settling_speed(scene, stats, phi)})
    table = pd.DataFrame(rows)
    scene = SuspensionScene()
    v_t = bead_analytic.terminal_velocity(scene.drag_model, scene.diameter, scene.density, scene.water)
    table["u_model_m_s"] = [bead_analytic.suspension_velocity(scene.drag_model, scene.diameter, scene.density,
                                                              scene.water, phi) for phi in table["phi"]]
    # ln u = ln u_0 + n ln(1 - phi), least squares; sigma of n from the residuals
    x, y = np.log(1 - table["phi"]), np.log(table["u_m_s"])
    n_fit, ln_u0, sigma = _fit_line(x, y)
    table["u0_fit_m_s"], table["n_fit"], table["n_sigma"] = math.exp(ln_u0), n_fit, sigma
    table.to_csv(out / "hindered_settling.csv", index=False)
    figure = "hindered_settling.png"
    low, high = 0.9 * min(RZ_N.values()), 1.1 * max(RZ_N.values())
    checks = [Check("hindered_settling", f"Richardson-Zaki exponent n (fit over {len(table)} fractions, "
                    f"+/- {sigma:.2f})", float(n_fit), RZ_N["Richardson-Zaki 1954, unbounded"], low, high, "-",
                    "; ".join(f"{k}: {v}" for k, v in RZ_N.items()) + "; band their spread +/- 10 %", figure)]
    for r in table.itertuples():
        checks.append(Check("hindered_settling", f"settling speed at phi = {r.phi:.3f}", r.u_m_s, r.u_model_m_s,
                            0.9 * r.u_model_m_s, 1.1 * r.u_model_m_s, "m/s",
                            "the force model for a uniform suspension (DiFelice at eps = 1 - phi, mixture "
                            "buoyancy, zero net flux): bead.analytic.suspension_velocity", figure))
    _hindered_plot(out / figure, table, v_t, checks[0])
    return checks


def _settling_speed(scene: SuspensionScene, stats: np.ndarray, phi: float) -> dict:
    """-mean vz of the beads in the layer's middle slab (case.STATS) over the window where the slab
    lies inside the uniform suspension: from 20 ms (several relaxation times, and the backflow set
    up) until 80 % of the time the clear water above or the bed below needs to reach it."""
    t, vz = stats[:, 0], stats[:, 5]
    lo, hi = scene.fill_z
    slab = (lo + 0.4 * (hi - lo), lo + 0.6 * (hi - lo))
    first = (t >= 0.02) & (t <= 0.04)
    u = -float(vz[first].mean())
    bed_rise = u * phi / (BED_PACKING - phi)
    end = 0.8 * min((hi - slab[1]) / u, slab[0] / bed_rise, t[-1] / 0.8)
    window = (t >= 0.02) & (t <= end)
    return {"u_m_s": -float(vz[window].mean()), "u_std_m_s": float(vz[window].std()), "window_end_s": end}



def _fit_line(x, y) -> tuple[float, float, float]:
    """Least-squares slope, intercept and the slope's standard error (three points or more)."""
    x, y = np.asarray(x), np.asarray(y)
    slope, icept = np.polyfit(x, y, 1)
    resid = y - (slope * x + icept)
    return float(slope), float(icept), math.sqrt(resid @ resid / (len(x) - 2) / ((x - x.mean()) @ (x - x.mean())))


def _hindered_plot(path: Path, table: pd.DataFrame, v_t: float, check: Check) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.8))
    eps = np.linspace(0.65, 1.0, 50)
    ax.fill_between(1 - eps, eps ** check.low, eps ** check.high, color="C1", alpha=0.15,
                    label=f"Richardson-Zaki band, n = {check.low:.2f} - {check.high:.2f}")
    for name, n in RZ_N.items():
        ax.plot(1 - eps, eps ** n, lw=0.8, ls="--", label=f"{name}: n = {n}")
    ax.plot(table["phi"], table["u_model_m_s"] / v_t, "s", mfc="none", color="k", label="the force model, uniform")
    ax.plot(table["phi"], table["u_m_s"] / v_t, "o", color="C0", label="cfdemSolverVOF")
    u0 = float(table["u0_fit_m_s"].iloc[0])
    ax.plot(1 - eps, u0 / v_t * eps ** check.measured, color="C0", lw=1,
            label=f"fit: u0 = {u0 * 1e3:.1f} mm/s, n = {check.measured:.2f} +/- {float(table['n_sigma'].iloc[0]):.2f}")
    ax.set_xlabel("solid fraction phi")
    ax.set_ylabel("u_s / u_t (u_t single bead, Di Felice)")
    ax.legend(fontsize=7)
    ax.set_title(f"hindered settling: n = {check.measured:.2f} {'PASS' if check.passed else 'FAIL'} "
                 f"(band {check.low:.2f} - {check.high:.2f})", fontsize=9)
    _save(plt, fig, path)


# ---- dam break against Lobovsky et al. 2014 (full only: the band holds from 5 mm cells) --------------
LEVEL_RMSE_MAX = 0.05  # h / H: a twentieth of the column's height, over T = 0-7


def dambreak_lobovsky(out: Path, quick: bool) -> list[Check]:
    """The 2D dam break at 5 mm cells on 2 ranks to T = 7: the sensor-1 peak pressure against the
    2.5-97.5 % band of Lobovsky's 100 repeats, and the water levels at the four probes against the
    measured ones (RMSE over the campaigns). The band needs the measurements in
    shared/refdata (CFDEMRUN_REFDATA): without them the checks fail, naming the missing file."""
    s = dambreak.run(dambreak_scene({"mesh": {"cell": 0.005}}), out / "run", np=2, force=True, progress=False).summary
    for figure in ("pressure.png", "water_levels.png"):
        shutil.copy(out / "run" / figure, out / figure)
    s1 = s["pressure"]["S1"]
    missing = "" if s.get("refdata") else f"the measurements are missing ({dambreak_reference.REFDATA})"
    lo, hi = s1.get("band_2.5_97.5") or (math.nan, math.nan)
    checks = [Check("dambreak_lobovsky", "sensor-1 peak p / (rho g H)", s1["peak_pstar"], s1.get("band_median", math.nan),
                    lo, hi, "-", "Lobovsky et al. 2014 table 2, H = 300 mm: 2.5-97.5 % of 100 runs" + (
                        f"; {missing}" if missing else ""), "pressure.png")]
    for probe, row in s["water_levels"].items():
        checks.append(Check("dambreak_lobovsky", f"water level RMSE at {probe} (x = {row['x_m']} m), h / H",
                            row.get("rmse_hstar_mean") or math.nan, 0.0, 0.0, LEVEL_RMSE_MAX, "-",
                            "Lobovsky et al. 2014 wave probes, mean RMSE over the measured campaigns, T = 0-7"
                            + (f"; {missing}" if missing else ""), "water_levels.png"))
    checks += _surge_front(out, s, missing)
    return checks


# The experiment's gate takes 0.069 s (T = 0.39) to clear the water, the simulated dam vanishes at
# T = 0: the two clocks differ by up to that much, so an arrival counts within half of it.
ARRIVAL_DT = 0.2


def _surge_front(out: Path, s: dict, missing: str) -> list[Check]:
    """The surge front's arrival at the wave probes downstream of the gate (level above 1 % of H)
    and at the wall (sensor-1 impact onset), simulated against measured."""
    level = dambreak_reference.ARRIVAL_HSTAR
    gate_x, wall_x, height = s["front"]["gate_x_m"], s["front"]["wall_x_m"], s["front"]["H_m"]
    note = f"; {missing}" if missing else ""

    def arrival(what: str, simulated, measured, source: str) -> Check:
        simulated, measured = simulated or math.nan, measured or math.nan
        return Check("dambreak_lobovsky", f"surge front arrival at {what}", simulated, measured,
                     measured - ARRIVAL_DT, measured + ARRIVAL_DT, "T",
                     f"{source}; +/- half the gate's opening time{note}", "surge_front.png")

    probes = {name: row for name, row in s["water_levels"].items() if row["x_m"] > gate_x}
    checks = [arrival(f"{name} (x = {row['x_m']} m, level > {level:g} H)", row["arrival_T"],
                      row.get("measured_arrival_T"), "Lobovsky et al. 2014 wave probes, mean of the campaigns")
              for name, row in probes.items()]
    s1 = s["pressure"]["S1"]
    checks.append(arrival(f"the wall (sensor-1 p* > {dambreak_reference.ONSET_PSTAR:g})", s1["onset_T"],
                          s1.get("measured_onset_T"), "Lobovsky et al. 2014, the measured single run"))
    front = pd.read_csv(out / "run" / "front.csv")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(front["T"], front["front_star"], label="interFoam, 5 mm cells: alpha = 0.5 on the floor")
    xs = [row["x_m"] for row in probes.values()] + [wall_x]
    ax.errorbar([c.reference for c in checks], np.array(xs) / height, xerr=ARRIVAL_DT, fmt="ks", ms=4,
                label="Lobovsky 2014: arrival at the probes and the wall, +/- band")
    ax.plot([c.measured for c in checks], np.array(xs) / height, "C0o", mfc="none", label="simulated arrival")
    ax.set_xlabel("T = t sqrt(g / H)")
    ax.set_ylabel("surge front x / H")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(_verdicts(checks[-1:], 3).replace("surge front arrival at the wall", "wall arrival")
                 + f"; probes {sum(c.passed for c in checks[:-1])}/{len(checks) - 1} PASS", fontsize=8)
    _save(plt, fig, out / "surge_front.png")
    return checks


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


def ergun(u: float, eps: float, height: float, d: float, fluid) -> float:
    """Ergun's pressure drop [Pa] over a packed bed of spheres at superficial velocity u."""
    return height * (150 * fluid.mu * u * (1 - eps) ** 2 / (eps ** 3 * d ** 2)
                     + 1.75 * fluid.rho * u ** 2 * (1 - eps) / (eps ** 3 * d))


def wen_yu_umf(d: float, rho_p: float, fluid) -> float:
    """Minimum fluidisation velocity of Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7."""
    ar = d ** 3 * fluid.rho * (rho_p - fluid.rho) * physics.G / fluid.mu ** 2
    return (math.sqrt(33.7 ** 2 + 0.0408 * ar) - 33.7) * fluid.mu / (fluid.rho * d)


def fluidisation(out: Path, quick: bool) -> list[Check]:
    """A bed of 2,700 beads of 0.2 mm (1.05 mm high in a 4.5 x 4.5 mm column, on a grid), water pushed
    up through it in steps, once per drag law: the pressure drop across the bed against Ergun while
    it stays packed and against its buoyant weight once fluidised, and the minimum fluidisation
    velocity (where the packed bed's pressure drop, fitted through zero, reaches the weight) against
    Ergun and Wen-Yu."""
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
    figure = "fluidisation.png"
    checks = []
    for r in steps.itertuples():
        if r.u_m_s <= 0.7 * u_mf:
            checks.append(Check("fluidisation", f"packed-bed pressure drop at u = {r.u_m_s * 1e3:g} mm/s ({law})",
                                r.dp_Pa, r.ergun_Pa, 0.9 * r.ergun_Pa, 1.1 * r.ergun_Pa, "Pa",
                                f"Ergun 1952 at the bed's eps = {r.bed_void_fraction:.3f}, height "
                                f"{r.bed_height_m * 1e3:.2f} mm", figure, known_failure=known))
        elif r.u_m_s >= 1.5 * u_mf:
            checks.append(Check("fluidisation", f"fluidised-bed pressure drop at u = {r.u_m_s * 1e3:g} mm/s ({law})",
                                r.dp_Pa, weight, 0.95 * weight, 1.05 * weight, "Pa",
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
    ax.axhspan(0.95 * a["weight"], 1.05 * a["weight"], color="C1", alpha=0.2, label="buoyant weight of the bed +/- 5 %")
    ax.axvline(a["u_ergun"] * 1e3, color="k", lw=0.8, ls=":", label=f"u_mf Ergun {a['u_ergun'] * 1e3:.2f} mm/s")
    ax.axvline(a["u_wy"] * 1e3, color="C2", lw=0.8, ls=":", label=f"u_mf Wen-Yu {a['u_wy'] * 1e3:.2f} mm/s")
    ax.set_ylim(0, 2 * a["weight"])
    ax.set_xlabel("superficial velocity [mm/s]")
    ax.set_ylabel("pressure drop across the bed [Pa]")
    ax.legend(fontsize=6)
    passed, known = sum(c.passed for c in checks), sum(bool(c.known_failure) and not c.passed for c in checks)
    ax.set_title(f"fluidisation: {passed} of {len(checks)} checks PASS; {known} known failures (Di Felice in a "
                 f"packed bed)", fontsize=9)
    _save(plt, fig, path)


# ---- still water over a settled bed -------------------------------------------------------------
def still_water(out: Path, quick: bool) -> list[Check]:
    """200 beads settle from a suspension to a bed in a closed column: once they rest, the water
    above the bed must be at rest too (spurious currents of the void fraction's gradient and the
    free surface), with every bead and all the water kept."""
    scene = SuspensionScene()
    s = bead.run(scene, out / "run", np=1, force=True, progress=False).summary
    return [
        Check("still_water", "largest water speed above the bed / terminal velocity", s["fluid_max_U_above_bed_over_v_t"],
              0.0, 0.0, 0.01, "-", "water at rest over a bed at rest (1 % of the beads' terminal velocity)"),
        Check("still_water", "beads lost", scene.n_particles - s["particles_last"], 0, 0, 0, "-", "count"),
        Check("still_water", "relative change of the water volume", abs(s["water_volume_rel_change"]), 0.0, 0.0, 1e-9,
              "-", "sum(eps alpha1 V) at t = 0 (conservation)"),
    ]


# ---- conservation: water in the dam break, water and grains in a submerged collapse -----------------
def dambreak_volume(out: Path, quick: bool) -> list[Check]:
    """interFoam's water volume over the run, against the column's (MULES keeps it to round-off)."""
    data = {"mesh": {"cell": 0.04 if quick else 0.01}, "end_T": 1.0 if quick else 7.0,
            "outputs": {"profiles_T": [0], "plots": False}}
    s = dambreak.run(dambreak_scene(data), out / "run", np=1, force=True, progress=False).summary
    return [Check("dambreak_volume", "largest relative water volume error", s["volume"]["max_rel_error"], 0.0,
                  0.0, 1e-6, "-", "the water column's volume (conservation)")]


# Bougouin & Lacaze 2018: in the free-fall and inertial regimes an immersed column runs out as far as a
# dry one, lambda 2.7 +/- 0.3 for both: their ratio within 0.3 / 2.7 for each, sqrt(2) x 0.11.
SUBMERGED_TO_DRY_RUNOUT = (1 - 0.157, 1 + 0.157)
WALL_FRICTION = ("the submerged preset's wall friction is 0.1 (the thesis's fit: water lowers it), the dry one's 0.4: "
                 "the submerged base slides; with 0.1 the dry column runs out 2.0 (ratio 0.46), so the ratio measures "
                 "the wall friction more than the water")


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
              "Bougouin & Lacaze 2018: lambda 2.7 +/- 0.3, dry and inertial alike", figure,
              known_failure=WALL_FRICTION),
        Check("submerged_collapse", "time of rest, submerged", rest["submerged"], rest["dry"], rest["dry"],
              scenes["submerged"].rest.max_T, "T", "later than the dry column's (the thesis: decelerating from T ~ 8 against "
              "3 dry), before the cap", figure),
    ]
    _submerged_plot(out / figure, out, checks, a, rest)
    return checks


def _runs_until_rest(out: Path, runs: tuple[tuple[str, str, list[str]], ...]) -> tuple[dict, dict, dict]:
    """Each (name, preset, --set lines) run on 2 ranks into out / name until at rest: the summaries,
    the scenes and the time of rest of each (NaN: not at rest by the cap)."""
    summaries, scenes = {}, {}
    for name, preset, sets in runs:
        scenes[name] = build_scene(apply_sets(load_preset(preset), NO_PICTURES + sets))
        summaries[name] = granular.run(scenes[name], out / name, np=2, force=True, progress=False).summary
    rest = {k: r["rest"]["time_of_rest_T"] if r["rest"]["at_rest"] else math.nan for k, r in summaries.items()}
    return summaries, scenes, rest


def _runs_to_rest(ax, out: Path, labels: dict[str, str], rest: dict) -> None:
    """Each run's runout curve (out / name / runout.csv) and, dotted, when it came to rest."""
    for k, (name, label) in enumerate(labels.items()):
        runout = pd.read_csv(out / name / "runout.csv")
        ax.plot(runout["T"], runout["runout"], color=f"C{k}", label=label)
        ax.axvline(rest[name], color=f"C{k}", lw=0.8, ls=":", label=f"{name} at rest from T = {rest[name]:.3g}")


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


# Pilvar et al. 2019 (the thesis's laboratory, 45 degree slides of glass beads): their submerged
# slides moved for longer and stopped shorter than the same slides in air.
# A small slide that comes to rest within --full: base and height 3 cm, toe 0.1 m, 0.15 m of water.
SMALL_SLIDE = ["geometry.column_length=0.03", "geometry.slope_toe=0.1", "geometry.tank_length=0.35",
               "numerics.settle_time=0.12", "outputs.profiles_T=[2]", "outputs.velocity_T=[2]", "outputs.forces_T=[2]"]
SMALL_SUBMERGED_SLIDE = SMALL_SLIDE + ["fluid.water_depth=0.15", "fluid.tank_height=0.18"]
SUBMERGED_FRICTIONS = ["material.friction_wall=0.1", "material.friction_gate=0.4"]
SLIDE_WALL_FRICTION = ("the submerged preset's wall friction is 0.1 (the thesis's fit), the dry one's 0.4: at the same "
                       "frictions the submerged slide runs out shorter, as measured (the next check)")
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
        Check("submerged_slide", "final runout, submerged / dry (each its preset's frictions)",
              wet["final_runout"] / runs["dry"]["final_runout"], 1.0, 0.0, 1.0, "-", PILVAR, figure,
              known_failure=SLIDE_WALL_FRICTION),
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


def submerged_conservation(out: Path, quick: bool) -> list[Check]:
    """The small submerged collapse (2,451 beads, 36 x 16 cells) on 2 ranks: no grain lost, and
    the water volume sum(eps alpha1 V) that the eps-weighted VOF transport conserves."""
    sets = NO_PICTURES + SMALL_SUBMERGED + ["end_T=2" if quick else "end_T=8", "outputs.profiles_T=[0,1,2]"]
    scene = build_scene(apply_sets(load_preset("collapse_submerged"), sets))
    s = granular.run(scene, out / "run", np=2, force=True, progress=False).summary
    p, regime = s["particles"], s["regime"]
    return [
        Check("submerged_conservation", "grains lost", p["initial"] - p["final"], 0, 0, 0, "-",
              "every grain inserted stays (count)"),
        # Courrech du Pont et al. 2003 for 0.8 mm glass beads falling in water at 20 C
        # (refdata granular_fluid_regime_numbers.csv, water 998.2 kg/m3, 1.002e-3 Pa s; the scene
        # has 1000 and 1e-3): St 5.38, r 1.58, the inertial regime (St > 10 free fall, r < 4)
        Check("submerged_conservation", f"Stokes number St (regime: {regime['regime']})", regime["St"], 5.38382,
              0.98 * 5.38382, 1.02 * 5.38382, "-", "Courrech du Pont et al. 2003, as tabulated in refdata"),
        Check("submerged_conservation", "density ratio r", regime["r"], 1.58256, 0.99 * 1.58256, 1.01 * 1.58256, "-",
              "Courrech du Pont et al. 2003, as tabulated in refdata"),
        Check("submerged_conservation", "relative change of the water volume", abs(s["fluid"]["water_volume"]["relative_change"]),
              0.0, 0.0, 1e-9, "-", "sum(eps alpha1 V) at t = 0 (conservation)"),
    ]


REGISTRY = [
    Case("dem_contact", "DEM contact: two beads head on, restitution and contact time against Hertz", dem_contact),
    Case("bead_settling", "one bead from air into water: entry, terminal velocity, height and velocity histories, "
         "both drag laws", bead_settling),
    Case("dry_collapse", "dry collapse (LIGGGHTS) until at rest: runout, height, flank angle and duration "
         "against the published laws", dry_collapse),
    Case("dry_slide", "dry slide (LIGGGHTS) until at rest: runout curve and its regimes against the thesis",
         dry_slide, quick=False),
    Case("hindered_settling", "hindered settling (cfdemSolverVOF): a suspension's speed at several solid fractions "
         "against the force model and Richardson-Zaki", hindered_settling),
    Case("fluidisation", "fluidisation (cfdemSolverVOF): pressure drop through a bed against Ergun and its weight, "
         "u_mf against Ergun and Wen-Yu", fluidisation, quick=False),
    Case("still_water", "still water over a settled bed (cfdemSolverVOF): no spurious currents, beads and water kept",
         still_water),
    Case("dambreak_lobovsky", "dam break (interFoam, 5 mm cells): wall pressure and water levels against "
         "Lobovsky et al. 2014", dambreak_lobovsky, quick=False),
    Case("dambreak_volume", "dam break (interFoam): the water volume over the run", dambreak_volume),
    Case("submerged_collapse", "submerged collapse (cfdemSolverVOF) and the same column dry, until at rest: "
         "runout against the published law and the dry one, time of rest", submerged_collapse, quick=False),
    Case("submerged_slide", "submerged slide (cfdemSolverVOF) and the same slide dry, until at rest: runout "
         "against the dry one, time of rest, regime", submerged_slide, quick=False),
    Case("submerged_conservation", "submerged collapse (cfdemSolverVOF): grains and water volume kept, its regime "
         "numbers",
         submerged_conservation),
]


# ---- the report -----------------------------------------------------------------------------------
def validate(out: Path, quick: bool = True, echo=print) -> pd.DataFrame:
    """Every case into out (one directory each), held for the whole report: a second validate
    into the same out is refused (each case's runs hold their own directories as well)."""
    out = Path(out)
    with claim(out):
        return _validate(out, quick, echo)


def _validate(out: Path, quick: bool, echo) -> pd.DataFrame:
    checks: list[Check] = []
    skipped = [case for case in REGISTRY if quick and not case.quick]
    for case in REGISTRY:
        if case in skipped:
            echo(f"  {case.name}: --full only")
            continue
        t0 = time.monotonic()
        echo(f"  {case.name}: {case.what}")
        found = case.run(out / case.name, quick)
        for c in found:
            c.figure = f"{case.name}/{c.figure}" if c.figure else ""
        checks += found
        echo(f"  {case.name}: {sum(c.passed for c in found)} of {len(found)} checks pass "
             f"({time.monotonic() - t0:.0f} s)")
    table = pd.DataFrame([asdict(c) | {"passed": c.passed} for c in checks])
    # failures first: known ones, then the rest
    table["order"] = np.where(~table["passed"], np.where(table["known_failure"] != "", 0, 1), 2)
    table = table.sort_values(["order", "case"], kind="stable").drop(columns="order")
    table.to_csv(out / "results.csv", index=False)
    _write_reports(out, table, quick, skipped)
    return table


def _machine() -> str:
    return f"{platform.node()}, {platform.processor() or platform.machine()}, {os.cpu_count()} cores"


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=CHECKOUT, capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _fmt(x: float) -> str:
    return "nan" if x != x else f"{x:.4g}"


def _write_reports(out: Path, table: pd.DataFrame, quick: bool, skipped: list[Case]) -> None:
    mode = "--quick" if quick else "--full"
    head = (f"cfdemrun validate {mode}: {int(table['passed'].sum())} of {len(table)} checks pass; "
            f"{time.strftime('%Y-%m-%d %H:%M')}, commit {_commit()}, {_machine()}")
    if skipped:
        head += "; run by --full only: " + ", ".join(case.name for case in skipped)
    cases = [f"{c}: {'PASS' if g['passed'].all() else 'FAIL'} ({int(g['passed'].sum())}/{len(g)})"
             for c, g in table.groupby("case", sort=False)]
    head += "\n\n" + " | ".join(cases)
    rows = ["| | case | quantity | measured | reference | band | unit |", "|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        mark = "PASS" if r.passed else ("FAIL (known: " + r.known_failure + ")" if r.known_failure else "FAIL")
        rows.append(f"| {mark} | {r.case} | {r.quantity} | {_fmt(r.measured)} | {_fmt(r.reference)} | "
                    f"{_fmt(r.low)} - {_fmt(r.high)} | {r.unit} |")
    figures = list(dict.fromkeys(f for f in table["figure"] if f))
    md = [f"# Validation\n\n{head}\n", *rows, "", "## References", ""]
    md += [f"- {r.case}, {r.quantity}: {r.source}" for r in table.itertuples()]
    md += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures]
    (out / "report.md").write_text("\n".join(md) + "\n")
    cells = "".join(
        f"<tr style='color:{'black' if r.passed else 'red'}'><td>{'PASS' if r.passed else 'FAIL'}"
        f"{html.escape(' (known: ' + r.known_failure + ')') if r.known_failure else ''}</td><td>{html.escape(r.case)}</td>"
        f"<td>{html.escape(r.quantity)}</td><td>{_fmt(r.measured)}</td><td>{_fmt(r.reference)}</td>"
        f"<td>{_fmt(r.low)} - {_fmt(r.high)}</td><td>{html.escape(r.unit)}</td></tr>" for r in table.itertuples())
    imgs = "".join(f"<figure><img src='{html.escape(f)}' width='640'><figcaption>{html.escape(f)}</figcaption></figure>"
                   for f in figures)
    (out / "report.html").write_text(
        f"<!doctype html><html><head><meta charset='utf-8'><title>cfdemrun validation</title></head><body>"
        f"<h1>Validation</h1><p>{html.escape(head).replace(chr(10) * 2, '</p><p>')}</p><table border='1' cellpadding='4'>"
        f"<tr><th></th><th>case</th><th>quantity</th><th>measured</th><th>reference</th><th>band</th><th>unit</th></tr>"
        f"{cells}</table>{imgs}</body></html>\n")
