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
from cfdemrun.engines.process import run_engine
from cfdemrun.families.bead import stages as bead
from cfdemrun.families.bead.scene import SettleScene
from cfdemrun.families.dambreak import stages as dambreak
from cfdemrun.families.dambreak.scene import build_scene as dambreak_scene
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.case import common_context
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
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
    title = "; ".join(f"{c.quantity} {c.measured:.4g} {'PASS' if c.passed else 'FAIL'}" for c in checks)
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
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t * 1e6, rel / speed, label="LIGGGHTS: (v2 - v1) / v0")
    ax.axhline(e, color="k", ls="--", lw=0.8, label=f"restitution set, e = {e:g}")
    start = t[np.argmax(touching)] if touching.any() else 0.0
    ax.axvspan(start * 1e6, (start + t_c) * 1e6, color="C1", alpha=0.2, label=f"Hertz contact time {t_c * 1e6:.1f} us")
    ax.set_xlabel("t [us]")
    ax.set_ylabel("relative velocity / impact speed")
    ax.legend(fontsize=8)
    ax.set_title(f"two-bead head-on impact: {title}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---- one bead from air into water, both drag laws --------------------------------------------------
def bead_settling(out: Path, quick: bool) -> list[Check]:
    """Terminal velocity against the drag law's, and the whole height history against an
    integration of the same force model (gravity, buoyancy, drag, no added mass)."""
    checks = []
    for law in ("DiFelice", "SchillerNaumann"):
        scene = SettleScene(drag_model=law, **({"end_time": 0.05, "write_interval": 0.025} if quick else {}))
        run_dir = out / law
        s = bead.run(scene, run_dir, np=1, force=True, progress=False).summary
        figure = f"bead_{law}.png"
        shutil.copy(run_dir / "trajectory.png", out / figure)
        v_t = s["terminal_velocity_analytic_m_s"]
        checks.append(Check("bead_settling", f"terminal velocity, {law}", s["terminal_velocity_measured_m_s"], v_t,
                            0.97 * v_t, 1.03 * v_t, "m/s", f"{law} drag law, single sphere (analytic.py)", figure))
        scale = scene.release_height
        checks.append(Check("bead_settling", f"height RMSE / release height, {law}", s["height_rmse_m"] / scale, 0.0,
                            0.0, 0.02, "-", "the same force model integrated (analytic.fall), until the floor",
                            figure))
    return checks


# ---- conservation: water in the dam break, water and grains in a submerged collapse -----------------
def dambreak_volume(out: Path, quick: bool) -> list[Check]:
    """interFoam's water volume over the run, against the column's (MULES keeps it to round-off)."""
    data = {"mesh": {"cell": 0.04 if quick else 0.01}, "end_T": 1.0 if quick else 7.0,
            "outputs": {"profiles_T": [0], "plots": False}}
    s = dambreak.run(dambreak_scene(data), out / "run", np=1, force=True, progress=False).summary
    return [Check("dambreak_volume", "largest relative water volume error", s["volume"]["max_rel_error"], 0.0,
                  0.0, 1e-6, "-", "the water column's volume (conservation)")]


def submerged_conservation(out: Path, quick: bool) -> list[Check]:
    """The small submerged collapse (2,451 beads, 36 x 16 cells) on 2 ranks: no grain lost, and
    the water volume sum(eps alpha1 V) that the eps-weighted VOF transport conserves."""
    sets = ["geometry.column_length=0.03", "geometry.column_height=0.015", "geometry.tank_length=0.09",
            "numerics.settle_time=0.12", "end_T=2" if quick else "end_T=8", "outputs.profiles_T=[0,1,2]",
            "outputs.velocity_T=[2]", "outputs.forces_T=[2]", "outputs.vtk=false", "outputs.plots=false",
            "fluid.tank_height=0.04", "fluid.water_depth=0.025"]
    scene = build_scene(apply_sets(load_preset("collapse_submerged"), sets))
    s = granular.run(scene, out / "run", np=2, force=True, progress=False).summary
    p = s["particles"]
    return [
        Check("submerged_conservation", "grains lost", p["initial"] - p["final"], 0, 0, 0, "-",
              "every grain inserted stays (count)"),
        Check("submerged_conservation", "relative change of the water volume", abs(s["fluid"]["water_volume"]["relative_change"]),
              0.0, 0.0, 1e-9, "-", "sum(eps alpha1 V) at t = 0 (conservation)"),
    ]


REGISTRY = [
    Case("dem_contact", "DEM contact: two beads head on, restitution and contact time against Hertz", dem_contact),
    Case("bead_settling", "one bead from air into water: terminal velocity and height history, both drag laws",
         bead_settling),
    Case("dambreak_volume", "dam break (interFoam): the water volume over the run", dambreak_volume),
    Case("submerged_conservation", "submerged collapse (cfdemSolverVOF): grains and water volume kept",
         submerged_conservation),
]


# ---- the report -----------------------------------------------------------------------------------
def validate(out: Path, quick: bool = True, echo=print) -> pd.DataFrame:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    checks: list[Check] = []
    for case in REGISTRY:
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
    _write_reports(out, table, quick)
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


def _write_reports(out: Path, table: pd.DataFrame, quick: bool) -> None:
    mode = "--quick" if quick else "--full"
    head = (f"cfdemrun validate {mode}: {int(table['passed'].sum())} of {len(table)} checks pass; "
            f"{time.strftime('%Y-%m-%d %H:%M')}, commit {_commit()}, {_machine()}")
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
        f"<h1>Validation</h1><p>{html.escape(head)}</p><table border='1' cellpadding='4'>"
        f"<tr><th></th><th>case</th><th>quantity</th><th>measured</th><th>reference</th><th>band</th><th>unit</th></tr>"
        f"{cells}</table>{imgs}</body></html>\n")
