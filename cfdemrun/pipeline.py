"""Every scene family behind one interface: which family a scene mapping belongs to, its presets,
build (validate), plan, run, and the headline numbers of its summary. `cfdemrun run` and the
studies (sweep, bench, stress) go through here, so they work for every family alike.

A scene mapping names its family with ``family:`` (granular, dambreak, bead) or through
``preset:`` (a preset belongs to one family); with neither it is a granular scene.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from cfdemrun.errors import SceneError
from cfdemrun.families.bead import stages as bead_stages
from cfdemrun.families.bead.plan import make_plan as bead_plan
from cfdemrun.families.bead.scene import build_scene as bead_scene
from cfdemrun.families.dambreak import stages as dambreak_stages
from cfdemrun.families.dambreak.plan import make_plan as dambreak_plan
from cfdemrun.families.dambreak.scene import build_scene as dambreak_scene
from cfdemrun.families.granular import stages as granular_stages
from cfdemrun.families.granular.plan import make_plan as granular_plan
from cfdemrun.families.granular.scene import build_scene as granular_scene
from cfdemrun.families.granular.scene import load_preset as granular_preset
from cfdemrun.rundir import Result
from cfdemrun.scenefile import coerce_numbers, deep_merge, read_yaml_file


@dataclass(frozen=True)
class Family:
    name: str
    presets: dict[str, Callable[[], dict]]   # preset name -> its scene mapping
    build: Callable[[dict], Any]              # mapping -> validated scene (SceneError otherwise)
    plan: Callable[[Any, int], Any]           # (scene, ranks) -> plan (SceneError when refused)
    run: Callable[..., Result]                # (scene, out, np=, force=, resume=, progress=) -> Result
    headline: tuple[str, ...]                 # dotted keys of summary.json worth a column in a table


FAMILIES = {
    "granular": Family(
        "granular", {name: (lambda n=name: granular_preset(n)) for name in
                     ("collapse", "collapse_submerged", "collapse_into_water", "slide", "slide_submerged",
                      "slide_into_water", "slide_impulse")},
        granular_scene, granular_plan, granular_stages.run,
        ("final_runout", "final_height_ratio", "deposit_angle_deg", "waves.froude_front", "waves.A_over_h0")),
    "dambreak": Family(
        "dambreak", {"dambreak": dict}, dambreak_scene, dambreak_plan, dambreak_stages.run,
        ("pressure.S1.peak_pstar", "pressure.S1.peak_T", "volume.max_rel_error")),
    "bead": Family(
        "bead", {"settle": lambda: {"name": "settle"}, "suspension": lambda: {"name": "suspension"},
                 "fluidise": lambda: {"name": "fluidise"}},
        bead_scene, bead_plan, bead_stages.run,
        ("terminal_velocity_measured_m_s", "terminal_velocity_rel_error", "particles_last",
         "water_volume_rel_change")),
}
PRESETS = {preset: family for family in FAMILIES.values() for preset in family.presets}


def family_of(data: dict) -> tuple[Family, dict]:
    """The family of a scene mapping and the mapping itself, its preset merged in."""
    data = dict(data)
    named, preset = data.pop("family", None), data.pop("preset", None)
    if named is not None and named not in FAMILIES:
        raise SceneError([f"family: {named!r} is not one of {', '.join(FAMILIES)}"])
    if preset is not None and preset not in PRESETS:
        raise SceneError([f"preset: unknown scene {preset!r} (one of {', '.join(PRESETS)})"])
    family = PRESETS[preset] if preset is not None else FAMILIES[named or "granular"]
    if named is not None and family.name != named:
        raise SceneError([f"family: preset {preset!r} is a {family.name} scene, not {named}"])
    return family, deep_merge(family.presets[preset](), data) if preset is not None else data


def load_scene_file(path: str | Path) -> tuple[Family, dict]:
    """A scene file: a full scene, or 'preset: NAME' plus overrides (and 'family:' where needed)."""
    data = read_yaml_file(path, "scene file") or {}
    if not isinstance(data, dict):
        raise SceneError([f"scene file: {path} must hold a mapping of fields"])
    return family_of(coerce_numbers(data))


def headline(family: Family, summary: dict) -> dict:
    """The family's headline numbers of a run's summary (None where a run has no such number)."""
    out = {}
    for key in family.headline:
        value: Any = summary
        for part in key.split("."):
            value = value.get(part) if isinstance(value, dict) else None
        out[key] = value
    return out
