"""Runs the OpenFOAM chain of the dam break: blockMesh, setFields, [decomposePar], interFoam, [reconstructPar].

Each step goes through cfdemrun.runner.run_engine (log file per step). interFoam's log has
no LIGGGHTS thermo lines, so its progress and divergence checks come from SolverWatch,
fed every log line.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

from ..errors import RunError
from ..runner import Progress, mpi_command, run_engine
from .plan import Plan

TIME = re.compile(r"^Time = (\S+)\s*$")
COURANT = re.compile(r"^(?:Interface )?Courant Number mean: (\S+) max: (\S+)")
NAN = re.compile(r"(?i)(?<![a-z])-?nan(?![a-z])")

COURANT_BLOWUP = 20.0  # a max Courant this far above maxCo <= 1 means the step control lost the flow


class SolverWatch:
    """Reads interFoam's log: simulated time for the progress bar; NaN, 'FOAM FATAL' or a
    runaway Courant number stop the run."""

    def __init__(self, end_time: float, label: str, show_progress: bool):
        self.end_time = end_time
        self.time = 0.0
        self.bar = Progress(label, 1000, show_progress, end_time / 1000)

    def check(self, line: str) -> str | None:
        m = TIME.match(line)
        if m:
            try:
                self.time = float(m.group(1))
            except ValueError:
                return f"unreadable time {m.group(1)!r}"
            if not math.isfinite(self.time):
                return f"time is {self.time}"
            self.bar.update(int(1000 * self.time / self.end_time))
            return None
        if "FOAM FATAL" in line:
            return f"'{line.strip()}' at t = {self.time:.6g} s"
        m = COURANT.match(line)
        if m:
            values = [float(v) if not NAN.search(v) else math.nan for v in m.groups()]
            if not all(math.isfinite(v) for v in values):
                return f"Courant number is NaN at t = {self.time:.6g} s (numerical blow-up)"
            if values[1] > COURANT_BLOWUP:
                return f"Courant number {values[1]:.3g} at t = {self.time:.6g} s (numerical blow-up)"
            return None
        if NAN.search(line):
            return f"NaN in the solver output at t = {self.time:.6g} s: '{line.strip()}'"
        return None

    def close(self) -> None:
        self.bar.close()


def _utility(argv: list[str], case: Path, name: str) -> float:
    return run_engine(argv, case, case / f"log.{name}", name, 1, show_progress=False)


def mesh_and_fill(plan: Plan, case: Path) -> dict[str, float]:
    """blockMesh, setFields and (np > 1) decomposePar; wall times in s."""
    walls = {"blockMesh": _utility(["blockMesh"], case, "blockMesh"),
             "setFields": _utility(["setFields"], case, "setFields")}
    if plan.np > 1:
        walls["decomposePar"] = _utility(["decomposePar", "-force"], case, "decomposePar")
    return walls


def solve(plan: Plan, case: Path, show_progress: bool = True) -> float:
    """interFoam to the end time (from the latest written time); wall time in s."""
    argv = mpi_command(plan.np, ["interFoam", "-parallel"]) if plan.np > 1 else ["interFoam"]
    log = case / "log.interFoam"
    if log.exists():
        n = len(list(case.glob("log.interFoam.*"))) + 1
        log.rename(case / f"log.interFoam.{n}")
    watch = SolverWatch(plan.end_time, f"interFoam ({plan.n_cells} cells, np {plan.np})", show_progress)
    try:
        wall = run_engine(argv, case, log, "interFoam", 1, on_line=watch.check, show_progress=False)
    finally:
        watch.close()
    if watch.time < plan.end_time * (1 - 1e-6):
        raise RunError(f"interFoam: ended at t = {watch.time:.6g} s before the end time {plan.end_time:.6g} s; log: {log}")
    return wall


def reconstruct(plan: Plan, case: Path) -> float:
    return _utility(["reconstructPar", "-newTimes"], case, "reconstructPar") if plan.np > 1 else 0.0
