"""`cfdemrun doctor`: which engines are installed, their versions, and the fix for what is missing."""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from . import liggghts
from .cfdem import CHECKOUT, solver_path
from .process import engine_env

FIX = "make setup   (or: apt-get install {pkg})"


def _version(argv: list[str], pick) -> str | None:
    # In a scratch directory: `liggghts -h` writes a log.liggghts where it runs
    try:
        with tempfile.TemporaryDirectory(prefix="cfdemrun-doctor-") as scratch:
            out = subprocess.run(argv, capture_output=True, text=True, timeout=30, env=engine_env(), cwd=scratch)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return pick(out.stdout + out.stderr)


def _first_line_with(word):
    def pick(text):
        for line in text.splitlines():
            if word in line:
                return line.strip()
        return None
    return pick


def checks() -> list[dict]:
    """One row per component: name, found (bool), detail (version or what to run)."""
    rows = []

    def add(name, ok, detail, pkg=None):
        rows.append({"name": name, "ok": bool(ok), "detail": detail if ok else f"missing - fix: {FIX.format(pkg=pkg or name)}"})

    lig = shutil.which("liggghts") and _version(["liggghts", "-h"], _first_line_with("LIGGGHTS"))
    add("liggghts (DEM)", lig, lig, "liggghts")
    engine = liggghts.choice()
    rows.append({"name": "DEM engine in use", "ok": bool(shutil.which(engine["binary"])),
                 "detail": f"{engine['binary']}: {engine['why']}"})
    mpi = shutil.which("mpirun") and _version(["mpirun", "--version"], _first_line_with("Open MPI"))
    add("mpirun (OpenMPI)", mpi, mpi, "openmpi-bin")
    foam_etc = Path(os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam")) / "etc" / "controlDict"
    for tool in ("blockMesh", "setFields", "interFoam", "decomposePar"):
        path = shutil.which(tool)
        add(f"{tool} (OpenFOAM)", path and foam_etc.exists(), f"{path} (etc: {foam_etc.parent})", "openfoam")
    lib = Path("/usr/include/liggghts/library_cfd_coupling.h")
    add("libliggghts-dev (coupling headers)", lib.exists(), str(lib), "libliggghts-dev")
    src = CHECKOUT / "build" / "openfoam-src" / ".ready"
    rows.append({"name": "OpenFOAM headers + wmake", "ok": src.exists(),
                 "detail": str(src.parent) if src.exists() else "missing - fix: make setup (unpacks Debian's openfoam source package)"})
    solver = solver_path()
    rows.append({"name": "cfdemSolverVOF (coupled scenes)", "ok": os.access(solver, os.X_OK),
                 "detail": str(solver) if os.access(solver, os.X_OK) else
                 f"missing at {solver} - fix: make solver (or set CFDEMRUN_SOLVER)"})
    return rows
