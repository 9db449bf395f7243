"""Small versions of the presets that run in about a minute on 2 cores."""
import json
import os
import shutil
from pathlib import Path

import pytest

needs_liggghts = pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed (make setup)")

# The tiny dry collapse of the sweep and Slurm tests: ~600 beads, a few seconds.
TINY = {
    "preset": "collapse",
    "geometry": {"column_length": 0.016, "column_height": 0.008, "tank_length": 0.048},
    "numerics": {"settle_time": 0.1},
    "end_T": 2,
    "outputs": {"profiles_T": [0, 2], "velocity_T": [1, 2], "forces_T": [2], "vtk": False, "plots": False},
}


def as_sets(scene: dict, prefix: str = "") -> list[str]:
    """A scene dict as the --set lines that make it from its preset (the preset key skipped)."""
    lines = []
    for key, value in scene.items():
        if isinstance(value, dict):
            lines += as_sets(value, f"{prefix}{key}.")
        elif key != "preset":
            lines.append(f"{prefix}{key}={json.dumps(value)}")
    return lines


# A small a = 0.5 collapse: 3 cm x 1.5 cm column, 4-diameter periodic slab (~2.7 k beads).
SMALL_COLLAPSE = [
    "geometry.column_length=0.03", "geometry.column_height=0.015", "geometry.tank_length=0.09",
    "numerics.settle_time=0.12", "end_T=6", "outputs.profiles_T=[0,2,4]",
]
# A small slide: 2 cm triangle on a 45 degree incline with its toe 5 cm from the back wall.
SMALL_SLIDE = [
    "geometry.column_length=0.02", "geometry.slope_toe=0.05", "geometry.tank_length=0.3",
    "numerics.settle_time=0.12", "end_T=8",
]
# The small collapse under water: 36 x 16 cells of 2.5 mm, water 2.5 cm deep.
SMALL_SUBMERGED_COLLAPSE = SMALL_COLLAPSE + [
    "end_T=8", "outputs.velocity_T=[2]", "outputs.profiles_T=[0,2,4]",
    "fluid.tank_height=0.04", "fluid.water_depth=0.025",
]
# The small slide under water: 120 x 32 cells of 2.5 mm, water 7 cm deep.
SMALL_SUBMERGED_SLIDE = SMALL_SLIDE + [
    "fluid.tank_height=0.08", "fluid.water_depth=0.07", "outputs.profiles_T=[1,2,3]", "outputs.velocity_T=[2]",
    "outputs.forces_T=[2]",
]


ENGINES = ("liggghts", "cfdemSolverVOF", "mpirun")


def engines_under(root: Path) -> list[str]:
    """The engine processes (LIGGGHTS, cfdemSolverVOF, mpirun) running in or on a directory under
    root: their command line names it or their working directory lies in it (zombies, already
    gone, have neither)."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            cwd = os.readlink(f"/proc/{pid}/cwd")
        except OSError:
            continue
        if any(name in cmd for name in ENGINES) and (str(root) in cmd or cwd.startswith(str(root))):
            found.append(f"{pid}: {cmd.strip()} (in {cwd})")
    return found


def start_interruptible(cmd):
    """A cfdemrun CLI process in its own session that a SIGINT can stop: a shell that runs
    the tests in the background starts them with SIGINT ignored, and Python then never
    installs its KeyboardInterrupt handler."""
    import signal
    import subprocess

    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def wait_until(done, timeout_s: float = 300, what: str = "the jobs", every_s: float = 0.2) -> None:
    """Poll done() until it is true; fail the test naming what did not happen in time."""
    import time

    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        if done():
            return
        time.sleep(every_s)
    pytest.fail(f"{what}: not within {timeout_s} s")
