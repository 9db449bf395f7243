"""Launches engines, streams their logs to files, shows progress and stops a diverging run, a run
whose disk is filling, every engine of a run that is interrupted (Ctrl-C, SIGTERM), and every
engine of a cfdemrun that dies (SIGKILL, the kernel's out-of-memory killer)."""
from __future__ import annotations

import ctypes
import functools
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from cfdemrun import claim, disk
from cfdemrun.errors import EngineKilled, RunError, Terminated, TimeLimit

# The file a study's point reports its engines' progress to (set by the study's worker)
PROGRESS_FILE = "CFDEMRUN_PROGRESS_FILE"
THERMO = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s*$")
# Seconds an interrupted engine has to stop on SIGTERM (mpirun passes it to its ranks) before
# whatever is left of it is killed.
GRACE_S = 10.0

PR_SET_PDEATHSIG = 1  # prctl(2): the signal a process gets when the thread that started it ends
try:
    _PRCTL = ctypes.CDLL(None, use_errno=True).prctl  # looked up here: after a fork only the call
except (OSError, AttributeError):  # not Linux: the engines outlive a killed cfdemrun, as before
    _PRCTL = None


def die_with_parent(parent: int, sig: int = signal.SIGTERM) -> None:
    """This process gets sig when its parent (PID parent) ends, however it ends, SIGKILL
    included. Called in an engine's child between fork and exec (the setting survives exec), or
    by a study's worker on itself. mpirun passes the SIGTERM on to its ranks; the solver and
    LIGGGHTS stop on it. A parent already gone (between the fork and this call) ends this
    process at once."""
    if _PRCTL is None:
        return
    _PRCTL(PR_SET_PDEATHSIG, int(sig), 0, 0, 0)
    if os.getppid() != parent:
        os.kill(os.getpid(), sig)


def engine_env() -> dict:
    """Environment for LIGGGHTS/OpenFOAM under OpenMPI, also as root (CI runs as root)."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    # Idle ranks yield the core instead of spinning: concurrent runs on 2 cores stay usable.
    env.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    return env


def mpi_command(nranks: int, argv: list[str]) -> list[str]:
    """mpirun with unbound ranks (concurrent runs must not pile onto one core).

    stdbuf keeps the engine's output line-buffered: LIGGGHTS otherwise loses its last
    lines, the error message included, when MPI aborts.
    """
    return ["mpirun", "-np", str(nranks), "--bind-to", "none", "stdbuf", "-oL", "-eL", *argv]


@dataclass
class Thermo:
    step: int
    atoms: int
    kinetic_energy: float


class Watch:
    """Checks on thermo lines that stop a run: NaN, runaway kinetic energy, lost particles."""

    def __init__(self, max_kinetic_energy: float, atoms: int | None = None):
        self.max_kinetic_energy = max_kinetic_energy
        self.atoms = atoms

    def check(self, t: Thermo) -> str | None:
        if not math.isfinite(t.kinetic_energy):
            return f"kinetic energy is {t.kinetic_energy} at step {t.step} (numerical blow-up)"
        if t.kinetic_energy > self.max_kinetic_energy:
            return (f"kinetic energy {t.kinetic_energy:.3g} J at step {t.step} exceeds the potential energy "
                    f"available to the grains ({self.max_kinetic_energy:.3g} J): the DEM diverged")
        if self.atoms is not None and t.atoms not in (0, self.atoms):
            return f"particle count changed from {self.atoms} to {t.atoms} at step {t.step}"
        return None


def parse_thermo(line: str) -> Thermo | None:
    m = THERMO.match(line)
    if not m:
        return None
    try:
        return Thermo(int(m.group(1)), int(m.group(2)), float(m.group(3)))
    except ValueError:
        return None


class ThermoTail:
    """Follows the LIGGGHTS log that a coupled solver writes beside its own and applies a Watch
    to the thermo lines added since the last look: LIGGGHTS prints one after every coupling
    step, so a DEM blow-up inside a coupled run is caught within one coupling interval."""

    def __init__(self, log: Path, watch: Watch):
        self.log, self.watch = log, watch
        self._file = None
        self._partial = ""

    def check(self) -> str | None:
        if self._file is None:
            if not self.log.exists():
                return None
            self._file = open(self.log, errors="replace")
        lines = (self._partial + self._file.read()).split("\n")
        self._partial = lines.pop()
        for line in lines:
            t = parse_thermo(line)
            reason = self.watch.check(t) if t else None
            if reason:
                return f"{reason}; DEM log: {self.log}"
        return None

    def close(self) -> None:
        if self._file:
            self._file.close()


def run_engine(
    argv: list[str],
    cwd: Path,
    log: Path,
    label: str,
    total_steps: int,
    first_step: int = 0,
    watch: Watch | None = None,
    on_line: Callable[[str], str | None] | None = None,
    show_progress: bool = True,
    seconds_per_step: float | None = None,
) -> float:
    """Run one engine process to completion; returns its wall time in seconds.

    on_line sees every log line; a string it returns stops the run with that reason.
    """
    if shutil.which(argv[0]) is None:
        raise RunError(f"{label}: '{argv[0]}' is not installed; run 'make setup' (or 'cfdemrun doctor')")
    start = time.monotonic()
    room = disk.Watch(cwd)
    with open(log, "w") as out:
        # the engine holds its run's claim too (cfdemrun.claim.held_fds), and ends with this process
        proc = subprocess.Popen(argv, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=engine_env(),
                                start_new_session=True, pass_fds=claim.held_fds(),
                                preexec_fn=functools.partial(die_with_parent, os.getpid()))
    bar = None
    reason = None
    try:
        bar = Progress(label, total_steps, show_progress, seconds_per_step)
        with open(log, errors="replace") as f:  # MPI aborts can leave stray bytes
            # readline returns the part of a line written so far: it waits in `partial` for
            # its end, so that a hook never sees half a line ("... restart written at step
            # 22" of step 2268, a thermo line cut inside its kinetic energy)
            partial = ""
            while True:
                piece = f.readline()
                if piece.endswith("\n"):
                    line, partial = partial + piece, ""
                    reason = room.check() or _handle(line, watch, bar, first_step, on_line)
                    if reason:
                        _kill(proc)
                        break
                    continue
                partial += piece
                if proc.poll() is not None:
                    for extra in (partial + f.read()).splitlines():
                        reason = reason or _handle(extra, watch, bar, first_step, on_line)
                    break
                reason = room.check()
                if reason:
                    _kill(proc)
                    break
                time.sleep(0.2)
    except BaseException:
        # Ctrl-C, SIGTERM (Terminated), or an error of our own (a full disk under the progress
        # file): no engine outlives its run
        _kill(proc)
        if bar:
            bar.close()
        raise
    bar.close()
    wall = time.monotonic() - start
    if reason:
        raise RunError(f"{label}: stopped, {reason}; log: {log}")
    if proc.returncode != 0:
        line = _first_error(log)
        killer = _killed_by(proc.returncode, line)
        if killer:
            raise EngineKilled(f"{label}: engine killed by {killer} (exit {proc.returncode}; by another process, "
                               f"or by the kernel for want of memory: dmesg says which): {line}; log: {log}")
        raise RunError(f"{label}: engine failed (exit {proc.returncode}): {line}; log: {log}")
    return wall


# Signals that end an engine from outside; a rank's own crash (SIGSEGV, SIGABRT) is a failure
KILLERS = (signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
_RANK_SIGNAL = re.compile(r"exited on signal (\d+)")


def _killed_by(returncode: int, line: str) -> str | None:
    """The signal's name where one of KILLERS ended the engine (the process itself, or a rank as
    mpirun reports it), else None."""
    m = _RANK_SIGNAL.search(line)
    signum = -returncode if returncode < 0 else int(m[1]) if m else None
    return signal.Signals(signum).name if signum in KILLERS else None


def _handle(line, watch, bar, first_step, on_line):
    """A log line: the hook's stop reason, or the thermo checks' (None: go on)."""
    if on_line:
        reason = on_line(line)
        if reason:
            return reason
    t = parse_thermo(line)
    if t is None:
        return None
    bar.update(t.step - first_step)
    return watch.check(t) if watch else None


def _kill(proc: subprocess.Popen, grace_s: float = GRACE_S) -> None:
    """Stop an engine and every process it started: SIGTERM to its process group and to every
    process of its session, then SIGKILL to whatever is left after the grace period, or at once
    when interrupted again. OpenMPI puts each rank in a process group of its own, so only the
    session (the engine was started in a new one) holds them all."""
    try:
        _signal_group(proc.pid, signal.SIGTERM)
        _signal_session(proc.pid, signal.SIGTERM)
        deadline = time.monotonic() + grace_s
        while time.monotonic() < deadline and (proc.poll() is None or _session(proc.pid)):
            time.sleep(0.05)
    finally:
        _signal_group(proc.pid, signal.SIGKILL)
        _signal_session(proc.pid, signal.SIGKILL)
        proc.wait()


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _signal_session(sid: int, sig: int) -> None:
    for pid in _session(sid):
        try:
            os.kill(pid, sig)
        except (ProcessLookupError, PermissionError):
            pass


def _session(sid: int) -> list[int]:
    """The live processes of session sid (Linux /proc; elsewhere none are found and the process
    group alone is signalled)."""
    pids = []
    try:
        entries = os.listdir("/proc")
    except OSError:
        return pids
    for entry in entries:
        if not entry.isdigit() or int(entry) == sid:
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        # after the name: state, ppid, pgrp, session; a zombie is already gone
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


@contextmanager
def stop_on_sigterm():
    """SIGTERM (kill, a batch system's time-out) and SIGHUP (a closed terminal) raise Terminated
    in the main thread, so that a run stops as on Ctrl-C: its engines stopped, its status
    written, resumable. Inside a Slurm job SIGUSR1, the job's warning before its time limit,
    raises TimeLimit. Outside the main thread (where Python cannot take signals) it does
    nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminate(signum, frame):
        raise TimeLimit(signum) if signum == signal.SIGUSR1 else Terminated(signum)

    signals = [signal.SIGTERM, signal.SIGHUP] + ([signal.SIGUSR1] if os.environ.get("SLURM_JOB_ID") else [])
    old = {sig: signal.signal(sig, terminate) for sig in signals}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _first_error(log: Path) -> str:
    lines = log.read_text(errors="replace").splitlines()
    for line in lines:
        if "Lost atoms" in line:
            return (f"{line.strip()} - particles left the domain: the DEM step is too large for the "
                    "contact stiffness, or a wall leaks")
        if "ERROR" in line or "FOAM FATAL" in line:
            return line.strip()
        if "failed to run command" in line or "command not found" in line:  # stdbuf, mpirun: no such engine
            return line.strip()
    for line in lines:
        if "Segmentation fault" in line or "signal" in line.lower():
            return line.strip()
    return (lines[-1].strip() if lines else "no output")


class Progress:
    """A rich progress bar on a terminal; a line every 10 % elsewhere (CI logs stay readable).

    With seconds_per_step it shows the simulated time against the end time.
    """

    def __init__(self, label: str, total: int, enabled: bool, seconds_per_step: float | None = None):
        self.total, self.label, self.enabled = max(total, 1), label, enabled
        self.dt = seconds_per_step
        self.tty = enabled and sys.stderr.isatty()
        self.next_report = 0.1
        self.start = time.monotonic()
        self.first_frac = None
        if self.tty:
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self.rich = Progress(TextColumn("{task.description}"), BarColumn(),
                                 TextColumn("{task.percentage:>5.1f}%"), TimeRemainingColumn(),
                                 transient=False)
            self.task = self.rich.add_task(label, total=self.total)
            self.rich.start()

    def update(self, done: int) -> None:
        frac = min(max(done / self.total, 0.0), 1.0)
        if self.first_frac is None:
            self.first_frac = frac
            if frac > 0:  # next line at the next tenth it reaches
                self.next_report = math.floor(frac * 10 + 1) / 10
        self._report(frac, done)
        if not self.enabled:
            return
        sim = f"  t = {done * self.dt:.4g} / {self.total * self.dt:.4g} s" if self.dt else ""
        if self.tty:
            self.rich.update(self.task, completed=done, description=self.label + sim)
        elif frac >= self.next_report:
            elapsed = time.monotonic() - self.start
            # a resumed run (or a release's later segment) starts part way: its rate is its own
            ran = frac - self.first_frac
            eta = elapsed * (1 - frac) / ran if ran > 0 else float("nan")
            print(f"  {self.label}: {frac:5.1%}{sim}  elapsed {elapsed:6.0f} s  ETA {eta:6.0f} s",
                  file=sys.stderr, flush=True)
            self.next_report = math.floor(frac * 10 + 1) / 10

    def close(self) -> None:
        if self.tty:
            self.rich.stop()

    def _report(self, frac: float, done: int) -> None:
        """Where $CFDEMRUN_PROGRESS_FILE names a file (a study's point), the stage's progress goes
        there too, at most once a second, for the study to show."""
        path = os.environ.get(PROGRESS_FILE)
        now = time.monotonic()
        if not path or now - getattr(self, "_last_report", -1e9) < 1.0:
            return
        self._last_report = now
        elapsed = now - self.start
        report = {"stage": self.label, "fraction": frac, "elapsed_s": elapsed,
                  "eta_s": elapsed * (1 - frac) / frac if frac > 0 else None,
                  "sim_s": done * self.dt if self.dt else None, "end_s": self.total * self.dt if self.dt else None}
        tmp = Path(path + ".tmp")
        tmp.write_text(json.dumps(report))
        tmp.replace(path)
