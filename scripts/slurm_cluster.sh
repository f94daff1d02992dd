#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for testing sharded runs (tests/cli/slurm.sh):
# munged, slurmctld and slurmd on localhost, auth/munge, one node with this machine's CPUs, all
# state in one directory. Needs root and Debian's slurm-wlm and munge (scripts/setup.sh).
# Usage: slurm_cluster.sh start|stop|status [STATE_DIR]
#   start  writes STATE_DIR/slurm.conf, starts the daemons and waits (at most 60 s) until the node
#          takes jobs; prints `export SLURM_CONF=STATE_DIR/slurm.conf` for the shell to eval.
#   stop   stops the daemons it started and removes STATE_DIR.
# STATE_DIR defaults to $FACEMOTE_SLURM_DIR or /tmp/facemote-slurm; ports to 6817/6818
# ($FACEMOTE_SLURM_PORT and the next one).
set -euo pipefail
action=${1:-}
dir=${2:-${FACEMOTE_SLURM_DIR:-/tmp/facemote-slurm}}
port=${FACEMOTE_SLURM_PORT:-6817}
die() { echo "slurm_cluster.sh: $*" >&2; exit 1; }

write_config() {
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  cat >"$dir/slurm.conf" <<EOF
ClusterName=facemote
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  [ -f "$dir/munge.key" ] || dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge.key"
  munged --force --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" \
    || die "munged did not start: $(tail -3 "$dir/log/munged.log" 2>/dev/null)"
}

# Waits until sinfo reports the node idle, or fails with the daemons' last log lines.
wait_for_node() {
  local state=""
  for _ in $(seq 120); do
    state=$(SLURM_CONF="$dir/slurm.conf" sinfo -h -o %T 2>/dev/null | head -1 || true)
    [ "$state" = idle ] && return 0
    sleep 0.5
  done
  die "the node did not become idle within 60 s (state '${state:-none}'): slurmctld:
$(tail -5 "$dir/log/slurmctld.log" 2>/dev/null)
slurmd:
$(tail -5 "$dir/log/slurmd.log" 2>/dev/null)"
}

start() {
  [ "$(id -u)" -eq 0 ] || die "start needs root (the daemons run as root)"
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || die "$tool missing: scripts/setup.sh installs slurm-wlm and munge"
  done
  [ -e "$dir/slurmctld.pid" ] && die "$dir holds a running cluster; stop it first"
  write_config
  start_munge
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -i || die "slurmctld did not start: $(tail -5 "$dir/log/slurmctld.log" 2>/dev/null)"
  slurmd || die "slurmd did not start: $(tail -5 "$dir/log/slurmd.log" 2>/dev/null)"
  wait_for_node
  echo "export SLURM_CONF=$dir/slurm.conf"
}

# Stops the daemon whose pid file is $1, waiting up to 10 s for it to exit.
stop_daemon() {
  local pidfile=$1 pid
  [ -f "$pidfile" ] || return 0
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null || true
}

stop() {
  stop_daemon "$dir/slurmd.pid"
  stop_daemon "$dir/slurmctld.pid"
  stop_daemon "$dir/munged.pid"
  rm -rf "$dir"
}

case $action in
  start) start ;;
  stop) stop ;;
  status) SLURM_CONF="$dir/slurm.conf" sinfo ;;
  *) die "usage: slurm_cluster.sh start|stop|status [STATE_DIR]" ;;
esac
