"""The bead scenes' plan: mesh, steps, exchanges and processor grids, decided before launch."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from cfdemrun.disk import OutputSize, human
from cfdemrun.errors import SceneError

from .scene import BeadScene, SuspensionScene

# The cost model of estimated_wall_s, measured on the 2-core reference machine (Dec 2026): on one
# core cfdemSolverVOF costs 2.1e-6 s per cell and CFD step and 1.3e-6 s per particle and DEM step,
# plus ~1 s to start (the default bead, 8,192 cells, 2,000 CFD steps: 35.0 s; the suspension,
# 1,024 cells, 3,000 CFD steps, 200 beads x 60,000 DEM steps: 22.6 s; the bead to 0.05 s: 9.9 s).
# 2 ranks: the bead to 0.05 s in 6.6 s, 0.74 of twice one core's rate; the suspension, 1,024 cells,
# gains almost nothing (7.5 -> 7.1 s to 0.1 s).
CELL_STEP_S = 2.1e-6
PARTICLE_STEP_S = 1.3e-6
STARTUP_S = 1.0
PARALLEL_EFFICIENCY = 0.74

# What a run writes, measured with du -sb (Dec 2026) on the bead to 0.05 s (8,192 cells, 3.96 MB),
# the suspension (1,024 cells, 200 beads, 0.3 s: 5.40 MB) and the fluidised bed (3,456 cells,
# 1,300 beads, 0.56 s: 15.5 MB): one write of the fields 1.10 MB / 8,192, 162 kB / 1,024 and
# 480 kB / 3,456 cells; the mesh 1.06 MB / 8,192 and 136 kB / 1,024 cells; the solver's log 654 to
# 1,190 bytes per CFD step; LIGGGHTS' log 312 bytes and the particles' track or statistics 47 to
# 96 bytes per exchange. The estimate: 8.1, 6.7 and 19.1 MB (5.4 MB measured of 14.9 for the bead
# on 2 ranks, whose processor directories keep every time).
FIELD_BYTES_PER_CELL = 170
MESH_BYTES_PER_CELL = 150
LOG_BYTES_PER_CFD_STEP = 1300
BYTES_PER_EXCHANGE = 470
FIXED_BYTES = 400e3  # scene, plan, dictionaries, tables and figures


@dataclass
class BeadPlan:
    engines: list[str]
    np: int
    cells: tuple[int, int, int]
    n_cells: int
    cell: float
    dt_dem: float
    dt_cfd: float
    exchange_dt: float
    dem_steps: int
    cfd_steps: int
    particles: int
    cfd_grid: list[int]
    dem_grid: list[int]
    end_time: float
    write_interval: float
    models: dict

    def to_dict(self) -> dict:
        return asdict(self)

    def estimated_wall_s(self) -> float:
        work = self.n_cells * self.cfd_steps * CELL_STEP_S + self.particles * self.dem_steps * PARTICLE_STEP_S
        return STARTUP_S + work / (self.np * (PARALLEL_EFFICIENCY if self.np > 1 else 1.0))

    def output_size(self) -> OutputSize:
        """What the run writes at most [bytes]: the fields at every write and at the end (twice
        on more than one rank: the processor directories and the reconstructed times), the mesh,
        the logs and the particles' track, by the sizes measured above."""
        copies = 2 if self.np > 1 else 1
        write = self.n_cells * FIELD_BYTES_PER_CELL
        writes = math.ceil(self.end_time / self.write_interval) + 2
        exchanges = self.end_time / self.exchange_dt
        total = (writes * write * copies + self.n_cells * MESH_BYTES_PER_CELL * copies
                 + self.cfd_steps * LOG_BYTES_PER_CFD_STEP + exchanges * BYTES_PER_EXCHANGE + FIXED_BYTES)
        return OutputSize(total, write)

    def rows(self) -> list[tuple[str, str]]:
        """The plan as a person reads it: one (label, text) row per decision."""
        wall = self.estimated_wall_s()
        size = self.output_size()
        return [
            ("engines", "cfdemSolverVOF (OpenFOAM VOF coupled to LIGGGHTS)"),
            ("particles", f"{self.particles:,}"),
            ("fluid mesh", f"{' x '.join(map(str, self.cells))} = {self.n_cells:,} cells of {1e3 * self.cell:g} mm "
                           f"on {'x'.join(map(str, self.cfd_grid))} ranks"),
            ("steps", f"to {self.end_time:g} s: {self.dem_steps:,} DEM steps of {self.dt_dem:.3g} s, "
                      f"{self.cfd_steps:,} CFD steps of {self.dt_cfd:.3g} s, an exchange every {self.exchange_dt:.3g} s"),
            ("models", ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in self.models.items())),
            ("outputs", f"fields every {self.write_interval:g} s, the particles' track every exchange"),
            ("disk", f"~{human(size.total)} written at most; {human(size.reserve)} kept free"),
            ("wall time", f"~{wall:.0f} s on a machine like the 2-core reference one" if wall < 120
             else f"~{wall / 60:.0f} min on a machine like the 2-core reference one"),
        ]


def grids(scene: BeadScene, nranks: int) -> tuple[list[int], list[int]]:
    """CFD and DEM split the box the same way. The bead: slabs along z. The suspension: slabs along
    x, since a z boundary through the suspension layer left insert/pack (all_in, a share per rank)
    175 of 200 beads on 2 ranks."""
    grid = [nranks, 1, 1] if isinstance(scene, SuspensionScene) else [1, 1, nranks]
    return grid, list(grid)


def make_plan(scene: BeadScene, nranks: int = 1) -> BeadPlan:
    cfd_grid, dem_grid = grids(scene, nranks)
    cells = scene.cells
    thin = [axis for axis, n, parts in zip("xyz", cells, cfd_grid) if n < parts]
    if thin:
        raise SceneError([f"np: {nranks} ranks cut {', '.join(thin)} into slabs thinner than a cell "
                          f"(cells {cells}); use at most {min(c for c, p in zip(cells, cfd_grid) if p > 1)}"])
    dem_steps = int(round(scene.end_time / scene.dt_dem))
    return BeadPlan(
        engines=["dem", "cfd"],
        np=nranks,
        cells=cells,
        n_cells=math.prod(cells),
        cell=scene.cell,
        dt_dem=scene.dt_dem,
        dt_cfd=scene.dt_cfd,
        exchange_dt=scene.coupling_interval * scene.dt_dem,
        dem_steps=dem_steps,
        cfd_steps=int(math.ceil(scene.end_time / scene.dt_cfd)),
        particles=getattr(scene, "n_particles", 1),
        cfd_grid=cfd_grid,
        dem_grid=dem_grid,
        end_time=scene.end_time,
        write_interval=scene.write_interval,
        models={"void_fraction": scene.void_fraction_model, "drag": scene.drag_model,
                "drag_form": "face" if scene.face_drag else "cell",
                "coupling": "two-way" if scene.two_way else "one-way"},
    )
