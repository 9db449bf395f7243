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
