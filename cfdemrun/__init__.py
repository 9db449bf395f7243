"""cfdemrun: CFD-DEM simulations of gravity-driven granular flows (LIGGGHTS + OpenFOAM).

Notebook use::

    from cfdemrun import run, scene_from_preset
    result = run(scene_from_preset("collapse", {"material.friction_wall": 0.2}), "runs/pw02", np=2)
    result.runout.plot(x="T", y="runout")

The names below are loaded when first used: importing the package (as every command does) costs
no pandas, matplotlib or scipy, so a command that is refused (a run directory held by another
run) answers at once.
"""
from __future__ import annotations

import importlib

_NAMES = {
    "RunError": "cfdemrun.errors", "SceneError": "cfdemrun.errors",
    "make_plan": "cfdemrun.families.granular.plan",
    "Scene": "cfdemrun.families.granular.scene", "build_scene": "cfdemrun.families.granular.scene",
    "load_preset": "cfdemrun.families.granular.scene",
    "run": "cfdemrun.families.granular.stages",
    "Result": "cfdemrun.rundir",
    "apply_sets": "cfdemrun.scenefile",
}


def scene_from_preset(name: str, overrides: dict | None = None):
    """A preset scene with dotted-key overrides, validated."""
    from cfdemrun.families.granular.scene import build_scene, load_preset
    from cfdemrun.scenefile import apply_sets

    sets = [f"{k}={v}" for k, v in (overrides or {}).items()]
    return build_scene(apply_sets(load_preset(name), sets))


def __getattr__(name: str):
    if name in _NAMES:
        return getattr(importlib.import_module(_NAMES[name]), name)
    raise AttributeError(f"module 'cfdemrun' has no attribute {name!r}")


__all__ = ["Result", "RunError", "Scene", "SceneError", "build_scene", "make_plan", "run", "scene_from_preset"]
