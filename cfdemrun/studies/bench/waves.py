"""The impulse-wave law of a column collapsing into water: the preset collapse_into_water over
water depths that span the grains' front Froude number Fr_f, at one depth with lighter grains and
with two more insertion seeds (the scatter the density is judged by), and the same column dry (its
runout). Per point: Fr_f, the leading wave's A / h0 at the first gauge the grains never reach, the
piston bore's A / h0 at that Fr_f, the runout, the water volume, the grains kept and the wall time.
Results: waves_law.csv, waves_law.png, waves_law.json. One point at a time on 2 ranks (honest wall
times), each a sweep point (its own hash directory, resumable).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.families.granular.scene import load_preset
from cfdemrun.post import reference

from ..sweep import RUN, refuse_bad, resolve, run_points, summary_row

DEPTHS = (0.015, 0.025, 0.035, 0.05)  # m: water depth h0 (the column 0.1 m high, 5 cm long)
LIGHT = 1500.0  # kg/m3: the density point, at the second depth (the glass beads' 2500 elsewhere)
SEEDS = (1234, 4321)  # two more insertions of the column at the second depth: the scatter A/h0 is judged by
POINTS = ([{"fluid.water_depth": h, "material.density": 2500.0} for h in DEPTHS]
          + [{"fluid.water_depth": DEPTHS[1], "material.density": LIGHT}]
          + [{"fluid.water_depth": DEPTHS[1], "material.density": 2500.0, "numerics.seed": s} for s in SEEDS])
DRY = {"fluid": None}  # the same column dry: the runout the wet ones must fall short of


def bench_waves(out: Path, nranks: int = 2, echo=print) -> tuple[pd.DataFrame, dict]:
    base = load_preset("collapse_into_water") | {"outputs": {**load_preset("collapse_into_water")["outputs"],
                                                              "vtk": False}}
    wet = resolve(base, POINTS, nranks)
    dry = resolve(base | DRY, [{}], nranks)
    refuse_bad(wet + dry)
    out.mkdir(parents=True, exist_ok=True)
    statuses = run_points(wet + dry, out, nranks, 1, echo)
    rows = []
    for point, status in zip(wet + dry, statuses):
        row = summary_row(point, out / point.key, status)
        summary_file = out / point.key / RUN / "summary.json"
        s = json.loads(summary_file.read_text()) if summary_file.exists() else {}
        w = s.get("waves") or {}
        a = w.get("A_over_h0")
        row |= {"dry": point in dry, "froude_front": w.get("froude_front"), "A_over_h0": a,
                "wave_kind": reference.leading_wave_kind(a) if a is not None else None,
                "A_over_h0_piston_bore": w.get("A_over_h0_piston_bore"),
                "front_speed_m_s": w.get("front_speed_m_s"), "crest_speed_m_s": w.get("crest_speed_m_s"),
                "crest_speed_shallow_water_m_s": w.get("crest_speed_shallow_water_m_s"),
                "water_volume_max_departure": ((s.get("fluid") or {}).get("water_volume") or {})
                .get("max_relative_departure")}
        rows.append(row)
    table = pd.DataFrame(rows)
    table.to_csv(out / "waves_law.csv", index=False)
    info = _verdicts(table)
    (out / "waves_law.json").write_text(json.dumps(info, indent=2))
    waves_law_plot(out / "waves_law.png", table, info)
    return table, info


def _verdicts(table: pd.DataFrame) -> dict:
    done = table[~table["dry"] & (table["state"] == "done")]
    seeded = done["numerics.seed"].notna() if "numerics.seed" in done else pd.Series(False, index=done.index)
    wet = done[~seeded]  # the default insertion
    heavy = wet[wet["material.density"] != LIGHT].sort_values("froude_front")
    light = wet[wet["material.density"] == LIGHT]
    same_depth = heavy[heavy["fluid.water_depth"] == DEPTHS[1]]
    repeats = pd.concat([same_depth, done[seeded]])["A_over_h0"]
    dry = table[table["dry"] & (table["state"] == "done")]
    info = {
        "points": int(len(wet)),
        "A_over_h0_increases_with_froude": bool(np.all(np.diff(heavy["A_over_h0"].to_numpy()) > 0)),
        "A_over_h0_over_piston_bore": [float(v) for v in heavy["A_over_h0"] / heavy["A_over_h0_piston_bore"]],
        "linear_fit": _line(heavy["froude_front"].to_numpy(float), heavy["A_over_h0"].to_numpy(float)),
        "density_change_of_A_over_h0": float(light["A_over_h0"].iloc[0] / same_depth["A_over_h0"].iloc[0] - 1)
        if len(light) and len(same_depth) else None,
        "seed_scatter_of_A_over_h0": {"seeds": int(len(repeats)), "mean": float(repeats.mean()),
                                      "rel_sd": float(repeats.std(ddof=1) / repeats.mean()) if len(repeats) > 1
                                      else None},
        "dry_runout": float(dry["final_runout"].iloc[0]) if len(dry) else None,
        "wet_runouts": [float(v) for v in heavy["final_runout"]],
        "water_volume_max_departure": float(wet["water_volume_max_departure"].max()) if len(wet) else None,
        "grains_kept": bool(table["particles_conserved"].fillna(False).all()),
    }
    return info


def _line(x: np.ndarray, y: np.ndarray) -> dict | None:
    """A / h0 = slope Fr_f + intercept by least squares (the papers' linear law's form), with R^2."""
    if len(x) < 2:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    r2 = 1 - float(residual @ residual) / float(((y - y.mean()) ** 2).sum()) if len(x) > 2 else 1.0
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}


def waves_law_plot(path: Path, table: pd.DataFrame, info: dict) -> None:
    from cfdemrun.post.plots import plt

    done = table[~table["dry"] & (table["state"] == "done")]
    seeded = done["numerics.seed"].notna() if "numerics.seed" in done else pd.Series(False, index=done.index)
    wet = done[~seeded]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    fr = np.linspace(0, max(1.5, float(wet["froude_front"].max()) * 1.1) if len(wet) else 1.5, 100)
    ax.plot(fr, [reference.piston_bore_amplitude(f) for f in fr], "k-", lw=1,
            label="vertical piston, shallow-water bore (Stoker 1957)")
    ax.plot(fr, fr, "k:", lw=1, label="its small-amplitude limit A/h0 = Fr")
    ax.axhline(reference.SOLITARY_LIMIT, color="grey", ls="--", lw=0.8,
               label="highest solitary wave (McCowan 1894): above it a bore")
    if info.get("linear_fit"):
        f = info["linear_fit"]
        span = np.linspace(float(wet["froude_front"].min()), float(wet["froude_front"].max()), 20)
        ax.plot(span, f["slope"] * span + f["intercept"], color="C0", lw=0.8, ls="-.",
                label=f"fit A/h0 = {f['slope']:.2f} Fr_f {f['intercept']:+.2f} (R2 {f['r2']:.3f})")
    for density, marker in ((2500.0, "o"), (LIGHT, "s")):
        pts = wet[wet["material.density"] == density]
        ax.plot(pts["froude_front"], pts["A_over_h0"], marker, ms=7, mfc="none" if density == LIGHT else None,
                label=f"cfdemrun, grains {density:.0f} kg/m3")
        for _, r in pts.iterrows():
            ax.annotate(f"h0 {1e3 * r['fluid.water_depth']:.0f} mm", (r["froude_front"], r["A_over_h0"]),
                        textcoords="offset points", xytext=(5, -10), fontsize=7)
    if seeded.any():
        ax.plot(done[seeded]["froude_front"], done[seeded]["A_over_h0"], "+", ms=8, color="C0",
                label=f"other insertion seeds, h0 {1e3 * DEPTHS[1]:.0f} mm")
    ax.set_xlabel(r"$Fr_f = v_f / \sqrt{g h_0}$ (grains' front)")
    ax.set_ylabel(r"$A / h_0$ (leading wave)")
    ax.grid(alpha=0.3)
    ax.set_ylim(0, 2.2)
    ax.legend(fontsize=6.5, loc="upper left")
    ax.set_title("dry column (a = 2, 2 mm beads) collapsing into water", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
