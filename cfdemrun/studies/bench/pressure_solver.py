"""The pressure solve of the granular coupled presets where the fluid costs: each to coupled_cost's short
end on its 2 ranks, once for every p_rgh setting (the solver, the last solve's tolerance), one run after
the other, the field's default first (the slides' presets solve to 1e-7): the solver's time, its pressure
phase, and the headline numbers beside the default's. Results: pressure_solver.csv, pressure_solver.json.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.scene import Fluid, build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from .coupled_cost import GRANULAR_END_T, QUIET, RANKS, cost_row

DEFAULT_SETTING = (Fluid.model_fields["pressure_solver"].default, Fluid.model_fields["pressure_tolerance"].default)
# Not the submerged collapse: its pressure is 2.0 s of its solver's 129 s to T = 2 (1.6 %, Dec 24).
PRESETS = ("collapse_into_water", "slide_submerged", "slide_into_water")
SETTINGS = (DEFAULT_SETTING, ("GAMG", 1e-7),
            *[(solver, tolerance) for solver in ("GAMG", "PCG") for tolerance in (1e-8, 1e-6)
              if (solver, tolerance) != DEFAULT_SETTING])


def bench_pressure_solver(out: Path, echo=print) -> tuple[pd.DataFrame, dict]:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for preset in PRESETS:
        end_T = GRANULAR_END_T[preset]
        for solver, tolerance in SETTINGS:
            name = f"{preset}_{solver}_{tolerance:g}"
            echo(f"  {preset} to T = {end_T:g} on {RANKS} ranks, p_rgh by {solver} to {tolerance:g}")
            sets = [f"end_T={end_T}", *QUIET, f"fluid.pressure_solver={solver}",
                    f"fluid.pressure_tolerance={tolerance}"]
            scene = build_scene(apply_sets(load_preset(preset), sets))
            granular.run(scene, out / name, np=RANKS, force=True, progress=False)
            rows.append(cost_row(preset, out / name) | {"pressure_solver": solver, "pressure_tolerance": tolerance})
    table = pd.DataFrame(rows)
    base = table.groupby("preset")["solver_s"].transform("first")  # the field's default ran first
    table["solver_time_ratio"] = table["solver_s"] / base
    table.to_csv(out / "pressure_solver.csv", index=False)
    info = {"ranks": RANKS, "end_T": {p: GRANULAR_END_T[p] for p in PRESETS}, "default_setting": DEFAULT_SETTING,
            "rows": table.to_dict("records")}
    (out / "pressure_solver.json").write_text(json.dumps(info, indent=2, default=str))
    return table, info
