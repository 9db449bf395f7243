"""Slurm, the batch system of most clusters this field runs on: submit a job script, ask for the
state of its jobs. Only the command-line tools are used (sbatch, squeue, sacct), so any Slurm
whose commands are on PATH will do; SLURM_CONF in the environment selects another cluster.
"""
from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from cfdemrun import claim
from cfdemrun.errors import RunError

# A job in one of these states will still run (or is running); any other state is final.
ACTIVE = {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "REQUEUED", "RESIZING", "SUSPENDED", "STAGE_OUT"}

TIME = re.compile(r"\d+(:\d{1,2}){0,2}|\d+-\d{1,2}(:\d{1,2}){0,2}")
# The job's warning before its time limit (sbatch --signal=B:USR1@LEAD, to the batch shell, which
# the job script replaces by cfdemrun): a quarter of the limit, 15 s to 5 min, 2 min where the
# limit is the partition's. slurmctld looks every 30 s, so the warning comes up to 30 s (the man
# page says 60) early; stopping takes the engines' grace (process.GRACE_S, 10 s) at most.
WARNING = "USR1"
WARNING_LEAD_S = (15, 300, 120)


@dataclass(frozen=True)
class BatchOptions:
    """What a user may ask of the cluster; None leaves it to the cluster's defaults."""

    time: str | None = None       # --time, e.g. 02:00:00
    partition: str | None = None  # --partition
    account: str | None = None    # --account

    def problems(self) -> list[str]:
        if self.time is not None and not TIME.fullmatch(self.time):
            return [f"--time: {self.time!r} is not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)"]
        return []

    def directives(self) -> list[str]:
        given = {"time": self.time, "partition": self.partition, "account": self.account}
        return [f"#SBATCH --{k}={shlex.quote(v)}" for k, v in given.items() if v]

    def warning_lead_s(self) -> int:
        low, high, unknown = WARNING_LEAD_S
        return unknown if self.time is None else int(min(high, max(low, seconds(self.time) // 4)))


def seconds(time_limit: str) -> int:
    """A Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS) in seconds."""
    days, _, rest = time_limit.rpartition("-")
    parts = [int(p) for p in rest.split(":")]
    if days:  # D-HH[:MM[:SS]]
        h, m, s = (parts + [0, 0])[:3]
    else:     # MM, MM:SS or HH:MM:SS
        h, m, s = parts if len(parts) == 3 else [0, *(parts + [0])[:2]]
    return ((int(days or 0) * 24 + h) * 60 + m) * 60 + s


def this_job() -> str | None:
    """The id of the job this process runs in (an array task's own id); None outside Slurm."""
    return os.environ.get("SLURM_JOB_ID")


def chain(job: str) -> str:
    """Submit a copy of the running job's script (as Slurm holds it) that starts when this job
    ends; an array task's copy runs that task alone. Returns the new job's id. (scontrol requeue
    would keep the id, but holds a requeued job back for minutes.)"""
    script = subprocess.run([_tool("scontrol"), "write", "batch_script", job, "-"], capture_output=True, text=True)
    if script.returncode != 0:
        raise RunError(f"scontrol write batch_script {job} exited {script.returncode}: {script.stderr.strip()[-300:]}")
    cmd = [_tool("sbatch"), "--parsable", f"--dependency=afterany:{job}"]
    if os.environ.get("SLURM_ARRAY_TASK_ID"):
        cmd.append(f"--array={os.environ['SLURM_ARRAY_TASK_ID']}")
    # the new job's environment is this one's, less what Slurm set for this job
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "SBATCH_")) or k == "SLURM_CONF"}
    done = subprocess.run(cmd, input=script.stdout, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise RunError(f"{' '.join(cmd)} exited {done.returncode}: {(done.stderr or done.stdout).strip()[-300:]}")
    return done.stdout.strip().split(";")[0]


def cfdemrun_command() -> str:
    """This very cfdemrun, by its interpreter's absolute path: a compute node's PATH need not
    hold a cfdemrun, or may hold another one."""
    return f"{shlex.quote(sys.executable)} -m cfdemrun"


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise RunError(f"{name} not found on PATH: is this a Slurm login node? (Debian: apt install slurm-client)")
    return path


def require() -> None:
    """Before anything is written: the commands a submission needs are here."""
    for name in ("sbatch", "squeue"):
        _tool(name)


def submit(script: Path) -> str:
    """sbatch the script from its own directory; returns the job id."""
    cmd = [_tool("sbatch"), "--parsable", str(script)]
    done = subprocess.run(cmd, cwd=script.parent, capture_output=True, text=True)
    if done.returncode != 0:
        raise RunError(f"{' '.join(cmd)} (in {script.parent}) exited {done.returncode}: "
                       f"{(done.stderr or done.stdout).strip()[-500:]}")
    return done.stdout.strip().split(";")[0]  # "id" or "id;cluster"


def job_states(job_ids: list[str]) -> dict[str, str]:
    """State of every job and array task Slurm still knows: {'12': 'RUNNING', '13_0': 'FAILED'}.
    squeue knows the jobs of the last minutes (MinJobAge); sacct, where the cluster keeps
    accounting, the older ones. A job neither knows is left out."""
    states: dict[str, str] = {}
    if not job_ids:
        return states
    for jid in job_ids:  # one by one: squeue refuses the whole list when one id is forgotten
        out = subprocess.run([_tool("squeue"), "-h", "-r", "-t", "all", "-j", jid, "-o", "%i|%T"],
                             capture_output=True, text=True)
        states |= _parse(out.stdout) if out.returncode == 0 else {}
    missing = [j for j in job_ids if not any(k == j or k.startswith(j + "_") for k in states)]
    if missing and shutil.which("sacct"):
        out = subprocess.run(["sacct", "-n", "-P", "-X", "-j", ",".join(missing), "-o", "JobID,State"],
                             capture_output=True, text=True)
        if out.returncode == 0:  # "Slurm accounting storage is disabled" exits 1
            states |= {k: v.split()[0] for k, v in _parse(out.stdout).items() if "[" not in k}
    return states


def _parse(text: str) -> dict[str, str]:
    pairs = (line.split("|", 1) for line in text.splitlines() if "|" in line)
    return {jid.strip(): state.strip() for jid, state in pairs}


# ---- the claim of a job that waits in the queue -----------------------------------------------
def queued_record(job: str) -> dict:
    """What a run directory's claim file says while the job submitted into it waits: a running
    job holds the claim itself (cfdemrun.claim), a queued one has no process to hold it."""
    return {"slurm_job": job, "queued": True, "submitted": time.strftime("%Y-%m-%d %H:%M:%S"),
            "command": claim.this_process()["command"]}


def queued_line(out: Path, record: dict | None = None) -> str | None:
    """The refusal of a command into out while the Slurm job recorded there as queued is still
    queued or running (not this very job); None otherwise, or where Slurm cannot be asked."""
    record = claim.recorded(out) if record is None else record
    job = str(record.get("slurm_job", ""))
    if not record.get("queued") or not job or job == os.environ.get("SLURM_JOB_ID"):
        return None
    if shutil.which("squeue") is None:
        return None
    state = next((s for k, s in job_states([job]).items() if k == job or k.startswith(job + "_")), None)
    if state not in ACTIVE:
        return None
    return (f"{Path(out).resolve()}: being run by Slurm job {job} ({state}, submitted {record.get('submitted', '?')}); "
            f"wait for it or scancel {job}")
