"""What a failed test leaves behind: its run directories, copied where the next session cannot
clear them, and the error of every engine run under them in the failure report itself.

pytest keeps only its last three sessions' temporary directories, so the run that failed in a
long suite is gone after three short reruns; the copy under build/failed-tests/ (or
$CFDEMRUN_FAILED_TESTS) stays until it is deleted.
"""
import json
import os
import shutil
import stat
import time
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
    _kept.append(dest)
    text = "\n".join(errors or ["no run under this test's directories ended in an error"])
    report.sections.append(("engine runs", f"{text}\nthe test's directories are kept in {dest}"))


def pytest_terminal_summary(terminalreporter):
    if _kept:
        terminalreporter.write_line(f"run directories of the failed tests: {KEPT}")
