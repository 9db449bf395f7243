"""What a failed test leaves behind: its run directories, copied where the next session cannot
clear them, and the error of every engine run under them in the failure report itself.

pytest keeps only its last three sessions' temporary directories, so the run that failed in a
long suite is gone after three short reruns; the copy under build/failed-tests/ (or
$CFDEMRUN_FAILED_TESTS) stays until it is deleted.

And how the two workers of `make test` (pytest -n 2) share the machine's cores, and in which order
they take the modules (below).
"""
import fcntl
import json
import os
import shutil
import stat
import time
from contextlib import ExitStack, contextmanager
from pathlib import Path

import pytest

needs_liggghts = pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed (make setup)")

ROOT = Path(__file__).resolve().parents[1]
KEPT = Path(os.environ.get("CFDEMRUN_FAILED_TESTS") or ROOT / "build" / "failed-tests") / time.strftime("%Y%m%d-%H%M%S")
_kept: list[Path] = []


def _run_dirs(item) -> list[Path]:
    """The directories a test ran in: tmp_path and every directory a fixture handed it under
    pytest's base temporary directory (a module's shared run)."""
    try:
        base = item.config._tmp_path_factory.getbasetemp()
    except AttributeError:
        return []
    dirs = []
    for value in getattr(item, "funcargs", {}).values():
        if isinstance(value, Path) and value.is_dir() and base in value.parents and value not in dirs:
            dirs.append(value)
    return dirs


def run_errors(root: Path) -> list[str]:
    """Every run under root that did not finish, as 'status.json: state: error' (the error names
    the engine's log)."""
    lines = []
    for status in sorted(root.rglob("status.json")):
        try:
            data = json.loads(status.read_text())
        except (OSError, ValueError):
            continue
        if data.get("error") or data.get("state") not in (None, "done", "stale"):
            lines.append(f"{status}: {data.get('state')}: {data.get('error', '')}")
    return lines


def _only_files(src, names):
    """Sockets, pipes and devices (a Slurm test's munge socket) are not copied."""
    skip = []
    for name in names:
        try:
            mode = os.lstat(os.path.join(src, name)).st_mode
        except OSError:
            skip.append(name)
            continue
        if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode) or stat.S_ISLNK(mode)):
            skip.append(name)
    return skip


def _keep(item, dirs: list[Path]) -> Path:
    dest = KEPT / item.nodeid.replace("/", "_").replace("::", "__").replace("[", "_").strip("]")
    for d in dirs:
        try:
            shutil.copytree(d, dest / d.name, symlinks=True, ignore=_only_files, dirs_exist_ok=True)
        except (OSError, shutil.Error):
            pass  # what could be copied is kept
    return dest


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if not report.failed:
        return
    dirs = _run_dirs(item)
    if not dirs:
        return
    errors = [line for d in dirs for line in run_errors(d)]
    dest = _keep(item, dirs)
    report.user_properties.append(("kept", str(dest)))
    text = "\n".join(errors or ["no run under this test's directories ended in an error"])
    report.sections.append(("engine runs", f"{text}\nthe test's directories are kept in {dest}"))


def pytest_runtest_logreport(report):
    """Also where the report came from a worker (make test's pytest -n 2), whose KEPT may differ."""
    _kept.extend(Path(v).parent for k, v in report.user_properties if k == "kept")


def pytest_terminal_summary(terminalreporter):
    for kept in sorted(set(_kept)):
        terminalreporter.write_line(f"run directories of the failed tests: {kept}")


# ---- the cores, shared between the workers -------------------------------------------------------
# `make test` runs two workers (pytest-xdist, a module to a worker) on the machine's two cores. A test
# holds one of CORES slot files while it runs, its module's shared runs included; a test marked
# cores(2) (two ranks, a Slurm cluster, a bound in wall-clock seconds) holds both, so that no engine
# ever shares a core with another test's. A worker that wants both takes the gate first, and a
# worker that wants one passes the gate before it looks for a free slot: the two-core test is not
# starved by a stream of one-core tests.
CORES = 2


def _cores_needed(item) -> int:
    mark = item.get_closest_marker("cores")
    return CORES if mark and mark.args[0] >= CORES else 1


@contextmanager
def _hold_cores(room: Path, n: int):
    room.mkdir(exist_ok=True)
    with ExitStack() as held:
        def lock(name: str, wait: bool) -> bool:
            f = held.enter_context(open(room / name, "w"))
            try:
                fcntl.flock(f, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
                return True
            except BlockingIOError:
                f.close()
                return False

        with open(room / "gate", "w") as gate:
            fcntl.flock(gate, fcntl.LOCK_EX)
            if n == CORES:
                for k in range(CORES):
                    lock(f"core{k}", wait=True)
            else:  # any one that is free
                while not any(lock(f"core{k}", wait=False) for k in range(CORES)):
                    time.sleep(0.1)
        yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    if not hasattr(item.config, "workerinput"):  # one process: the machine is its own
        yield
        return
    # the workers' temporary directories lie side by side in the session's
    room = item.config._tmp_path_factory.getbasetemp().parent / "cores"
    with _hold_cores(room, _cores_needed(item)):
        yield


# ---- the order the workers take the modules -------------------------------------------------------
# pytest-xdist's loadscope hands a worker a whole module at a time, by default the modules with the
# most tests first: the few long modules with few tests then come last, and one worker runs them while
# the other waits. And a test that holds both cores stops the other worker, so what the two workers can
# share is the one-core work. So the two long one-core modules go first, side by side (the quick
# validation's one-rank cases, 182 s; the fluidised bed, 181 s), then the others longest first, the rest
# as collected; `make test` passes --no-loadscope-reorder so that this order is the one used. Simulated
# with each test's time from a suite on the 2-core machine (Dec 25), each scaled by a random factor
# (sd 25 %) 60 times: 1309 s against 1452 s in xdist's order, the bound (both cores' tests alone, the
# one-core ones two at a time) 1181 s. The figure beside each module: its seconds in that suite.
SLOWEST_FIRST = [
    "test_validate.py",          # 254, its one-rank cases first
    "test_fluidised_bed.py",     # 181
    "test_submerged.py",         # 236
    "test_slurm.py",             # 184, both cores
    "test_run_claim.py",         # 181
    "test_static_bed.py",        # 99
    "test_dem_runs.py",          # 83
    "test_cfdem_solver.py",      # 70
    "test_regrid.py",            # 54, both cores
    "test_slide_into_water.py",  # 50
    "test_into_water.py",        # 44, both cores
    "test_cfdem_suspension.py",  # 40
    "test_sweep.py",             # 37
    "test_bench_dem.py",         # 29
    "test_bench_balance.py",     # 23, both cores
    "test_packaging.py",         # 21
    "test_packing.py",           # 14
]


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(SLOWEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: a module's tests as collected
