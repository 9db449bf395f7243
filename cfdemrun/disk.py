"""The disk under a run directory: the preflight (write permission, room for what the plan says
the run writes), the watch that stops an engine while some room is left, and the one line that
says so when a disk is full anyway.

An engine is stopped while ``reserve`` bytes are still free, so the file it would write next
(a restart that --resume needs, one write of the fluid fields) is never cut short: what was
written stays whole, and --resume continues once space is freed.
"""
from __future__ import annotations

import errno
import os
import shutil
import time
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path

from cfdemrun.errors import SceneError

FULL = {errno.ENOSPC, errno.EDQUOT}
UNWRITABLE = {errno.EROFS, errno.EACCES, errno.EPERM}
MIN_RESERVE = 1 << 20  # bytes an engine leaves free at least
CHECK_EVERY_S = 0.05   # statvfs is cheap on a local disk, a round trip on NFS: not on every log line


@dataclass(frozen=True)
class OutputSize:
    """What a plan says its run writes [bytes]: the run directory at its largest, and the largest
    file an engine writes in one go (a restart, one write of the fluid fields)."""

    total: float
    largest: float

    @property
    def reserve(self) -> int:
        """What the engines leave free: twice the largest write, 1 MiB at least."""
        return int(max(MIN_RESERVE, 2 * self.largest))


def human(n: float) -> str:
    """Bytes as a person reads them, in powers of 1000 as du and df -H print them: '1.48 MB'."""
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if abs(n) < 1000 or unit == "TB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.3g} {unit}"
        n /= 1000
    return ""


def nearest_existing(path: Path) -> Path:
    path = Path(path).absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def free(path: Path) -> int:
    """Bytes free to this user on the disk that holds path (or would hold it)."""
    return shutil.disk_usage(nearest_existing(path)).free


def used(path: Path) -> int:
    """Bytes of the files under path (du -sb), 0 where it does not exist."""
    total = 0
    for root, _, files in os.walk(path):
        for name in files:
            try:
                total += os.lstat(os.path.join(root, name)).st_size
            except OSError:
                pass
    return total


def preflight(out: Path, size: OutputSize) -> None:
    """SceneError (exit 2) where out cannot be written, or its disk lacks room for the plan's
    estimate plus the reserve, less what out holds already (replaced by --force, or the part of
    the run that --resume continues)."""
    out = Path(out).absolute()
    base = nearest_existing(out)
    if not base.is_dir():
        raise SceneError([f"out: {base} is a file, not a directory"])
    if not os.access(base, os.W_OK | os.X_OK):
        reason = "read-only file system" if _read_only(base) else f"no write permission for uid {os.getuid()}"
        raise SceneError([f"out: {out} is not writable ({reason}{'' if base == out else ': ' + str(base)})"])
    have = shutil.disk_usage(base).free
    need = size.total + size.reserve - used(out)
    if have < need:
        raise SceneError([f"out: {out}: {human(have)} free on its disk, the run needs about {human(need)} "
                          f"(the plan's {human(size.total)} of dumps, restarts and fields, and "
                          f"{human(size.reserve)} kept free)"])


def full_line(out: Path, exc: OSError) -> str:
    """The one line of a write that failed for want of space."""
    where = exc.filename or newest(out) or out
    return (f"{os.strerror(exc.errno).lower()} writing {where} ({human(free(out))} free on the disk of {out}); "
            "what was written is kept: free some space and continue with --resume")


def newest(root: Path) -> str:
    """The file written last under root, relative to it ('' for none); the logs, written all the
    time, and the run's own bookkeeping (status, claim, progress) are not what filled a disk."""
    best, when = "", -1.0
    for dirpath, _, files in os.walk(root):
        for name in files:
            if name.startswith(("log.", "status.json", ".claim", "progress")):
                continue
            try:
                t = os.lstat(os.path.join(dirpath, name)).st_mtime
            except OSError:
                continue
            if t > when:
                best, when = os.path.join(dirpath, name), t
    return os.path.relpath(best, root) if best else ""


def _read_only(path: Path) -> bool:
    try:
        return bool(os.statvfs(path).f_flag & os.ST_RDONLY)
    except OSError:
        return False


# ---- the watch of a running engine ------------------------------------------------------------
_RESERVE: ContextVar[tuple[Path, int] | None] = ContextVar("cfdemrun_disk_reserve", default=None)


@contextmanager
def reserving(out: Path, reserve: int):
    """Engines started under out in this block leave reserve bytes free (MIN_RESERVE elsewhere)."""
    token = _RESERVE.set((Path(out).absolute(), int(reserve)))
    try:
        yield
    finally:
        _RESERVE.reset(token)


class Watch:
    """Free space on the disk of an engine's working directory, looked at every CHECK_EVERY_S at
    most: a reason to stop the engine once less than the reserve is left."""

    def __init__(self, cwd: Path):
        held = _RESERVE.get()
        cwd = Path(cwd).absolute()
        if held and (cwd == held[0] or held[0] in cwd.parents):
            self.root, self.reserve = held
        else:
            self.root, self.reserve = cwd, MIN_RESERVE
        self._next = 0.0

    def check(self) -> str | None:
        now = time.monotonic()
        if now < self._next:
            return None
        self._next = now + CHECK_EVERY_S
        try:
            have = shutil.disk_usage(self.root).free
        except OSError:
            return None
        if have >= self.reserve:
            return None
        last = newest(self.root)
        return (f"{human(have)} free on the disk of {self.root}, less than the {human(self.reserve)} kept free "
                f"for its next restart or field write" + (f" (last written: {last})" if last else "")
                + "; what was written is kept: free some space and continue with --resume")


def short_of_reserve(path: Path) -> bool:
    """Whether the disk under path has less than the reserve free now (not rate-limited)."""
    try:
        return shutil.disk_usage(path).free < Watch(path).reserve
    except OSError:
        return False
