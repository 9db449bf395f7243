"""What a study's points are doing while they run: one line per point (state, stage, simulated
time, ETA of its stage) and an overall count, live on a terminal, and the same lines appended to
<study>/progress.log (elsewhere, e.g. in CI, a block every 30 s and at every change of state).

A point's worker points $CFDEMRUN_PROGRESS_FILE at <point>/progress.json, where the engines'
progress bars write their stage's progress (cfdemrun.engines.process.Progress)."""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

PROGRESS = "progress.json"
LOG = "progress.log"


def point_line(name: str, state: str, point_dir: Path) -> str:
    if state != "running":
        return f"{name}  {state}"
    try:
        p = json.loads((point_dir / PROGRESS).read_text())
    except (OSError, ValueError):
        return f"{name}  running (starting)"
    sim = f", t = {p['sim_s']:.4g} / {p['end_s']:.4g} s" if p.get("sim_s") is not None else ""
    eta = f", ETA {p['eta_s']:.0f} s" if p.get("eta_s") is not None else ""
    return f"{name}  running: {p['stage']} {100 * p['fraction']:.0f} %{sim}{eta}"


class StudyProgress:
    """Shows the points' lines; refresh() as often as wanted, close() at the end."""

    def __init__(self, out: Path, dirs: list[Path], every_s: float = 30.0):
        self.out, self.dirs, self.every_s = out, dirs, every_s
        self.tty = sys.stderr.isatty()
        self.last_states: dict[Path, str] = {}
        self.last_block = -1e9
        self.start = time.monotonic()
        self.live = None
        if self.tty:
            from rich.live import Live

            self.live = Live("", refresh_per_second=1, transient=False)
            self.live.start()

    def refresh(self, states: dict[Path, str]) -> None:
        lines = [point_line(d.name, states.get(d, "pending"), d) for d in self.dirs]
        finished = sum(states.get(d) in ("done", "failed", "refused", "stale") for d in self.dirs)
        n = len(self.dirs)
        bar = "#" * round(20 * finished / n) + "." * (20 - round(20 * finished / n)) if n else ""
        head = (f"[{bar}] {finished} of {n} point(s) finished, "
                f"{sum(states.get(d) == 'running' for d in self.dirs)} running, "
                f"{time.monotonic() - self.start:.0f} s")
        block = "\n".join([head, *("  " + line for line in lines)])
        now = time.monotonic()
        changed = states != self.last_states
        if self.live is not None:
            self.live.update(block)
        elif changed or now - self.last_block >= self.every_s:
            print(block, file=sys.stderr, flush=True)
        if changed or now - self.last_block >= self.every_s:
            with open(self.out / LOG, "a") as log:
                log.write(time.strftime("%Y-%m-%d %H:%M:%S ") + block + "\n")
            self.last_block = now
        self.last_states = dict(states)

    def close(self) -> None:
        if self.live is not None:
            self.live.stop()
