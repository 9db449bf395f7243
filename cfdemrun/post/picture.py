"""A run as ParaView would show it, drawn off-screen with pyvista: the particles coloured by
speed at one time and, for a submerged run, the water surface (alpha.water = 0.5) of the fluid
fields written nearest to it. Reads what every run leaves: particles.pvd (or vtk/*.vtp) and
cfd/case.foam."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from cfdemrun.errors import SceneError
from cfdemrun.io.vtk import read_series


def _snapshots(run: Path) -> dict[float, Path]:
    """vtp files by time [s] from particles.pvd; a run written before it had one: from the file names (T)."""
    if (run / "particles.pvd").exists():
        return read_series(run / "particles.pvd")
    plan = run / "plan.json"
    t_unit = json.loads(plan.read_text())["time_unit"] if plan.exists() else 1.0
    return {float(p.stem.split("_T")[1]) * t_unit: p for p in sorted((run / "vtk").glob("particles_T*.vtp"))}


def picture(run: Path, T: float | None, png: Path, width: int = 1600, height: int = 600) -> Path:
    """PNG of the run at the snapshot nearest to T (in units of the run's time scale; None: the last)."""
    try:
        import pyvista as pv
    except ImportError:
        raise SceneError(["picture: needs pyvista (pip install 'cfdemrun[post]')"]) from None

    run = Path(run)
    plan_file = run / "plan.json"
    if not plan_file.exists():
        raise SceneError([f"picture: {run} holds no cfdemrun run (no plan.json)"])
    t_unit = json.loads(plan_file.read_text())["time_unit"]
    snaps = _snapshots(run)
    if not snaps:
        raise SceneError([f"picture: {run} has no particle snapshots (outputs.vtk was false?)"])
    t = max(snaps) if T is None else min(snaps, key=lambda s: abs(s - T * t_unit))
    grains = pv.read(snaps[t])
    grains["speed [m/s]"] = np.linalg.norm(grains["velocity"], axis=1)

    pv.OFF_SCREEN = True
    # without a display VTK falls back to off-screen rendering and says so on stderr: quiet it
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    plotter = pv.Plotter(off_screen=True, window_size=(width, height))
    plotter.set_background("white")
    plotter.add_mesh(grains.glyph(geom=pv.Sphere(radius=1.0, theta_resolution=8, phi_resolution=8),
                                  scale="radius", orient=False),
                     scalars="speed [m/s]", cmap="viridis", clim=(0.0, max(1e-3, float(grains["speed [m/s]"].max()))),
                     scalar_bar_args={"title": "grain speed [m/s]", "color": "black"})
    plotter.view_xz()
    foam = run / "cfd" / "case.foam"
    title = f"T = {t / t_unit:.2f}"
    if foam.exists():
        reader = pv.POpenFOAMReader(str(foam))
        written = list(reader.time_values)
        reader.set_active_time_value(min(written, key=lambda s: abs(s - t)))
        fluid = reader.read()["internalMesh"]
        # the slab's far face, water blue and air white, behind the grains; the surface a line on it
        cam = np.array(plotter.camera.position) - np.array(plotter.camera.focal_point)
        lo, hi = fluid.bounds[2], fluid.bounds[3]
        y_far = lo + 1e-6 * (hi - lo) if cam[1] > 0 else hi - 1e-6 * (hi - lo)
        face = fluid.slice(normal="y", origin=(0.0, y_far, 0.0)).cell_data_to_point_data()
        plotter.add_mesh(face, scalars="alpha.water", cmap=["white", "#cfe3ff"], clim=(0.0, 1.0),
                         show_scalar_bar=False, lighting=False)
        surface = face.contour([0.5], scalars="alpha.water")
        if surface.n_points:
            plotter.add_mesh(surface, color="#1f5fbf", line_width=3)
        title += f", water at t = {reader.active_time_value:.3f} s"
    plotter.add_text(title, color="black", font_size=12)
    plotter.view_xz()
    plotter.enable_parallel_projection()
    plotter.reset_camera()
    plotter.camera.zoom(1.7)
    png.parent.mkdir(parents=True, exist_ok=True)
    plotter.screenshot(str(png))
    plotter.close()
    return png
