"""A live run owns its directory (issue 30): a second command into it is refused naming the holder,
a dead holder's claim is taken over, a full or read-only disk is one line, and SIGINT / SIGTERM
stop every engine and leave a run that --resume finishes. No test leaves an engine running."""
import errno
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from cfdemrun import claim as claims
from cfdemrun import disk, rundir
from cfdemrun.cli import main
from cfdemrun.engines.process import run_engine, stop_on_sigterm
from cfdemrun.errors import RunError, SceneError, Terminated
from cfdemrun.families.granular import stages
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets

from small_scenes import TINY, as_sets, engines_under, needs_liggghts, start_interruptible, wait_until

# signals, kills and bounds in wall-clock seconds: the machine to itself
pytestmark = pytest.mark.cores(2)

TINY_SETS = [a for s in as_sets(TINY) for a in ("--set", s)]
# The tiny collapse to T = 16, a restart every T = 1, to stop in the middle: on idle cores its release
# takes 0.38 s per T, and LIGGGHTS, sent SIGTERM, runs on for 2.0 s to its next output step. A killed
# run to T = 4 once finished its whole release in that time (CI, stop 46), so the 15 T left after the
# first restart (5.7 s) keep the stop inside the release with a margin of almost 3.
LONGER = TINY_SETS + ["--set", "end_T=16"]
def cli(out: Path, *args: str, np: int = 1) -> list[str]:
    return [sys.executable, "-m", "cfdemrun.cli", "collapse", "--out", str(out), "--np", str(np), *args]


def restart_written(out: Path) -> bool:
    log = out / "log.release"
    return log.exists() and "restart written at step" in log.read_text(errors="replace")


def message_lines(stderr: str) -> list[str]:
    """What a command says, without the engines' progress lines."""
    return [line for line in stderr.splitlines() if line.strip() and "%" not in line]


# ---- the claim itself ---------------------------------------------------------------------------
HOLD = ("import sys\nfrom cfdemrun.claim import claim\nwith claim(sys.argv[1]):\n"
        "    print('held', flush=True)\n    sys.stdin.readline()\n")


@contextmanager
def held_by_another_process(directory: Path):
    """A process that holds directory's claim until the block ends (its stdin closes)."""
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(directory)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        yield proc
    finally:
        if proc.poll() is None:
            proc.stdin.close()
            proc.wait(timeout=10)


def test_a_claim_held_by_another_process_is_refused_naming_it(tmp_path):
    with held_by_another_process(tmp_path / "run") as holder:
        with pytest.raises(SceneError) as refused:
            with claims.claim(tmp_path / "run"):
                pass
        line = refused.value.problems[0]
        assert line.startswith(f"{tmp_path / 'run'}: being run by PID {holder.pid} on {socket.gethostname()} since ")
        assert claims.holder(tmp_path / "run")["pid"] == holder.pid
    # released when the holder's block ends: the file is emptied, the next claim says nothing
    assert claims.holder(tmp_path / "run") is None
    assert (tmp_path / "run" / claims.CLAIM).read_text() == ""
    notices = []
    with claims.claim(tmp_path / "run", notice=notices.append):
        assert claims.recorded(tmp_path / "run")["pid"] == os.getpid()
    assert notices == []


def test_a_claim_whose_process_is_gone_is_taken_over_with_a_one_line_notice(tmp_path):
    with held_by_another_process(tmp_path / "run") as holder:
        holder.kill()  # a crash: no release, the kernel drops the lock, the record stays
        holder.wait(timeout=10)
        assert claims.recorded(tmp_path / "run")["pid"] == holder.pid
        assert claims.holder(tmp_path / "run") is None
        notices = []
        with claims.claim(tmp_path / "run", notice=notices.append):
            assert claims.recorded(tmp_path / "run")["pid"] == os.getpid()
    assert len(notices) == 1 and "\n" not in notices[0]
    assert f"taking over the claim of PID {holder.pid}" in notices[0] and "that process is gone" in notices[0]


def engine_holder(command: str) -> str:
    """A cfdemrun-like process that claims a directory and runs one engine in it (bash -c command)."""
    return ("import sys\nfrom pathlib import Path\nfrom cfdemrun.claim import claim\n"
            "from cfdemrun.engines.process import run_engine\nwith claim(sys.argv[1]):\n"
            f"    run_engine(['bash', '-c', {command!r}], Path(sys.argv[1]), Path(sys.argv[1]) / 'log',"
            " 'engine', 1, show_progress=False)\n")


def killed_holder(out: Path, command: str) -> subprocess.Popen:
    """The holder of out, SIGKILLed once its engine has started."""
    killed = subprocess.Popen([sys.executable, "-c", engine_holder(command), str(out)])
    wait_until(lambda: (out / "log").exists() and "started" in (out / "log").read_text(), 30, "the engine")
    killed.kill()
    killed.wait(timeout=10)
    return killed


def test_the_engine_of_a_killed_cfdemrun_ends_with_it_and_frees_the_directory(tmp_path):
    """SIGKILL cannot be caught, but the kernel tells the engine its parent died (SIGTERM)."""
    out = tmp_path / "run"
    killed = killed_holder(out, "echo started; exec sleep 60")
    wait_until(lambda: claims.holder(out) is None, 10, "the engine's end after its cfdemrun was killed")
    notices = []
    with claims.claim(out, notice=notices.append):
        pass
    assert len(notices) == 1 and f"taking over the claim of PID {killed.pid}" in notices[0]


def test_an_engine_that_outlives_its_killed_cfdemrun_holds_the_directory_until_it_ends(tmp_path):
    """One that ignores SIGTERM goes on writing: it keeps the claim, and the refusal says why."""
    out = tmp_path / "run"
    killed = killed_holder(out, "trap '' TERM; echo started; sleep 4")
    with pytest.raises(SceneError) as refused:
        with claims.claim(out):
            pass
    assert f"being run by PID {killed.pid}" in refused.value.problems[0]
    assert "that cfdemrun is gone, its engines still run" in refused.value.problems[0]
    wait_until(lambda: claims.holder(out) is None, 30, "the engine's end")


def test_force_deletes_nothing_of_a_run_that_is_live_or_holds_a_live_run(tmp_path):
    scene = build_scene(apply_sets(load_preset("collapse"), as_sets(TINY)))
    out = tmp_path / "run"
    (out / "point" / "run").mkdir(parents=True)
    for name in ("scene.yaml", "status.json", "summary.json"):
        (out / name).write_text("the live run's\n")
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    with held_by_another_process(out) as holder:
        with pytest.raises(SceneError, match=f"being run by PID {holder.pid}"):
            stages.run(scene, out, force=True, progress=False)
    # a live run inside the one --force would replace (a study's point) stops it as well
    with held_by_another_process(out / "point" / "run") as holder:
        with pytest.raises(SceneError, match=f"{out / 'point' / 'run'}: being run by PID {holder.pid}"):
            stages.run(scene, out, force=True, progress=False)
    assert sorted(p.relative_to(out) for p in out.rglob("*") if p.name != claims.CLAIM) == before
    assert (out / "summary.json").read_text() == "the live run's\n"


def test_a_second_command_into_a_held_directory_exits_2_in_one_line(tmp_path):
    out = tmp_path / "run"
    with held_by_another_process(out) as holder:
        for flags in ([], ["--force"], ["--resume"]):
            res = CliRunner().invoke(main, ["collapse", "--out", str(out), *TINY_SETS, *flags])
            assert res.exit_code == 2, res.output
            assert res.output == f"error: {out}: being run by {claims.describe(claims.recorded(out))}\n"
            assert f"PID {holder.pid}" in res.output
        res = CliRunner().invoke(main, ["validate", "--out", str(out)])
        assert res.exit_code == 2 and "being run by PID" in res.output, res.output


def test_a_sweep_whose_point_another_run_holds_exits_2_before_any_point_runs(tmp_path):
    sweep, out = tmp_path / "sweep.yaml", tmp_path / "out"
    sweep.write_text(yaml.safe_dump({"name": "t", "base": TINY, "grid": {"material.friction_wall": [0.2, 0.4]}}))
    # the Slurm executor writes the points and runs nothing: their directories, to hold one of
    assert CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(out), "--executor", "slurm"]).exit_code == 0
    held, free = sorted(p for p in out.iterdir() if p.is_dir())
    with held_by_another_process(held / "run") as holder:
        res = CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert f"error: {held / 'run'}: being run by PID {holder.pid}" in res.output
    assert not (free / "run").exists() and not (free / "status.json").exists()


# ---- disk: room and write permission ------------------------------------------------------------
def as_root_with_a_tmpfs():
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a small tmpfs needs root (the disk tests run as root in CI)")


@contextmanager
def tmpfs(path: Path, size: str, read_only: bool = False):
    """A small RAM disk at path, unmounted afterwards."""
    path.mkdir(parents=True, exist_ok=True)
    options = f"size={size}" + (",ro" if read_only else "")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")
    try:
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], check=False)


def fill(mnt: Path, leave: int) -> None:
    """A file that takes mnt's space until less than leave bytes are free (the run goes on writing)."""
    with open(mnt / "filler", "wb") as f:
        while shutil.disk_usage(mnt).free > leave:
            try:
                f.write(b"\0" * min(1 << 16, shutil.disk_usage(mnt).free - leave // 2))
                f.flush()
            except OSError as exc:
                if exc.errno != errno.ENOSPC:
                    raise
                break


def test_a_disk_without_room_for_the_plan_is_refused_before_anything_is_written(tmp_path):
    as_root_with_a_tmpfs()
    with tmpfs(tmp_path / "disk", "2m") as mnt:
        res = CliRunner().invoke(main, ["collapse", "--out", str(mnt / "x"), *TINY_SETS])
        assert res.exit_code == 2, res.output
        lines = res.output.splitlines()
        assert len(lines) == 1 and "Traceback" not in res.output
        assert f"out: {mnt / 'x'}: 2.1 MB free on its disk, the run needs about" in lines[0]
        assert "of dumps, restarts and fields" in lines[0] and "kept free" in lines[0]
        assert list(mnt.iterdir()) == []


def test_a_read_only_directory_is_refused_at_the_preflight(tmp_path):
    if os.geteuid() == 0:  # root writes through any mode bits: only a read-only mount stops it
        as_root_with_a_tmpfs()
        context, expected = tmpfs(tmp_path / "ro", "1m", read_only=True), "read-only file system"
    else:
        (tmp_path / "ro").mkdir()
        (tmp_path / "ro").chmod(0o555)
        context, expected = _no_context(tmp_path / "ro"), "no write permission"
    with context as ro:
        res = CliRunner().invoke(main, ["collapse", "--out", str(ro / "x"), *TINY_SETS])
        assert res.exit_code == 2, res.output
        assert res.output == f"error: out: {ro / 'x'} is not writable ({expected}: {ro})\n"


@contextmanager
def _no_context(path):
    yield path


def test_a_full_disk_while_the_report_is_written_ends_in_one_line(tmp_path, monkeypatch):
    """Python's own writes (the report, its tables and figures): the OSError becomes one line."""
    out = tmp_path / "run"

    def full(scene, plan, out, status):
        raise OSError(errno.ENOSPC, "No space left on device", str(out / "runout.png"))

    monkeypatch.setattr(stages, "_settle", lambda *a: None)
    monkeypatch.setattr(stages, "_run_dem", lambda *a: None)
    monkeypatch.setattr(stages, "report", full)
    res = CliRunner().invoke(main, ["collapse", "--out", str(out), *TINY_SETS])
    assert res.exit_code == 3, res.output
    assert res.output.startswith(f"error: no space left on device writing {out / 'runout.png'} (")
    assert len(res.output.splitlines()) == 1 and "free on the disk of" in res.output
    assert "continue with --resume" in res.output
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "failed" and "no space left" in status["error"]
    assert (out / "scene.yaml").exists()  # kept


def test_the_engines_leave_the_reserve_free(tmp_path):
    with disk.reserving(tmp_path, 10**30):
        reason = disk.Watch(tmp_path / "cfd").check()
    assert reason and "free on the disk of" in reason and "continue with --resume" in reason
    assert disk.Watch(tmp_path).reserve == disk.MIN_RESERVE  # outside a run's block
    assert disk.OutputSize(100, 3e6).reserve == 6e6


# ---- signals ------------------------------------------------------------------------------------
def test_sigterm_is_an_interruption_with_exit_143_while_a_command_runs():
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Terminated) as stopped:
        with stop_on_sigterm():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
    assert stopped.value.exit_code == 143 and stopped.value.signal_name == "SIGTERM"
    assert isinstance(stopped.value, KeyboardInterrupt)  # every Ctrl-C path stops the engines for it too
    assert signal.getsignal(signal.SIGTERM) is before


def test_an_interrupted_engine_leaves_no_process_of_its_session(tmp_path):
    """Children in process groups of their own (as OpenMPI starts its ranks) are stopped too."""
    marker = f"{tmp_path}/rank"
    script = f"set -m; (exec -a '{marker}' sleep 60) & (exec -a '{marker}' sleep 60) & echo started; wait"

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, interrupt)
    signal.alarm(2)
    try:
        with pytest.raises(KeyboardInterrupt):
            run_engine(["bash", "-c", script], tmp_path, tmp_path / "log", "sleepers", 1, show_progress=False)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    left = [pid for pid in filter(str.isdigit, os.listdir("/proc"))
            if marker.encode() in _cmdline(pid)]
    assert left == []


def _cmdline(pid: str) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return b""


# ---- real runs of the tiny collapse --------------------------------------------------------------
@pytest.fixture(scope="module")
def alone(tmp_path_factory):
    """The tiny collapse run alone: the summary a run beside refused intruders must give."""
    out = tmp_path_factory.mktemp("alone") / "run"
    subprocess.run(cli(out, *TINY_SETS), capture_output=True, text=True, timeout=300, check=True)
    return out


def summary(out: Path) -> dict:
    s = json.loads((out / "summary.json").read_text())
    s.pop("timings_s")
    return s


@needs_liggghts
@pytest.mark.engine
@pytest.mark.parametrize("first", ["new directory", "--force over a finished run"])
def test_a_second_run_into_a_live_run_is_refused_naming_the_holder(tmp_path, alone, first):
    out = tmp_path / "run"
    flags = []
    if first != "new directory":
        shutil.copytree(alone, out)
        flags = ["--force"]
    holder = subprocess.Popen(cli(out, *TINY_SETS, *flags), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: claims.holder(out) is not None, 60, "the first run's claim")
        for second in ([], ["--force"], ["--resume"]):
            t0 = time.monotonic()
            res = subprocess.run(cli(out, *TINY_SETS, *second), capture_output=True, text=True, timeout=60)
            took = time.monotonic() - t0
            assert res.returncode == 2, res.stderr
            assert res.stderr.startswith(f"error: {out}: being run by PID {holder.pid} on {socket.gethostname()} since ")
            assert "cfdemrun collapse --out" in res.stderr and len(res.stderr.splitlines()) == 1
            # a second on an idle machine (0.7-0.8 s measured with both cores busy); room for a slower one
            assert took < 2.5, f"{second}: refused after {took:.2f} s"
        stdout, stderr = holder.communicate(timeout=300)
    finally:
        if holder.poll() is None:
            holder.kill()
    assert holder.returncode == 0, stderr
    assert summary(out) == summary(alone)
    assert claims.holder(out) is None and engines_under(tmp_path) == []


@needs_liggghts
@pytest.mark.engine
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_a_signal_stops_every_engine_and_resume_finishes_the_run(tmp_path, sig, code):
    out = tmp_path / "run"
    proc = start_interruptible(cli(out, *LONGER))
    try:
        wait_until(lambda: restart_written(out) or proc.poll() is not None, 120, "the release's first restart")
        assert proc.poll() is None, "the run ended before it could be stopped"
        os.kill(proc.pid, sig)
        proc.wait(timeout=30)  # the engines get 10 s to stop, then are killed
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == code
    assert engines_under(tmp_path) == []
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "interrupted" and status["signal"] == signal.Signals(sig).name
    assert claims.holder(out) is None and claims.recorded(out) == {}  # released, nothing to take over
    assert not list(out.glob("restart_forced_*")), "LIGGGHTS's own restart on the signal was left"

    res = subprocess.run(cli(out, *LONGER, "--resume"), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert list(out.glob("log.release.until_*")), "the release went on from its restart"
    assert json.loads((out / "summary.json").read_text())["particles"]["conserved"]
    assert engines_under(tmp_path) == []


@pytest.fixture(scope="module")
def alone_to_T16(tmp_path_factory):
    """The tiny collapse to T = 16 run uninterrupted: what a killed and resumed one must give."""
    out = tmp_path_factory.mktemp("alone_to_T16") / "run"
    subprocess.run(cli(out, *LONGER), capture_output=True, text=True, timeout=300, check=True)
    return out


@needs_liggghts
@pytest.mark.engine
@pytest.mark.parametrize("whom", ["cfdemrun alone", "its process group"])
def test_the_engines_of_a_killed_run_end_within_10_s_and_resume_finishes_it(tmp_path, alone_to_T16, whom):
    out = tmp_path / "run"
    proc = start_interruptible(cli(out, *LONGER))  # a session of its own: its group is its PID
    try:
        wait_until(lambda: restart_written(out) or proc.poll() is not None, 120, "the release's first restart")
        assert proc.poll() is None, "the run ended before it could be killed"
        (os.kill if whom == "cfdemrun alone" else os.killpg)(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    wait_until(lambda: engines_under(tmp_path) == [], 10, "the engines' end after SIGKILL")
    res = subprocess.run(cli(out, *LONGER, "--resume"), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "taking over the claim of PID" in res.stderr
    assert list(out.glob("log.release.until_*")), "the release went on from its restart"
    assert not list(out.glob("restart_forced_*")), "the orphaned LIGGGHTS's own restart was left"
    assert summary(out) == summary(alone_to_T16)  # a DEM restart is exact


@needs_liggghts
@pytest.mark.engine
def test_a_rank_killed_under_a_live_run_is_one_line_naming_the_signal_and_resume_finishes_it(tmp_path, alone_to_T16):
    """kill -9 of one LIGGGHTS rank (as the out-of-memory killer does): mpirun stops the other."""
    out = tmp_path / "run"
    args = cli(out, *LONGER, np=2)
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: restart_written(out) or proc.poll() is not None, 120, "the release's first restart")
        ranks = [int(line.split(":")[0]) for line in engines_under(tmp_path)
                 if "mpirun" not in line and "in.release" in line]
        assert ranks and proc.poll() is None, "the run ended before a rank could be killed"
        os.kill(ranks[0], signal.SIGKILL)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 3, stderr
    error = message_lines(stderr)[-1]
    assert error.startswith("error: release (DEM): engine killed by SIGKILL (exit 137; ") and "dmesg" in error
    assert f"log: {out / 'log.release'}" in error and error.endswith(f"kept in {out}: continue with --resume")
    assert engines_under(tmp_path) == []
    res = subprocess.run(args + ["--resume"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert list(out.glob("log.release.until_*")), "the release went on from its restart"


@needs_liggghts
@pytest.mark.engine
def test_a_stopped_sweep_stops_its_running_point_and_starts_no_other(tmp_path):
    """The pool hands a worker its next point before the running one ends: that one must not start."""
    sweep, out = tmp_path / "sweep.yaml", tmp_path / "out"
    base = TINY | {"end_T": 12}  # ~10 s a point: the signal comes while the first one runs
    sweep.write_text(yaml.safe_dump({"name": "t", "base": base, "grid": {"material.friction_wall": [0.2, 0.3, 0.4]}}))
    proc = start_interruptible([sys.executable, "-m", "cfdemrun.cli", "sweep", str(sweep), "--out", str(out),
                                "--jobs", "1"])
    try:
        wait_until(lambda: any(restart_written(d / "run") for d in out.glob("*/")) or proc.poll() is not None, 120,
                   "the first point's first restart")
        assert proc.poll() is None, "the sweep ended before it could be stopped"
        os.kill(proc.pid, signal.SIGTERM)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143
    time.sleep(2)  # a point wrongly started after the stop would be running by now
    assert engines_under(tmp_path) == []
    states = sorted(json.loads((d / "status.json").read_text())["state"] if (d / "status.json").exists() else "pending"
                    for d in out.glob("*/") if d.is_dir())
    assert states == ["interrupted", "pending", "pending"]


@needs_liggghts
@pytest.mark.engine
def test_a_disk_that_fills_during_a_run_stops_it_in_one_line_and_resume_finishes_it(tmp_path):
    as_root_with_a_tmpfs()
    with tmpfs(tmp_path / "disk", "16m") as mnt:
        out = mnt / "run"
        proc = subprocess.Popen(cli(out, *LONGER), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            wait_until(lambda: restart_written(out) or proc.poll() is not None, 120, "the release's first restart")
            fill(mnt, leave=disk.MIN_RESERVE // 2)  # another program takes the disk: half the reserve left
            stdout, stderr = proc.communicate(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
        assert proc.returncode == 3, stderr
        lines = message_lines(stderr)
        assert len(lines) <= 6 and "Traceback" not in stderr, stderr
        assert lines[-1].startswith("error: release (DEM): stopped, ") and f"free on the disk of {out}" in lines[-1]
        assert "continue with --resume" in lines[-1]
        assert engines_under(tmp_path) == []
        assert json.loads((out / "status.json").read_text())["state"] == "failed"

        (mnt / "filler").unlink()
        res = subprocess.run(cli(out, *LONGER, "--resume"), capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        assert list(out.glob("log.release.until_*")), "the release went on from its restart"
        assert json.loads((out / "summary.json").read_text())["particles"]["conserved"]
        assert engines_under(tmp_path) == []


def test_a_run_stopped_by_a_disk_filled_to_the_last_byte_still_says_failed_in_its_status(tmp_path):
    # the race of the test above made certain: another program takes every byte before the run's
    # last word, which goes into the room the run held for it
    as_root_with_a_tmpfs()
    with tmpfs(tmp_path / "disk", "4m") as mnt:
        out = mnt / "run"
        with pytest.raises(RunError, match="no space left"):
            with rundir.running(out, disk.OutputSize(1 << 10, 1 << 10)):
                rundir.save_status(out, {"state": "releasing"})
                fill(mnt, leave=0)
                (out / "restart.bin").write_bytes(bytes(1 << 16))
        assert json.loads((out / "status.json").read_text())["state"] == "failed"
        assert not (out / rundir.ROOM).exists()
