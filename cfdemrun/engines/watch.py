"""Watches an OpenFOAM solver's log line by line: simulated time for the progress bar, and
the stop reasons - NaN, 'FOAM FATAL', a runaway Courant number. One check per time step,
so a coupled run is stopped within one coupling interval."""
from __future__ import annotations

import math
import re

from .process import Progress

TIME = re.compile(r"^Time = (\S+)\s*$")
COURANT = re.compile(r"^(?:Interface )?Courant Number mean: (\S+) max: (\S+)")
NAN = re.compile(r"(?i)(?<![a-z])-?nan(?![a-z])")

COURANT_BLOWUP = 20.0  # a max Courant this far above maxCo <= 1 means the step control lost the flow


class FoamLogWatch:
    """Reads an OpenFOAM solver's log (interFoam, cfdemSolverVOF): simulated time for the
    progress bar; NaN, 'FOAM FATAL' or a runaway Courant number stop the run."""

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
