"""The runner's divergence checks and failure messages, on real processes."""
import sys

import pytest

from cfdemrun.errors import RunError
from cfdemrun.engines.process import Thermo, ThermoTail, Watch, run_engine


def test_watch_flags_nan_runaway_energy_and_lost_particles():
    w = Watch(max_kinetic_energy=1.0, atoms=100)
    assert w.check(Thermo(10, 100, 0.5)) is None
    assert "blow-up" in w.check(Thermo(10, 100, float("nan")))
    assert "diverged" in w.check(Thermo(10, 100, 5.0))
    assert "particle count" in w.check(Thermo(10, 99, 0.1))


def test_divergence_stops_the_process_and_names_the_log(tmp_path):
    script = "import time\nprint('  100 50 0.1 0.0', flush=True)\nprint('  200 50 9e9 0.1', flush=True)\ntime.sleep(60)\n"
    with pytest.raises(RunError) as info:
        run_engine([sys.executable, "-c", script], tmp_path, tmp_path / "log.x", "test", 1000,
                   watch=Watch(1.0), show_progress=False)
    msg = str(info.value)
    assert "diverged" in msg and str(tmp_path / "log.x") in msg


def test_engine_error_line_is_reported(tmp_path):
    script = "print('ERROR: Lost atoms: original 10 current 9'); raise SystemExit(1)"
    with pytest.raises(RunError) as info:
        run_engine([sys.executable, "-c", script], tmp_path, tmp_path / "log.y", "test", 10, show_progress=False)
    assert "Lost atoms" in str(info.value) and "log.y" in str(info.value)


def test_missing_engine_says_how_to_install(tmp_path):
    with pytest.raises(RunError, match="make setup"):
        run_engine(["no-such-engine-xyz"], tmp_path, tmp_path / "log", "x", 1, show_progress=False)


def test_thermo_tail_reads_only_new_complete_lines(tmp_path):
    log = tmp_path / "log.liggghts"
    tail = ThermoTail(log, Watch(1.0))
    assert tail.check() is None  # not written yet
    log.write_text("    Step    Atoms         KinEng            CPU \n   20  50  0.5  0.1\n   40  50  9")
    assert tail.check() is None  # the half-written line waits
    with open(log, "a") as f:
        f.write("e9  0.2\n")
    reason = tail.check()
    assert "diverged" in reason and "step 40" in reason and str(log) in reason
    tail.close()


def test_the_run_hook_sees_a_line_written_in_two_parts_whole(tmp_path):
    # the engine's write of one line can be read half done: handed on as two lines, the hook would
    # read "... step 22" for step 2268
    script = ("import sys, time\nsys.stdout.write('cfdemrun: restart written at step 22'); sys.stdout.flush()\n"
              "time.sleep(0.6)\nprint('68')\nsys.stdout.write('last, unended')\n")
    seen = []
    run_engine([sys.executable, "-c", script], tmp_path, tmp_path / "log.z", "test", 1, show_progress=False,
               on_line=lambda line: seen.append(line.rstrip("\n")))
    assert seen == ["cfdemrun: restart written at step 2268", "last, unended"]


def test_dem_rate_sums_every_loop_of_a_log(tmp_path):
    from cfdemrun.studies.bench.dem import loop_rate

    log = tmp_path / "log.liggghts"
    log.write_text("Step Atoms KinEng CPU\n"
                   "Loop time of 2 on 2 procs for 100 steps with 1000 atoms, finish time Wed Dec 16 2026\n"
                   "Pair  time (%) = 1.2 (60)\n"
                   "Loop time of 1 on 2 procs for 10 steps with 1000 atoms\n")
    rate = loop_rate(log)
    assert rate["particle_steps"] == 110_000 and rate["loop_s"] == 3
    assert rate["particle_steps_per_s_per_core"] == pytest.approx(110_000 / 3 / 2)
    # a stretch of steps: the loops that lie within it, counted from the first
    assert loop_rate(log, (100, 110))["particle_steps"] == 10_000 and loop_rate(log, (0, 100))["loop_s"] == 2
    log.write_text("ERROR: Lost atoms\n")
    with pytest.raises(ValueError, match="no 'Loop time'"):
        loop_rate(log)
