"""Stress map: run a tiny collapse at settings that break a DEM and check the preflight's verdict.

Each point is refused by the preflight (SceneError from build_scene/make_plan), or run and
found stable, or diverged (RunError from the runner's watch or LIGGGHTS itself, or a run
that finished having lost particles), or failed (LIGGGHTS refused the input). A false accept
is a point the preflight accepted that then diverged or failed: the preflight should have
refused it. Results: stress.csv and stress.png.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from cfdemrun import physics
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import deep_merge

from .sweep import Point, resolve, run_points

# A ~600-bead collapse, a = 0.5, cut at T = 2: about 10-15 s a point on one core.
TINY_COLLAPSE = {
    "geometry": {"column_length": 0.016, "column_height": 0.008, "tank_length": 0.048},
    "numerics": {"settle_time": 0.1},
    "end_T": 2.0,
    "outputs": {"profiles_T": [0.0, 2.0], "velocity_T": [1.0, 2.0], "forces_T": [2.0],
                "vtk": False, "plots": False},
}


def tiny_collapse() -> dict:
    return deep_merge(load_preset("collapse"), TINY_COLLAPSE)


def stress_points(base: dict) -> list[tuple[str, str, float, dict]]:
    """(family, label, value, params): one setting at a time, then the worst pairs."""
    pts = []
    for rf in (0.1, 0.3, 0.5, 0.7, 0.8, 0.85, 0.9, 1.0, 1.5, 3.0):
        pts.append(("rayleigh_fraction", f"rayleigh_fraction={rf}", rf, {"numerics.rayleigh_fraction": rf}))
    m = build_scene(base).material
    t_r = physics.rayleigh_time(m.diameter, m.density, m.youngs_modulus, m.poisson_ratio)
    for f in (0.5, 0.95, 1.0, 1.05, 2.0):
        pts.append(("timestep/t_R", f"timestep={f} t_R", f, {"numerics.timestep": f * t_r}))
    for e in (0.1, 0.5, 1.0):
        pts.append(("restitution", f"restitution={e}", e, {"material.restitution": e}))
    for mu in (0.0, 2.0):
        pts.append(("friction", f"friction_particle={mu}", mu, {"material.friction_particle": mu}))
        pts.append(("friction", f"friction_wall={mu}", mu, {"material.friction_wall": mu}))
    for y in (1e3, 1e4, 1e5, 1e6, 2e7):
        pts.append(("youngs_modulus", f"youngs_modulus={y:g}", y, {"material.youngs_modulus": y}))
    for label, extra in (("restitution=1.0", {"material.restitution": 1.0}),
                         ("youngs_modulus=1e4", {"material.youngs_modulus": 1e4}),
                         ("youngs_modulus=1e3", {"material.youngs_modulus": 1e3}),
                         ("friction_particle=2", {"material.friction_particle": 2.0})):
        pts.append(("rayleigh_fraction=1 +", f"rayleigh_fraction=1, {label}", 1.0,
                    {"numerics.rayleigh_fraction": 1.0, **extra}))
    return pts


def criterion(message: str) -> str:
    """Which divergence criterion a RunError names."""
    text = message.lower()
    if "courant number" in text and "is nan" not in text:
        return "Courant blow-up"
    if "nan" in text or "blow-up" in text or "inf " in text:
        return "NaN"
    if "exceeds the potential energy" in text:
        return "kinetic energy"
    if "youngsmodulus >= 5e6" in text:
        return "engine refused input (youngs_modulus < 5e6 Pa without soft_particles)"
    if "particle count changed" in text or "lost atoms" in text:
        return "lost particles"
    if "engine failed" in text:
        return "engine error"
    if "ended before the end time" in text:
        return "stopped early"
    return "other"


def classify(point: Point, status: dict) -> dict:
    """The outcome of one point: refused / stable / diverged, with the criterion and detail."""
    if point.problems:
        return {"outcome": "refused", "criterion": "preflight", "detail": "; ".join(point.problems)}
    state = status.get("state")
    if state == "refused":
        return {"outcome": "refused", "criterion": "preflight", "detail": status.get("error", "")}
    if state == "failed":
        msg = status.get("error", "")
        crit = criterion(msg)
        outcome = "failed" if crit.startswith("engine refused") else "diverged"
        return {"outcome": outcome, "criterion": crit, "detail": msg}
    if state == "done":
        particles = status.get("particles") or {}
        if particles and not particles.get("conserved", True):
            return {"outcome": "diverged", "criterion": "lost particles",
                    "detail": f"finished with {particles.get('final')} of {particles.get('initial')} particles"}
        fluid = status.get("fluid") or {}
        if fluid.get("void_fraction_floor_clipped_steps"):
            return {"outcome": "diverged", "criterion": "void fraction floor",
                    "detail": f"the floor clipped the void fraction in {fluid['void_fraction_floor_clipped_steps']} steps"}
        change = abs((fluid.get("water_volume") or {}).get("relative_change") or 0.0)
        if change > 1e-6:
            return {"outcome": "diverged", "criterion": "water volume", "detail": f"relative change {change:.2g}"}
        runout = (status.get("summary") or {}).get("final_runout")
        if isinstance(runout, float) and not math.isfinite(runout):
            return {"outcome": "diverged", "criterion": "NaN", "detail": "non-finite final runout"}
        return {"outcome": "stable", "criterion": "", "detail": ""}
    return {"outcome": "not run", "criterion": "", "detail": f"state {state!r}"}


def _plan_numbers(point: Point) -> dict:
    if point.scene is None or point.problems:
        return {}
    p = make_plan(point.scene, 1)
    return {"rayleigh_fraction_eff": p.rayleigh_fraction, "steps_per_contact": p.steps_per_contact,
            "impact_overlap_fraction": p.impact_overlap_fraction}


def stress_collapse(out: Path, nranks: int = 1, jobs: int | None = None, echo=print,
                    points: list[tuple[str, str, float, dict]] | None = None) -> pd.DataFrame:
    base = tiny_collapse()
    return stress_map(base, points if points is not None else stress_points(base), out, nranks, jobs, echo,
                      "DEM stress map, small collapse (a = 0.5, ~600 beads, T = 2)")


def stress_map(base: dict, spec: list[tuple[str, str, float, dict]], out: Path, nranks: int, jobs: int | None,
               echo, title: str) -> pd.DataFrame:
    """Run the map (points already done are kept), write stress.csv and stress.png."""
    resolved = resolve(base, [p[3] for p in spec], nranks)
    out.mkdir(parents=True, exist_ok=True)
    accepted = [p for p in resolved if not p.problems]
    echo(f"stress map: {len(spec)} points, {len(resolved) - len(accepted)} refused by the preflight")
    statuses = dict(zip([p.key for p in accepted], run_points(accepted, out, nranks, jobs, echo)))
    rows = []
    for (family, label, value, params), point in zip(spec, resolved):
        status = statuses.get(point.key, {})
        row = {"family": family, "setting": label, "value": value, "point": point.key,
               "params": json.dumps(params),
               "preflight": "refused" if point.problems else ("warned" if point.warnings else "accepted"),
               "warnings": "; ".join(point.warnings), **_plan_numbers(point), **classify(point, status)}
        for k in ("final_runout", "final_height_ratio"):
            row[k] = (status.get("summary") or {}).get(k)
        row["wall_time_s"] = status.get("wall_time_s") if isinstance(status.get("wall_time_s"), float) else None
        row["false_accept"] = row["preflight"] != "refused" and row["outcome"] in ("diverged", "failed")
        rows.append(row)
    table = pd.DataFrame(rows)
    table.to_csv(out / "stress.csv", index=False)
    stress_plot(table, out / "stress.png", title)
    return table


def stress_plot(table: pd.DataFrame, path: Path, title: str) -> None:
    """One row per family: where the run stayed stable, diverged, or was refused."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    families = list(dict.fromkeys(table["family"]))
    fig, axes = plt.subplots(len(families), 1, figsize=(7, 1.25 * len(families) + 0.6), squeeze=False)
    style = {"stable": ("o", "tab:green"), "diverged": ("^", "tab:red"), "failed": ("v", "tab:purple"),
             "refused": ("x", "0.4"), "not run": ("s", "0.8")}
    for ax, fam in zip(axes[:, 0], families):
        sub = table[table["family"] == fam].copy()
        combo = fam.startswith("rayleigh_fraction=1") or fam.endswith("model")  # one slot per setting
        if combo:
            sub["value"] = range(len(sub))
            ax.set_xticks(sub["value"], [r.split(", ", 1)[-1] for r in sub["setting"]], fontsize=7)
            ax.set_xlim(-0.5, len(sub) - 0.5)
        for outcome, (marker, color) in style.items():
            s = sub[sub["outcome"] == outcome]
            if len(s):
                ax.scatter(s["value"], [0] * len(s), marker=marker, color=color, s=70, label=outcome)
        warned = sub[sub["preflight"] == "warned"]
        ax.scatter(warned["value"], [0] * len(warned), facecolors="none", edgecolors="orange", s=200,
                   label="preflight warning")
        if fam in ("rayleigh_fraction", "timestep/t_R"):
            ax.axvline(1.0, color="0.5", ls="--", lw=0.8, label="Rayleigh limit (preflight)")
        if fam in ("youngs_modulus", "coupling_interval") or "viscosity" in fam:
            ax.set_xscale("log")
        if fam == "youngs_modulus":
            ax.axvline(5e6, color="tab:purple", ls=":", lw=0.8, label="LIGGGHTS minimum (SI)")
        ax.set_yticks([])
        ax.set_ylabel(fam, rotation=0, ha="right", va="center", fontsize=8)
    handles = {}
    for ax in axes[:, 0]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(l, h)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 0.97))
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=4, fontsize=7)
    fig.savefig(path, dpi=120)
    plt.close(fig)
