"""Stress map of the coupled solver: the small submerged collapse at the settings that break an
unresolved CFD-DEM run - coupling interval (Courant number, exchange against the grains'
relaxation time), exchanges per CFD step, cell against grain size, void fraction floor, fluid
viscosity, void fraction model - with the preflight's verdict checked against what each accepted
run did."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from cfdemrun.families.granular.scene import load_preset
from cfdemrun.scenefile import deep_merge

from .bench.budget import SMALL
from .stress import stress_map

# The error budget's small submerged collapse (~2.4 k beads, 36 x 16 cells) cut at T = 3, packed to
# the thesis's 0.61 (settled with low friction): a dense bed is the harder case for the coupling.
TINY_SUBMERGED = deep_merge(SMALL["collapse_submerged"], {"end_T": 3.0, "outputs": {"profiles_T": [0.0, 2.0]},
                                              "numerics": {"settle_friction": 0.05}})


def tiny_submerged() -> dict:
    return deep_merge(load_preset("collapse_submerged"), TINY_SUBMERGED)


def coupled_stress_points() -> list[tuple[str, str, float, dict]]:
    """(family, label, value, params), one setting at a time around the preset."""
    pts = []
    for k in (5, 20, 40, 80, 120, 160, 400):
        pts.append(("coupling_interval", f"coupling_interval={k}", k,
                    {"fluid.coupling_interval": k, "fluid.exchanges_per_cfd_step": 1}))
    for k in (2, 4, 8, 12, 16):
        pts.append(("exchanges_per_cfd_step", f"exchanges_per_cfd_step={k}", k,
                    {"fluid.coupling_interval": 10, "fluid.exchanges_per_cfd_step": k}))
    for c in (0.625, 1.0, 1.25, 5.0):
        pts.append(("cell [mm]", f"cell={c:g} mm", c, {"fluid.cell": c * 1e-3}))
    for f in (0.05, 0.3, 0.4, 0.5):
        pts.append(("void_fraction_min", f"void_fraction_min={f}", f, {"fluid.void_fraction_min": f}))
    for mu in (1e-4, 1e-2, 1e-1):  # at the exchange of water ('auto' would shorten it in the viscous liquids)
        pts.append(("water_viscosity [Pa s]", f"water_viscosity={mu:g}", mu,
                    {"fluid.water_viscosity": mu, "fluid.coupling_interval": 10}))
    # the viscous regime: viscosity x CFD step (the value: their product, which sets the pore pressure
    # coupling number at a given packing), dense as the base and loose (settled at the material's
    # friction, ~0.56)
    for mu in (1e-2, 2e-2, 5e-2):
        for ci, k in ((10, 4), (10, 1), (5, 1), (2, 1)):
            dt = ci * k * 1e-5
            pts.append(("viscosity x CFD step [Pa s2]", f"water_viscosity={mu:g}, CFD step {dt:g} s", mu * dt,
                        {"fluid.water_viscosity": mu, "fluid.coupling_interval": ci, "fluid.exchanges_per_cfd_step": k}))
    for mu, ci in ((1e-2, 10), (2e-2, 5), (5e-2, 2)):
        pts.append(("viscosity x CFD step, loose [Pa s2]", f"loose, water_viscosity={mu:g}, CFD step {ci * 1e-5:g} s",
                    mu * ci * 1e-5, {"fluid.water_viscosity": mu, "fluid.coupling_interval": ci,
                                     "fluid.exchanges_per_cfd_step": 1, "numerics.settle_friction": None}))
    for i, c in enumerate((5.0, 2.5, 1.25)):
        pts.append(("void fraction model", f"centre, cell {c:g} mm", i,
                    {"fluid.void_fraction_model": "centre", "fluid.cell": c * 1e-3}))
    return pts


def stress_submerged(out: Path, nranks: int = 1, jobs: int | None = None, echo=print,
                     points: list[tuple[str, str, float, dict]] | None = None) -> pd.DataFrame:
    return stress_map(tiny_submerged(), points if points is not None else coupled_stress_points(), out, nranks,
                      jobs, echo, "CFD-DEM stress map, small submerged collapse (~2.4 k beads, T = 3)")
