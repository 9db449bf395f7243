"""The bead scenes' OpenFOAM case and LIGGGHTS script, rendered from case_templates/cfdem/settle
(the suspension replaces a few of its files with case_templates/cfdem/suspension's, the fluidised
bed a few more with case_templates/cfdem/fluidise's)."""
from __future__ import annotations

from pathlib import Path

from cfdemrun.physics import G
from cfdemrun.templates import render_templates

from .plan import BeadPlan
from .scene import BeadScene, FluidisedBedScene, SettleScene, SuspensionScene

TEMPLATE_DIRS = {"settle": ["cfdem/settle"], "suspension": ["cfdem/settle", "cfdem/suspension"],
                 "fluidise": ["cfdem/settle", "cfdem/suspension", "cfdem/fluidise"]}
TRAJECTORY = "particle_trajectory.dat"   # settle: t, z, w of the bead (LIGGGHTS fix print)
STATS = "particle_stats.dat"             # suspension: t, n, z_mean, z_max, v_max, vz and count in the layer's middle slab
FLUID_FORCE = "fluid_force.dat"          # fluidised bed: t, the fluid's z force on all the beads [N]


def context(scene: BeadScene, plan: BeadPlan) -> dict:
    """Every value the templates ask for (StrictUndefined: a missing one is an error)."""
    ctx = {
        "box": list(scene.box),
        "cells": list(plan.cells),
        "water_depth": scene.water_depth,
        "end_time": scene.end_time,
        "dt_cfd": scene.dt_cfd,
        "dt_dem": scene.dt_dem,
        "write_interval": scene.write_interval,
        "n_correctors": scene.n_correctors,
        "pressure_solver": scene.pressure_solver,
        "pressure_tolerance": scene.pressure_tolerance,
        "nranks": plan.np,
        "cfd_grid": plan.cfd_grid,
        "dem_grid": plan.dem_grid,
        "water": {"rho": scene.water.rho, "nu": scene.water.nu},
        "air": {"rho": scene.air.rho, "nu": scene.air.nu},
        "sigma": scene.sigma,
        "gravity": G,
        "coupling_interval": scene.coupling_interval,
        "void_fraction_model": scene.void_fraction_model,
        "centre_max_ratio": 0.35,
        "divided_max_ratio": 1.0,
        "smoothing_radius": scene.smoothing_radius,
        "drag_model": scene.drag_model,
        "face_drag": scene.face_drag,
        # a column full of water (the fluidised bed) has no interface: the solver leaves out the phase solve
        "free_surface": scene.water_depth < scene.box[2],
        "void_fraction_min": scene.void_fraction_min,
        "two_way": scene.two_way,
        "skin": scene.diameter,
        "youngs": scene.youngs,
        "poisson": scene.poisson,
        "restitution": scene.restitution,
        "friction": scene.friction,
        "diameter": scene.diameter,
        "density": scene.density,
        "print_every": scene.coupling_interval,
        "thermo_every": 100 * scene.coupling_interval,
    }
    if isinstance(scene, SettleScene):
        ctx |= {"start": [scene.box[0] / 2, scene.box[1] / 2, scene.release_height], "trajectory_file": TRAJECTORY}
    if isinstance(scene, SuspensionScene):
        m = 0.05 * scene.diameter      # all_in insertion: keep beads off the side walls
        ctx |= {
            "n_outer": scene.n_outer,
            "n_particles": scene.n_particles,
            "fill": [m, scene.box[0] - m, m, scene.box[1] - m, scene.fill_z[0], scene.fill_z[1]],
            "seeds": list(scene.seeds),
            "p_ref_point": [scene.cell / 2, scene.cell / 2, scene.box[2] - scene.cell / 2],  # a cell centre in the air
            "stats_file": STATS,
            "mid_z": [scene.fill_z[0] + f * (scene.fill_z[1] - scene.fill_z[0]) for f in (0.4, 0.6)],
            "floor_z": getattr(scene, "grid_z", 0.0),
            "force_file": FLUID_FORCE if isinstance(scene, FluidisedBedScene) else "",
        }
    if isinstance(scene, FluidisedBedScene):
        ctx |= {"inflow": scene.inflow_table(), "probe_every": 1,
                "probes": [list(point) for point in scene.probe_points()]}
    return ctx


def render_case(scene: BeadScene, plan: BeadPlan, out: Path) -> Path:
    """Writes the OpenFOAM case and the LIGGGHTS script into out."""
    return render_templates(TEMPLATE_DIRS[scene.name], context(scene, plan), out)
