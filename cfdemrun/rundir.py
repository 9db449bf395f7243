"""The run directory every scene shares: scene.yaml, status.json, plan.json; held by one run at a
time (cfdemrun.claim), checked for room and write permission before anything is written
(cfdemrun.disk), never destroyed unless --force, continued with --resume."""
from __future__ import annotations

import json
import os
import shutil
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from cfdemrun import disk
from cfdemrun.claim import CLAIM, claim, refuse_if_held
from cfdemrun.errors import RunError, SceneError
from cfdemrun.scenefile import changed_fields

STATUS = "status.json"
# Room held on the run's disk for its last word: a disk filled by another program while an engine
# writes may leave too little for status.json to say "failed" (stop 54's CI: it still said
# "releasing"). Freed just before that write; a few pages are all status.json needs.
ROOM = ".claim.room"
ROOM_BYTES = 64 << 10
OWN = (CLAIM, ROOM)  # the run's bookkeeping: not what a directory holds, never cleared


@dataclass
class Result:
    """What a finished run left in its directory, with the headline numbers loaded."""

    path: Path
    summary: dict
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)

    @property
    def runout(self) -> pd.DataFrame:
        return self.tables["runout"]


@contextmanager
def running(out: Path, size: disk.OutputSize):
    """A run in out, from before --force deletes anything to its report: refused where another
    run holds out (exit 2, naming it), where out is not writable or its disk lacks room for
    ``size`` (the plan's estimate); then out is claimed and its engines leave size.reserve free.
    An interruption (Ctrl-C, SIGTERM) or a failure is written to status.json; a disk that fills
    or turns read-only ends the run in one line (RunError, exit 3). Nothing written is deleted:
    --resume continues."""
    out = Path(out).resolve()
    refuse_if_held(out)  # the holder named before any other check on a directory it is writing
    disk.preflight(out, size)
    with claim(out), _room_for_the_last_status(out), disk.reserving(out, size.reserve):
        try:
            yield
        except KeyboardInterrupt as exc:
            _mark(out, state="interrupted", signal=getattr(exc, "signal_name", "SIGINT"))
            raise
        except RunError as exc:
            _mark(out, state="failed", error=str(exc))
            raise
        except OSError as exc:
            if exc.errno in disk.FULL:
                line = disk.full_line(out, exc)
            elif exc.errno in disk.UNWRITABLE:
                line = f"cannot write {exc.filename or out}: {os.strerror(exc.errno).lower()}"
            else:
                raise
            _mark(out, state="failed", error=line)
            raise RunError(line) from None


@contextmanager
def _room_for_the_last_status(out: Path):
    room = out / ROOM
    try:
        room.write_bytes(bytes(ROOM_BYTES))
    except OSError:  # a disk full already: the preflight said so, or another program was faster
        room.unlink(missing_ok=True)
    try:
        yield
    finally:
        room.unlink(missing_ok=True)


def _mark(out: Path, **fields) -> None:
    """How the run ended, in status.json; its stage flags stay for --resume. The room held for it
    is freed first; a disk full even so leaves the status as the last stage wrote it."""
    try:
        (out / ROOM).unlink(missing_ok=True)
        save_status(out, load_status(out) | fields)
    except (OSError, ValueError):
        pass


def clear(out: Path) -> None:
    """Delete what out holds, except the claim this run holds on it (cfdemrun.claim)."""
    for entry in out.iterdir():
        if entry.name in OWN:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()


def _holds_files(out: Path) -> bool:
    return out.exists() and any(entry.name not in OWN for entry in out.iterdir())


def differing_fields(scene, scene_file: Path) -> list[str]:
    """The fields in which a scene differs from the one written to scene_file; a field the run
    was written without (older code) counts as differing, since its default may change physics."""
    import yaml

    return changed_fields(yaml.safe_load(scene_file.read_text()) or {}, scene.model_dump(mode="json"))


def prepare_directory(scene, out: Path, force: bool, resume: bool, extend=None) -> dict:
    """Claims the run directory without destroying anything unless --force was given.

    scene: any family's scene (it has to_yaml). --resume with a changed scene goes to
    extend(scene, out, scene_file, changed) - changed: the dotted fields that differ - where the
    family allows some changes (a later end), and is refused otherwise."""
    scene_file = out / "scene.yaml"
    if _holds_files(out):
        if resume:
            if not scene_file.exists():
                raise SceneError([f"--resume: {out} holds no cfdemrun run (no scene.yaml)"])
            changed = scene_file.read_text() != scene.to_yaml() and differing_fields(scene, scene_file)
            if changed:
                if extend is None:
                    raise SceneError([f"--resume: the scene differs from the one run in {out} in "
                                      f"{', '.join(changed)}; use --force to start it again"])
                return extend(scene, out, scene_file, changed)
            return load_status(out)
        if not force:
            raise SceneError([f"out: {out} already holds files; use --force to replace them "
                              "or --resume to continue the run"])
        if scene_file.exists() or (out / STATUS).exists():
            for nested in out.rglob(CLAIM):  # a live run inside this one (a study's point) stays
                refuse_if_held(nested.parent)
            clear(out)
        else:
            raise SceneError([f"out: {out} is not a cfdemrun run directory; refusing to delete it"])
    out.mkdir(parents=True, exist_ok=True)
    scene_file.write_text(scene.to_yaml())
    return {}


def load_status(out: Path) -> dict:
    path = out / STATUS
    return json.loads(path.read_text()) if path.exists() else {}


def save_status(out: Path, status: dict) -> None:
    tmp = out / (STATUS + ".tmp")
    tmp.write_text(json.dumps(status, indent=2))
    tmp.replace(out / STATUS)
