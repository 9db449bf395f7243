"""cfdemrun: CFD-DEM simulations of gravity-driven granular flows (LIGGGHTS + OpenFOAM).

Notebook use::

    from cfdemrun import run, scene_from_preset
    result = run(scene_from_preset("collapse", {"material.friction_wall": 0.2}), "runs/pw02", np=2)
    result.runout.plot(x="T", y="runout")
"""
from .api import Result, run
from .errors import RunError, SceneError
from .plan import make_plan
from .scene import Scene, apply_sets, build_scene, load_preset


def scene_from_preset(name: str, overrides: dict | None = None) -> Scene:
    """A preset scene with dotted-key overrides, validated."""
    sets = [f"{k}={v}" for k, v in (overrides or {}).items()]
    return build_scene(apply_sets(load_preset(name), sets))


__all__ = ["Result", "RunError", "Scene", "SceneError", "build_scene", "make_plan", "run", "scene_from_preset"]
