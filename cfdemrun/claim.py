"""The claim a run holds on its directory, so that no command can write into a live run.

The claim is an exclusive ``flock`` on ``<run>/.claim.json``, taken before anything in the
directory is written or deleted (``--force`` included) and held until the run has written its
report. The file says who holds it: PID, host, command, start time (and the Slurm job, inside
one). The lock belongs to the kernel, so a run that crashes or is killed cannot leave its
directory stuck: the next run finds the lock free and the dead holder's record, and takes the
claim over with a one-line notice. A run that ends (done, failed, interrupted) empties the file.

The file stays inside the directory (``--force`` deletes everything else): deleting it while
another process waits on it would let two runs lock two different files of the same name.
"""
from __future__ import annotations

import errno
import fcntl
import json
import os
import shlex
import socket
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from cfdemrun.errors import SceneError

CLAIM = ".claim.json"
# errno of a file system that has no flock (Lustre mounted without -o flock, some FUSE mounts):
# the claim then goes by the record alone (a live PID on this host, or any record from another).
NO_LOCKS = {errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS, errno.EINVAL}


@dataclass
class Claim:
    """A held claim: the directory, the open lock file and the record found in it when taken
    (the last holder's, a queued Slurm job's; {} for none). ``leave`` is what the file says once
    the claim is released ({}: nothing; a Slurm submission leaves its queued job there)."""

    path: Path
    fd: int
    previous: dict
    leave: dict


_HELD: dict[Path, Claim] = {}  # the claims this process holds: a nested claim of one is the same claim


def held_fds() -> tuple[int, ...]:
    """The lock files of the claims this process holds: an engine started with them (pass_fds)
    holds the claims too, so that engines left running by a killed cfdemrun (SIGKILL, which
    nothing can catch) keep their directory until they end."""
    return tuple(c.fd for c in _HELD.values())


def this_process(**extra) -> dict:
    """The record this process writes into a directory it claims."""
    record = {"pid": os.getpid(), "host": socket.gethostname(), "command": _command(),
              "started": time.strftime("%Y-%m-%d %H:%M:%S"), "started_unix": time.time()}
    if os.environ.get("SLURM_JOB_ID"):
        record["slurm_job"] = os.environ["SLURM_JOB_ID"]
    return record | extra


def describe(record: dict) -> str:
    """'PID 123 on node1 since 2026-12-18 23:20:01 (cfdemrun collapse --out runs/x)', with the
    Slurm job in front where the holder runs in one."""
    if not record.get("pid"):
        return "another process (its record is not written yet)"
    who = f"PID {record['pid']} on {record.get('host', '?')} since {record.get('started', '?')}"
    if record.get("slurm_job"):
        who = f"Slurm job {record['slurm_job']}, {who}"
    command = record.get("command", "")
    return who + (f" ({command[:160]}{'...' if len(command) > 160 else ''})" if command else "")


def recorded(out: Path) -> dict:
    """What out's claim file says, held or not ({} for nothing): a holder, a dead holder, or
    the Slurm job queued into out."""
    try:
        fd = os.open(Path(out) / CLAIM, os.O_RDONLY)
    except OSError:
        return {}
    try:
        return _read(fd)
    finally:
        os.close(fd)


def holder(out: Path) -> dict | None:
    """The record of the process that holds out's claim now, or None when nobody does. Only
    looks: creates and changes nothing."""
    try:
        fd = os.open(Path(out) / CLAIM, os.O_RDONLY)
    except OSError:
        return None  # no claim file, or one this user cannot read: the claim itself will say why
    try:
        return _holder_of(fd)
    finally:
        os.close(fd)


def refuse_if_held(out: Path) -> None:
    """SceneError (exit 2) naming the holder, where a live run holds out."""
    out = Path(out).resolve()
    record = holder(out)
    if record is not None and out not in _HELD:
        raise SceneError([_refusal(out, record)])


def _refusal(out: Path, record: dict) -> str:
    """The line that refuses a command into a held directory."""
    line = f"{out}: being run by {describe(record)}"
    if record.get("pid") and not _alive(record):
        line += "; that cfdemrun is gone, its engines still run and hold the directory until they end"
    return line


@contextmanager
def claim(out: Path, notice=None) -> Iterator[Claim]:
    """Hold out (created if missing) for the block; SceneError naming the holder where another
    live process holds it. A dead holder's claim is taken over: notice (default: a line on
    stderr) tells of it."""
    out = Path(out).resolve()
    if out in _HELD:
        yield _HELD[out]
        return
    fd = _open(out)
    try:
        _lock(fd, out)
        previous = _read(fd)
        if previous.get("pid") and not _same(previous):
            (notice or _notice)(f"notice: {out}: taking over the claim of {describe(previous)}: "
                                "that process is gone")
        try:
            _write(fd, this_process())
        except OSError as exc:  # a full disk: the lock holds all the same, its record stays empty
            if exc.errno not in (errno.ENOSPC, errno.EDQUOT):
                raise
    except BaseException:
        os.close(fd)
        raise
    held = Claim(out, fd, previous, {})
    _HELD[out] = held
    try:
        yield held
    finally:
        del _HELD[out]
        try:
            _write(fd, held.leave)  # emptied (or the queued job's record) while still locked
        except OSError:
            pass  # a full disk: truncating needs no space, so the file is empty at worst
        os.close(fd)  # the lock goes with the last descriptor


def _open(out: Path) -> int:
    try:
        out.mkdir(parents=True, exist_ok=True)
        return os.open(out / CLAIM, os.O_RDWR | os.O_CREAT, 0o644)
    except FileExistsError:
        raise SceneError([f"out: {out} is a file, not a directory"]) from None
    except NotADirectoryError:
        raise SceneError([f"out: {out} lies under a file, not a directory"]) from None
    except OSError as exc:
        if exc.errno in (errno.EROFS, errno.EACCES, errno.EPERM):
            raise SceneError([f"out: {out} is not writable ({os.strerror(exc.errno).lower()})"]) from None
        raise


def _lock(fd: int, out: Path) -> None:
    """The exclusive lock, or SceneError naming the holder. A lock found taken without a record
    is tried again for a moment: its holder is writing its record, or is only looking (holder())."""
    for _ in range(10):
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return
        except BlockingIOError:
            record = _read(fd)
            if record.get("pid"):
                raise SceneError([_refusal(out, record)]) from None
            time.sleep(0.03)
        except OSError as exc:
            if exc.errno not in NO_LOCKS:
                raise
            record = _read(fd)
            if record.get("pid") and _alive(record) and not _same(record):
                raise SceneError([f"{out}: being run by {describe(record)} (this file system has no locks: "
                                  f"remove {out / CLAIM} if that run is gone)"]) from None
            return
    raise SceneError([_refusal(out, {})])


def _holder_of(fd: int) -> dict | None:
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        for _ in range(10):  # the holder writes its record just after it locks
            record = _read(fd)
            if record.get("pid"):
                return record
            time.sleep(0.03)
        return {}
    except OSError as exc:
        if exc.errno not in NO_LOCKS:
            raise
        record = _read(fd)
        return record if record.get("pid") and _alive(record) else None
    fcntl.flock(fd, fcntl.LOCK_UN)
    return None


def _read(fd: int) -> dict:
    try:
        text = os.pread(fd, 1 << 16, 0)
        data = json.loads(text) if text.strip() else {}
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def _write(fd: int, record: dict) -> None:
    os.ftruncate(fd, 0)
    if record:
        os.pwrite(fd, (json.dumps(record, indent=1) + "\n").encode(), 0)


def _alive(record: dict) -> bool:
    """Without locks: a record from another host counts as live (nothing here can tell)."""
    if record.get("host") != socket.gethostname():
        return True
    try:
        os.kill(int(record["pid"]), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, ValueError, TypeError):
        return True
    return True


def _same(record: dict) -> bool:
    return record.get("pid") == os.getpid() and record.get("host") == socket.gethostname()


def _command() -> str:
    """The command line as typed: 'cfdemrun collapse --out runs/x' (also under python -m)."""
    argv = sys.argv or [""]
    first = Path(argv[0])
    if first.name == "cfdemrun" or (first.name == "__main__.py" and "cfdemrun" in (first.parent.name,
                                                                                  first.parent.parent.name)):
        argv = ["cfdemrun", *argv[1:]]
    return " ".join(shlex.quote(a) for a in argv)


def _notice(line: str) -> None:
    print(line, file=sys.stderr, flush=True)
