"""The numerical error of a run's headline numbers, from the error budget measured for its settings.

`cfdemrun bench error_budget <scene>` writes record.json: for each headline number the seeds' mean
and the numerical error (root sum of squares of the seeds' scatter and of each refined
discretisation's shift), measured on the small scene, and the settings it was measured at. A copy
in budgets/ is what a run's summary.json quotes, as a relative error, when the run's settings are
those: the budget says nothing of another cell, CFD step, coupling, DEM step, averaging, drag form,
liquid, friction, packing or kind of scene.
"""
from __future__ import annotations

import json
from pathlib import Path

from .fluid_plan import coupling_interval
from .plan import dem_timestep
from .scene import Scene

BUDGETS = Path(__file__).with_name("budgets")
# What a budget holds fixed: the settings its rows vary, the liquid, the grains' contacts and packing,
# and the kind of scene
COVERED = ("geometry.kind", "fluid.water_x", "fluid.water_viscosity", "fluid.face_drag", "fluid.cell",
           "fluid.coupling_interval", "fluid.exchanges_per_cfd_step", "numerics.rayleigh_fraction",
           "fluid.averaging_length", "fluid.void_fraction_model", "geometry.width", "fluid.drag",
           "material.friction_particle", "material.friction_wall", "material.rolling_friction",
           "material.rolling_model", "numerics.packing", "numerics.settle_friction",
           "numerics.settle_rolling_friction")


def setting(scene: Scene, dotted: str):
    """A scene's value at a dotted key, as JSON writes it (a tuple as a list); an 'auto' coupling interval as
    the DEM steps it comes to (a budget measures DEM steps, and 'auto' is 10 of them in water)."""
    value = scene
    for part in dotted.split("."):
        value = getattr(value, part)
    if dotted == "fluid.coupling_interval" and value == "auto":
        return coupling_interval(scene, dem_timestep(scene))
    return list(value) if isinstance(value, tuple) else value


def settings(scene: Scene) -> dict:
    return {key: setting(scene, key) for key in COVERED}


def numerical_error(scene: Scene, budgets: Path = BUDGETS) -> dict:
    """{number: {relative, largest_part}, ..., "budget": where from} for a coupled scene whose
    settings a budget covers; else {"budget": None, "why": the closest budget's first differing
    setting, or that none was measured}."""
    here = settings(scene)
    closest = None
    for path in sorted(budgets.glob("*.json")):
        record = json.loads(path.read_text())
        differ = [k for k in COVERED if record["settings"].get(k) != here[k]]
        if not differ:  # relative: the budget's own means are the small scene's
            return {**{k: {"relative": v["relative"], "largest_part": v["largest_part"]}
                       for k, v in record["numbers"].items()},
                    "budget": f"{record['source']} ({record['measured']})"}
        if closest is None or len(differ) < len(closest[1]):
            closest = (record, differ)
    if closest is None:
        return {"budget": None, "why": "no error budget has been measured"}
    record, differ = closest
    k = differ[0]
    return {"budget": None, "why": f"the budget of {record['preset']} holds {k} = {record['settings'].get(k)!r}, "
                                   f"here {here[k]!r}" + (f" (and {len(differ) - 1} more)" if len(differ) > 1 else "")}
