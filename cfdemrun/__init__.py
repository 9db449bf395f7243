"""cfdemrun: CFD-DEM simulations of gravity-driven granular flows (LIGGGHTS + OpenFOAM).

Notebook use::

    from cfdemrun import run, scene_from_preset
    result = run(scene_from_preset("collapse", {"material.friction_wall": 0.2}), "runs/pw02", np=2)
    result.runout.plot(x="T", y="runout")
"""
from cfdemrun.errors import RunError, SceneError
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import Scene, build_scene, load_preset
from cfdemrun.families.granular.stages import run
from cfdemrun.rundir import Result
from cfdemrun.scenefile import apply_sets


def scene_from_preset(name: str, overrides: dict | None = None) -> Scene:
    """A preset scene with dotted-key overrides, validated."""
    sets = [f"{k}={v}" for k, v in (overrides or {}).items()]
    return build_scene(apply_sets(load_preset(name), sets))


__all__ = ["Result", "RunError", "Scene", "SceneError", "build_scene", "make_plan", "run", "scene_from_preset"]
