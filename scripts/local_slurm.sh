#!/usr/bin/env bash
# A one-node Slurm cluster on this machine for the tests: munged, slurmctld and slurmd as root,
# one partition with this machine's cores, its configuration and logs in DIR (not /etc/slurm).
#   scripts/local_slurm.sh install          Debian's slurm-wlm and munge (skipped when present)
#   scripts/local_slurm.sh start DIR        write DIR/slurm.conf, start the daemons, wait for the node
#   scripts/local_slurm.sh stop DIR         stop what start started
# After start, commands see the cluster with SLURM_CONF=DIR/slurm.conf. The ports are
# SLURMCTLD_PORT and SLURMD_PORT (default 6917, 6918): two clusters at once need two pairs.
set -euo pipefail
cmd=${1:?usage: local_slurm.sh install|start DIR|stop DIR}

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

install() {
    local missing=""
    for p in slurm-wlm munge; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
    done
    if [ -n "$missing" ]; then
        echo "local_slurm: installing Debian packages:$missing"
        # The packages' own services must not start: this script starts its daemons itself.
        $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing >/dev/null \
          || { $SUDO apt-get update -q >/dev/null && \
               $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing >/dev/null; }
    fi
}

start() {
    local dir host cpus
    dir=$(mkdir -p "$1" && cd "$1" && pwd)
    host=$(hostname -s)
    cpus=$(nproc)
    mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
    # munge: its own socket and key in DIR, so a munged of the system is left alone.
    if [ ! -f "$dir/munge/munge.key" ]; then
        dd if=/dev/urandom of="$dir/munge/munge.key" bs=128 count=1 status=none
        chmod 400 "$dir/munge/munge.key"
    fi
    $SUDO munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed"
    cat > "$dir/slurm.conf" <<EOF
# Written by scripts/local_slurm.sh: a one-node test cluster.
ClusterName=cfdemrun-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=${SLURMCTLD_PORT:-6917}
SlurmdPort=${SLURMD_PORT:-6918}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$dir/slurm.conf"
    $SUDO env SLURM_CONF="$SLURM_CONF" slurmctld -i
    $SUDO env SLURM_CONF="$SLURM_CONF" slurmd
    for _ in $(seq 60); do
        if sinfo -h -N -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
            echo "local_slurm: node $host up with $cpus CPUs (SLURM_CONF=$SLURM_CONF)"
            return 0
        fi
        sleep 1
    done
    echo "local_slurm: the node did not come up in 60 s; see $dir/slurmctld.log and $dir/slurmd.log" >&2
    tail -n 5 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
    stop "$dir"
    return 1
}

stop() {
    local dir=$1
    for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
        if [ -f "$pidfile" ]; then
            $SUDO kill "$(cat "$pidfile")" 2>/dev/null || true
        fi
    done
    for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
        for _ in $(seq 20); do
            [ -f "$pidfile" ] && kill -0 "$(cat "$pidfile")" 2>/dev/null || break
            sleep 0.5
        done
    done
}

case "$cmd" in
    install) install ;;
    start) install; start "${2:?start needs DIR}" ;;
    stop) stop "${2:?stop needs DIR}" ;;
    *) echo "local_slurm: unknown command $cmd" >&2; exit 2 ;;
esac
