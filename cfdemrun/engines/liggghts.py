"""Which LIGGGHTS runs the DEM: the build for this CPU where `make engine` found it faster than
Debian's, else Debian's (scripts/build_liggghts.sh writes the choice, with its measurement, to
build/liggghts.json). $CFDEMRUN_LIGGGHTS names another binary. The coupled solver is linked
against the same engine's library by scripts/build_solver.sh."""
from __future__ import annotations

import json
import os
from pathlib import Path

from .cfdem import CHECKOUT

CHOICE = CHECKOUT / "build" / "liggghts.json"
DEBIAN = {"engine": "debian", "binary": "liggghts", "why": "no build/liggghts.json (make setup writes it)"}


def choice() -> dict:
    """The engine in use: engine ('native', 'debian' or 'env'), binary, why, and, where the speed
    check ran, its rates and ratio."""
    if "CFDEMRUN_LIGGGHTS" in os.environ:
        return {"engine": "env", "binary": os.environ["CFDEMRUN_LIGGGHTS"], "why": "$CFDEMRUN_LIGGGHTS"}
    try:
        chosen = json.loads(CHOICE.read_text())
    except (OSError, ValueError):
        return dict(DEBIAN)
    if chosen.get("engine") == "native" and not os.access(chosen.get("binary", ""), os.X_OK):
        return DEBIAN | {"why": f"the chosen build {chosen.get('binary')} is gone; make engine rebuilds it"}
    return chosen


def binary() -> str:
    return choice()["binary"]


def command(*args: str, engine: str | None = None) -> list[str]:
    """argv of a LIGGGHTS run (the engine in use, or the binary engine) of an input script, with
    no log file of its own and no citation notice (the caller captures the output)."""
    return [engine or binary(), *args, "-log", "none", "-nocite"]


def debian_binary() -> str:
    """Debian's engine, the reference of `bench dem_speed`."""
    return "/usr/bin/liggghts"


def cached_builds() -> list[str]:
    """Every finished build of `make engine` on this machine (the cache of build_liggghts.sh)."""
    root = Path(os.environ.get("CFDEMRUN_CACHE") or Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
                / "cfdemrun")
    return sorted(str(d / "bin" / "liggghts") for d in (root / "liggghts").glob("*") if (d / ".ready").exists())
