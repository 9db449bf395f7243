"""What the engines' logs and timing files say: log parts set aside by resumed runs, the rest
check, restarts reported complete, the solver's phase timings, peak memory, water volume and the
DEM's thermo lines."""
from __future__ import annotations

import math
import re
from pathlib import Path

AT_REST = re.compile(r"^cfdemrun: at rest at step (\d+)", re.M)


def log_parts(log: Path) -> list[Path]:
    """A log and the parts of it that resumed runs set aside (log.NAME.until_STEP), in the order
    they ran: the parts by step, the current log last."""
    def ran(part: Path) -> float:
        return int(part.name.rsplit("_", 1)[1]) if ".until_" in part.name else math.inf
    return sorted(log.parent.glob(log.name + "*"), key=ran)


def rest_step(log: Path) -> int | None:
    """The DEM step at which the release's rest check (case_templates/liggghts/rest.j2) found the
    mass at rest, from a LIGGGHTS log and its resumed parts; None: not (yet) at rest."""
    steps = [int(s) for part in log_parts(log) for s in AT_REST.findall(part.read_text(errors="replace"))]
    return min(steps) if steps else None


_REST_CHECK = re.compile(r"^cfdemrun: rest check at step (\d+): quiet (\S+) seen (\S+) front (\S+)", re.M)


def rest_state(log: Path, step: int) -> dict | None:
    """The rest check's state after its last check at or before step (events.j2), from a LIGGGHTS
    log and its resumed parts: what a release resumed at step goes on with (rest.j2); None: no
    check yet."""
    # a part that went on past its last restart did work its successor did again: the newest wins
    checks = {int(m[1]): {"quiet": int(float(m[2])), "seen": int(float(m[3])), "front": m[4]}
              for part in log_parts(log) for m in _REST_CHECK.finditer(part.read_text(errors="replace"))}
    done = [s for s in checks if s <= step]
    return checks[max(done)] if done else None


def _solver_log_end(solver_log: Path, size: int = 16384) -> str:
    """The last size bytes of a solver log ('' if absent): its closing lines (timing, memory),
    without reading a release's log of many megabytes whole for each of them."""
    if not solver_log.exists():
        return ""
    with open(solver_log, "rb") as f:
        f.seek(max(0, solver_log.stat().st_size - size))
        return f.read().decode(errors="replace")


_MEMORY = re.compile(r"^Memory: peak resident memory per rank ([0-9.]+) MB max, ([0-9.]+) MB mean", re.M)


def peak_memory(solver_log: Path) -> dict:
    """The ranks' peak resident memory [MB], from the solver log's last lines (NaN if absent)."""
    m = _MEMORY.search(_solver_log_end(solver_log))
    return {"rss_max_MB": float(m[1]) if m else math.nan, "rss_mean_MB": float(m[2]) if m else math.nan}


_OVER_RANKS = re.compile(r"^Timing over the ranks: (.*) \(s, most/mean over (\d+) rank\(s\)", re.M)


def rank_timing(solver_log: Path) -> dict:
    """Each solver phase's seconds, most and mean over the ranks, from the solver log's last lines
    ({} if absent): {"ranks": n, "DEM": {"most_s": .., "mean_s": ..}, ...}. Their agreement says
    whether the phase shares of timing.dat (the master rank's) are the ranks' own work."""
    m = _OVER_RANKS.search(_solver_log_end(solver_log))
    if not m:
        return {}
    words = m[1].split()
    phases = {name: dict(zip(("most_s", "mean_s"), map(float, pair.split("/"))))
              for name, pair in zip(words[::2], words[1::2])}
    return {"ranks": int(m[2])} | phases


def read_timing(case_dir: Path) -> dict:
    """Last line of postProcessing/timing.dat: seconds and share per solver phase."""
    path = case_dir / "postProcessing" / "timing.dat"
    lines = [l for l in path.read_text().splitlines() if l.strip()]
    names = lines[0].lstrip("#").split()
    values = [float(v) for v in lines[-1].split()]
    return dict(zip(names, values))


def reported_restarts(out: Path, log: Path) -> list[int]:
    """Steps of the release restarts LIGGGHTS reported complete in log (and its earlier parts)
    whose files still exist, newest first."""
    done = {int(s) for old in log_parts(log)
            for s in re.findall(r"cfdemrun: restart written at step (\d+)", old.read_text(errors="replace"))}
    return sorted((s for s in done if (out / "restart" / f"release_{s}.restart").exists()), reverse=True)


def latest_release_restart(out: Path, log: Path) -> int:
    """Step of the newest release restart that LIGGGHTS reported complete (0: none)."""
    return next(iter(reported_restarts(out, log)), 0)


_WATER_VOLUME = re.compile(r"^Water volume sum\(eps alpha1 V\) = (\S+)")


def water_volumes(logs: list[Path]) -> list[float]:
    """sum(eps alpha1 V) [m3] as cfdemSolverVOF prints it - at t = 0, then after every alpha
    solve - over its logs in order (a resumed run's parts first)."""
    return [float(m.group(1)) for log in logs
            for line in log.read_text(errors="replace").splitlines() if (m := _WATER_VOLUME.match(line))]


_THERMO_ROW = re.compile(r"^\s*(\d+)\s+(\d+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*$", re.M)


def thermo_rows(log: Path) -> list[tuple[int, int, float]]:
    """(step, atoms, kinetic energy [J]) of every thermo line of a LIGGGHTS log whose thermo_style
    is `step atoms ke cpu` (case_templates/liggghts/common.j2), in the order written."""
    return [(int(m[1]), int(m[2]), float(m[3])) for m in _THERMO_ROW.finditer(log.read_text(errors="replace"))]
