"""`cfdemrun validate`: cases run against their references, each number with its tolerance band,
pass or fail, and a figure; one report (report.md, report.html, results.csv).

A case that fails for a known, open reason is marked so in the registry (known_failure): it is
still run and reported - first, and in red - never dropped and never given a wider band.

One module per case (named as the case), the shared Check, Case and helpers in checks, the
report in report.
"""
from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd

from cfdemrun.claim import claim
from cfdemrun.errors import SceneError

from .bead_settling import bead_settling
from .checks import CHECKOUT, Case, Check
from .dambreak_lobovsky import dambreak_lobovsky
from .dambreak_volume import dambreak_volume
from .dem_contact import dem_contact
from .dry_collapse import dry_collapse
from .dry_slide import dry_slide
from .fluidisation import ergun, fluidisation, wen_yu_umf
from .heap_at_rest import heap_at_rest
from .hindered_settling import hindered_settling
from .impulse_slide import impulse_slide
from .impulse_wave import impulse_wave
from .loose_dense import loose_dense
from .report import _write_reports, earlier_rows, run_stamp
from .static_bed import static_bed
from .still_water import still_water
from .submerged_collapse import submerged_collapse
from .submerged_conservation import submerged_conservation
from .submerged_slide import submerged_slide

__all__ = ["CHECKOUT", "REGISTRY", "Case", "Check", "ergun", "validate", "wen_yu_umf"]


REGISTRY = [
    Case("dem_contact", "DEM contact: two beads head on, restitution and contact time against Hertz", dem_contact),
    Case("bead_settling", "one bead from air into water: entry, terminal velocity, height and velocity histories, "
         "both drag laws", bead_settling),
    Case("dry_collapse", "dry collapse (LIGGGHTS) until at rest: runout, height, flank angle and duration "
         "against the published laws", dry_collapse),
    Case("dry_slide", "dry slide (LIGGGHTS) until at rest: runout curve and its regimes against the thesis",
         dry_slide, quick=False),
    Case("heap_at_rest", "a settled column held 1 s behind its gate (LIGGGHTS), in each rolling resistance model: "
         "the grains at rest and not creeping", heap_at_rest, quick=False),
    Case("hindered_settling", "hindered settling (cfdemSolverVOF): a suspension's speed at several solid fractions "
         "against the force model and Richardson-Zaki", hindered_settling),
    Case("fluidisation", "fluidisation (cfdemSolverVOF): pressure drop through a bed against Ergun and its weight, "
         "u_mf against Ergun and Wen-Yu", fluidisation, quick=False),
    Case("still_water", "still water over a settled bed (cfdemSolverVOF): no spurious currents, beads and water kept",
         still_water),
    Case("dambreak_lobovsky", "dam break (interFoam, 5 mm cells): wall pressure and water levels against "
         "Lobovsky et al. 2014", dambreak_lobovsky, quick=False),
    Case("dambreak_volume", "dam break (interFoam): the water volume over the run", dambreak_volume),
    Case("submerged_collapse", "submerged collapse (cfdemSolverVOF) and the same column dry, until at rest: "
         "runout against the published law and the dry one, time of rest", submerged_collapse, quick=False),
    Case("submerged_slide", "submerged slide (cfdemSolverVOF) and the same slide dry, until at rest: runout "
         "against the dry one, time of rest, regime", submerged_slide, quick=False),
    Case("static_bed", "a packed column held under still water (cfdemSolverVOF) on 5 mm cells and filling a closed "
         "box: grains and water at rest, hydrostatic pore pressure, both kept", static_bed, quick=False),
    Case("loose_dense", "a loose and a dense column in a liquid of 20 mPa s (cfdemSolverVOF) and dry: runout and "
         "the floor's excess pore pressure against Rondon et al. 2011", loose_dense, quick=False),
    Case("submerged_conservation", "submerged collapse (cfdemSolverVOF): grains and water volume kept, its regime "
         "numbers",
         submerged_conservation),
    Case("impulse_wave", "a dry column collapsing into water (cfdemSolverVOF): the leading wave's speed and A/h0 "
         "against shallow-water theory, water and grains kept; --full over 4 depths and lighter grains, against the "
         "column dry", impulse_wave),
    Case("impulse_slide", "granular slides into water (cfdemSolverVOF) inside the impulse product laws' range: the "
         "largest crest and wave height, where it stands and the wave type against Heller & Hager", impulse_slide,
         quick=False),
]


# ---- the report -----------------------------------------------------------------------------------
def validate(out: Path, quick: bool = True, echo=print, cases: tuple[str, ...] = ()) -> pd.DataFrame:
    """Every case into out (one directory each), held for the whole report: a second validate
    into the same out is refused (each case's runs hold their own directories as well).

    cases: only these, by name; their rows replace theirs in out's results.csv and the other
    cases' rows are kept, each row with the run that made it (a full report in pieces, where
    one sitting is too long, or one case again after a change)."""
    out = Path(out)
    chosen = _chosen(cases, quick)
    with claim(out):
        return _validate(out, quick, echo, chosen, merge=bool(cases))


def _chosen(names: tuple[str, ...], quick: bool) -> list[Case]:
    if not names:
        return [case for case in REGISTRY if case.quick or not quick]
    by_name = {case.name: case for case in REGISTRY}
    problems = [f"--case: unknown case {name!r}; the cases: {', '.join(by_name)}" for name in names
                if name not in by_name]
    problems += [f"--case: {name} is run by --full only" for name in names
                 if name in by_name and quick and not by_name[name].quick]
    if problems:
        raise SceneError(problems)
    return [case for case in REGISTRY if case.name in names]


def _validate(out: Path, quick: bool, echo, chosen: list[Case], merge: bool) -> pd.DataFrame:
    checks: list[Check] = []
    for case in REGISTRY:
        if case not in chosen:
            if quick and not case.quick:
                echo(f"  {case.name}: --full only")
            continue
        t0 = time.monotonic()
        echo(f"  {case.name}: {case.what}")
        found = case.run(out / case.name, quick)
        for c in found:
            c.figure = f"{case.name}/{c.figure}" if c.figure else ""
        checks += found
        echo(f"  {case.name}: {sum(c.passed for c in found)} of {len(found)} checks pass "
             f"({time.monotonic() - t0:.0f} s)")
    stamp = run_stamp(quick)
    table = pd.DataFrame([asdict(c) | {"passed": c.passed, "run": stamp} for c in checks])
    if merge:
        others = {case.name for case in REGISTRY if case not in chosen}
        table = pd.concat([earlier_rows(out, others), table], ignore_index=True)
    # failures first: known ones, then the rest
    table["order"] = np.where(~table["passed"], np.where(table["known_failure"] != "", 0, 1), 2)
    table = table.sort_values(["order", "case"], kind="stable").drop(columns="order")
    table.to_csv(out / "results.csv", index=False)
    _write_reports(out, table, [case for case in REGISTRY if case.name not in set(table["case"])])
    return table
