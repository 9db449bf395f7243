"""Validation case dem_contact: a head-on impact of two beads against Hertz theory."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cfdemrun import physics
from cfdemrun.engines import liggghts
from cfdemrun.engines.process import run_engine
from cfdemrun.families.granular.case import common_context
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.templates import environment

from .checks import Check, _pyplot, _save, _verdicts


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
    run_engine(liggghts.command("-in", "in.impact"), out, out / "log.liggghts",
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
