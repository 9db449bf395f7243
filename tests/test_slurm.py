"""Sweeps and scenes on a real Slurm: a one-node cluster on this machine (scripts/local_slurm.sh,
Debian's slurm-wlm and munge), started for this module and stopped after it."""
import json
import os
import socket
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.engines.slurm import ACTIVE, job_states
from cfdemrun.studies.sweep import RUN, load_sweep, resolve

from small_scenes import TINY, as_sets, needs_liggghts, wait_until

# a one-node cluster of the machine's cores, jobs against its time limits: the machine to itself
pytestmark = pytest.mark.cores(2)

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "local_slurm.sh"
TINY_SETS = as_sets(TINY)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """SLURM_CONF of a running one-node cluster with this machine's cores. Where it cannot start
    (not root and no sudo, no packages) the tests skip, except where CFDEMRUN_REQUIRE_SLURM is
    set (CI): there they fail."""
    d = tmp_path_factory.mktemp("slurm")
    env = os.environ | {"SLURMCTLD_PORT": str(_free_port()), "SLURMD_PORT": str(_free_port())}
    started = subprocess.run(["bash", str(SCRIPT), "start", str(d)], env=env, capture_output=True, text=True)
    if started.returncode != 0:
        reason = f"the local Slurm did not start ({SCRIPT} start): {(started.stderr or started.stdout)[-400:]}"
        if os.environ.get("CFDEMRUN_REQUIRE_SLURM"):
            pytest.fail(reason)
        pytest.skip(reason)
    before = os.environ.get("SLURM_CONF")
    os.environ["SLURM_CONF"] = str(d / "slurm.conf")
    yield d
    subprocess.run(["bash", str(SCRIPT), "stop", str(d)], check=False)
    if before is None:
        os.environ.pop("SLURM_CONF", None)
    else:
        os.environ["SLURM_CONF"] = before


def invoke(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def write_sweep(tmp_path, grid):
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "base": TINY, "grid": grid}))
    return path


def jobs_idle(*job_ids) -> bool:
    return not any(s in ACTIVE for s in job_states(list(job_ids)).values())


def submitted_job(output: str) -> str:
    return output.split("submitted Slurm job ", 1)[1].split(":")[0]


@needs_liggghts
@pytest.mark.engine
def test_a_sweep_submitted_to_slurm_gives_the_local_executors_summary(cluster, tmp_path):
    path = write_sweep(tmp_path, {"material.friction_wall": [0.1, 0.6]})
    res = invoke("sweep", path, "--out", tmp_path / "slurm", "--submit", "--time", "00:10:00")
    assert res.exit_code == 0, res.output
    job = submitted_job(res.output)
    script = (tmp_path / "slurm" / "sweep.sbatch").read_text()
    assert "#SBATCH --array=0-1\n" in script and "#SBATCH --time=00:10:00\n" in script
    assert " -m cfdemrun run " in script and script.split("exec ", 1)[1].startswith("/")  # this interpreter
    # queued or running while it runs
    first = invoke("sweep", path, "--out", tmp_path / "slurm", "--collect")
    assert first.exit_code == 0, first.output
    wait_until(lambda: jobs_idle(job))
    res = invoke("sweep", path, "--out", tmp_path / "slurm", "--collect")
    assert res.exit_code == 0 and "2 done" in res.output, res.output
    batch = pd.read_csv(tmp_path / "slurm" / "summary.csv")

    res = invoke("sweep", path, "--out", tmp_path / "local", "--np", "1", "--jobs", "1")
    assert res.exit_code == 0, res.output
    local = pd.read_csv(tmp_path / "local" / "summary.csv")
    assert set(batch["state"]) == {"done"} and batch["wall_time_s"].gt(0).all()
    assert batch["slurm_segments"].eq(1).all()  # well within its time: one job each
    pd.testing.assert_frame_equal(batch.drop(columns=["wall_time_s", "slurm_segments"]),
                                  local.drop(columns="wall_time_s"))
    # submitted again: nothing left to do
    res = invoke("sweep", path, "--out", tmp_path / "slurm", "--submit")
    assert res.exit_code == 0 and "nothing to submit" in res.output, res.output


@needs_liggghts
@pytest.mark.engine
def test_a_failed_point_is_reported_with_its_log_and_only_it_is_submitted_again(cluster, tmp_path):
    path = write_sweep(tmp_path, {"material.friction_wall": [0.2, 0.5]})
    out = tmp_path / "out"
    sweep = load_sweep(path)
    bad, good = (p.key for p in resolve(sweep.base, sweep.points, 1))
    (out / bad).mkdir(parents=True)
    (out / bad / RUN).write_text("a file where the run directory should be\n")  # the point's job must fail
    res = invoke("sweep", path, "--out", out, "--submit")
    assert res.exit_code == 0, res.output
    wait_until(lambda: jobs_idle(submitted_job(res.output)))
    res = invoke("sweep", path, "--out", out, "--collect")
    assert res.exit_code == 3, res.output  # a failed point
    table = pd.read_csv(out / "summary.csv").set_index("point")
    assert table.loc[good, "state"] == "done" and table.loc[bad, "state"] == "failed"
    error = table.loc[bad, "error"]
    log = Path(error.split("; log ", 1)[1].split(":", 1)[0])
    assert "FAILED" in error and log.exists() and "--out" in log.read_text()
    assert f"{bad}: failed" in res.output

    (out / bad / RUN).unlink()
    done_before = (out / good / RUN / "summary.json").stat().st_mtime_ns
    res = invoke("sweep", path, "--out", out, "--submit")
    assert res.exit_code == 0 and "1 point(s)" in res.output, res.output
    assert (out / "sweep.sbatch").read_text().count(bad) == 1 and good not in (out / "sweep.sbatch").read_text()
    wait_until(lambda: jobs_idle(submitted_job(res.output)))
    res = invoke("sweep", path, "--out", out, "--collect")
    assert res.exit_code == 0 and "2 done" in res.output, res.output
    assert (out / good / RUN / "summary.json").stat().st_mtime_ns == done_before


@needs_liggghts
@pytest.mark.engine
def test_a_cancelled_scene_job_resumes_from_its_last_restart_when_submitted_again(cluster, tmp_path):
    out = tmp_path / "run"
    args = ["collapse", "--np", "2", "--out", out, "--executor", "slurm",
            *[a for s in TINY_SETS + ["end_T=24"] for a in ("--set", s)]]
    res = invoke(*args)
    assert res.exit_code == 0, res.output
    job = submitted_job(res.output)
    again = invoke(*args, "--resume")
    assert again.exit_code == 2 and f"being run by Slurm job {job}" in again.output, again.output

    log = out / "log.release"
    wait_until(lambda: log.exists() and log.read_text().count("restart written at step") >= 4, 120,
               "the release's fourth restart", every_s=0.5)
    subprocess.run(["scancel", job], check=True)
    wait_until(lambda: jobs_idle(job), 60, "the cancel", every_s=0.5)
    assert not (out / "summary.json").exists()
    assert job_states([job])[job] == "CANCELLED"

    res = invoke(*args, "--resume")
    assert res.exit_code == 0, res.output
    wait_until(lambda: jobs_idle(submitted_job(res.output)))
    assert (out / "status.json").exists() and '"state": "done"' in (out / "status.json").read_text()
    resumed = list(out.glob("log.release.until_*"))
    assert len(resumed) == 1 and int(resumed[0].name.rsplit("_", 1)[1]) > 0  # went on from a restart
    assert "on 2 procs" in log.read_text()  # both ranks of the allocation
    runout = pd.read_csv(out / "runout.csv")
    assert runout["T"].is_monotonic_increasing and runout["T"].iloc[-1] == pytest.approx(24, abs=0.1)
    assert (out / "slurm" / f"slurm-{job}.out").exists()


@pytest.mark.parametrize("command", [["collapse"], ["sweep", "SWEEP", "--submit"]])
def test_a_submission_without_slurm_or_with_a_bad_time_is_refused_before_anything_is_written(
        tmp_path, monkeypatch, command):
    path = write_sweep(tmp_path, {"material.friction_wall": [0.3]})
    command = [str(path) if c == "SWEEP" else c for c in command]
    out = tmp_path / "out"
    bad_time = invoke(*command, "--out", out, "--executor", "slurm", "--time", "2h")
    assert bad_time.exit_code == 2 and "--time: '2h' is not a Slurm time" in bad_time.output
    monkeypatch.setenv("PATH", str(tmp_path))  # no sbatch, no squeue
    no_slurm = invoke(*command, "--out", out, "--executor", "slurm")
    assert no_slurm.exit_code == 3 and "sbatch not found on PATH" in no_slurm.output, no_slurm.output
    assert not out.exists()


@needs_liggghts
@pytest.mark.engine
def test_jobs_past_their_time_limit_go_on_in_segments_until_the_run_is_done(cluster, tmp_path):
    """A scene job and a sweep's array task, each given one minute for a run of about two: warned
    ahead of the limit (15 to 45 s into it, slurmctld looks every 30 s), each stops and chains
    its next segment, which resumes from the restart."""
    # ~0.45 s of DEM a unit of T on an idle core (27 s to T = 60 finished in one segment, once):
    # ~70 s, well past the latest warning; a restart every unit of T
    long_run = TINY | {"end_T": 150}
    scene = tmp_path / "scene"
    res = invoke("collapse", "--np", "1", "--out", scene, "--executor", "slurm", "--time", "1",
                 *[a for s in as_sets(long_run) for a in ("--set", s)])
    assert res.exit_code == 0, res.output
    assert "#SBATCH --signal=B:USR1@15\n" in (scene / "slurm" / "job.sbatch").read_text()
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "base": long_run, "grid": {"material.friction_wall": [0.4]}}))
    sweep = tmp_path / "sweep"
    res = invoke("sweep", path, "--out", sweep, "--submit", "--time", "1", "--np", "1")
    assert res.exit_code == 0, res.output

    def status(run: Path) -> dict:
        return json.loads((run / "status.json").read_text()) if (run / "status.json").exists() else {}

    point = next(d for d in sweep.iterdir() if (d / "params.yaml").exists()) / RUN
    wait_until(lambda: all(status(r).get("state") in ("done", "failed") for r in (scene, point)), 600,
               "both runs' end")
    wait_until(lambda: jobs_idle(*[j["job"] for f in (scene / "slurm" / "slurm.json", sweep / "slurm.json")
                                   for j in json.loads(f.read_text())["jobs"]]), 60, "the last segments' end")
    for run in (scene, point):
        s = status(run)
        assert s["state"] == "done", s.get("error")
        ended = [seg["ended"] for seg in s["slurm_segments"]]
        assert len(ended) >= 2 and set(ended[:-1]) == {"time limit"} and ended[-1] == "done", ended
        runout = pd.read_csv(run / "runout.csv")
        assert runout["T"].is_monotonic_increasing and runout["T"].iloc[-1] == pytest.approx(150, abs=0.1)
        assert json.loads((run / "summary.json").read_text())["particles"]["conserved"]
    res = invoke("sweep", path, "--out", sweep, "--collect", "--np", "1")
    assert res.exit_code == 0 and "1 done" in res.output, res.output
    table = pd.read_csv(sweep / "summary.csv")
    assert table["slurm_segments"].iloc[0] == len(status(point)["slurm_segments"])
