#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for Furrow's tests and for
# trying `furrow run --executor slurm` without a cluster:
#
#   scripts/local-slurm.sh start    # prints: export SLURM_CONF=...
#   eval "$(scripts/local-slurm.sh env)"
#   furrow run graphs/examples/tour.yaml --executor slurm --out out/tour
#   scripts/local-slurm.sh stop
#
# Debian 12's slurm-wlm (22.05) and munge, run as root, everything (config,
# spool, state, logs, pid files, munge's socket) in one temporary folder,
# $FURROW_SLURM_DIR (default /tmp/furrow-slurm). `stop` stops exactly the
# daemons `start` started, by the pids it recorded; nothing is stopped by
# name, and a Slurm or munge already on the machine is left alone (this one
# has its own ports and socket).
set -euo pipefail
dir=${FURROW_SLURM_DIR:-/tmp/furrow-slurm}
ctld_port=${FURROW_SLURM_PORT:-16817}
slurmd_port=$((ctld_port + 1))
conf="$dir/slurm.conf"

say() { echo "local-slurm: $*" >&2; }
# shellcheck source=lib/pid-files.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib/pid-files.sh"

need_packages() {
  local missing=()
  for p in slurmctld slurmd slurm-client munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    say "missing Debian packages: ${missing[*]} (make deps installs them: deps/debian-packages.txt)"
    exit 3
  fi
  if [ "$(id -u)" -ne 0 ]; then
    say "starts munged and the Slurm daemons as root; run it as root"
    exit 3
  fi
}

write_conf() {
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  cat > "$conf" <<CONF
# Written by scripts/local-slurm.sh: a one-node cluster for Furrow.
ClusterName=furrowlocal
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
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
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
# Fast turnaround for tests: a cancelled task gets SIGTERM, then SIGKILL 5 s on.
KillWait=5
MinJobAge=600
MaxArraySize=1001
# Start a job as soon as its dependencies end and a CPU is free (the default
# waits up to 3 s a wave: 40 s instead of 16 for the tour).
SchedulerParameters=batch_sched_delay=0,sched_min_interval=200000
NodeName=$host CPUs=$cpus RealMemory=$(awk '/MemTotal/ {print int($2 / 1024) - 512}' /proc/meminfo) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  need_packages
  if alive "$dir/slurmctld.pid" && alive "$dir/slurmd.pid"; then
    say "already running in $dir"
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 0755 "$dir"
  if ! runuser -u munge -- test -x "$dir"; then
    say "munged runs as user munge and cannot reach $dir: make the folders above it searchable (chmod o+x), or set FURROW_SLURM_DIR elsewhere"
    exit 1
  fi
  # munged refuses a socket folder others may write to, and runs as munge.
  chown munge:munge "$dir/munge"
  chmod 0700 "$dir/munge"
  local key=/etc/munge/munge.key
  if [ ! -r "$key" ]; then
    key="$dir/munge/munge.key"
    [ -f "$key" ] || { dd if=/dev/urandom of="$key" bs=1 count=1024 status=none; chown munge:munge "$key"; chmod 0600 "$key"; }
  fi
  if ! alive "$dir/munge/munged.pid"; then
    runuser -u munge -- munged --force --socket="$dir/munge/munge.socket" --key-file="$key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  fi
  write_conf
  export SLURM_CONF=$conf
  alive "$dir/slurmctld.pid" || slurmctld -f "$conf"
  alive "$dir/slurmd.pid" || slurmd -f "$conf"
  # Up when the node takes jobs (a few seconds).
  for _ in $(seq 1 60); do
    state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
    case "$state" in
      idle*|mixed*|allocated*) say "up: node $(hostname -s), $(nproc) CPUs, state in $dir"; echo "export SLURM_CONF=$conf"; return 0 ;;
      down*|drain*) scontrol update nodename="$(hostname -s)" state=resume 2>/dev/null || true ;;
    esac
    sleep 0.5
  done
  say "the cluster did not come up; see $dir/slurmctld.log and $dir/slurmd.log"
  tail -5 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
  stop
  exit 1
}

stop() {
  stop_pid "$dir/slurmd.pid" slurmd
  stop_pid "$dir/slurmctld.pid" slurmctld
  stop_pid "$dir/munge/munged.pid" munged
}

status() {
  local up=0
  for d in slurmctld slurmd munge/munged; do
    if alive "$dir/$d.pid"; then echo "$(basename $d): running (pid $(cat "$dir/$d.pid"))"; else echo "$(basename $d): not running"; up=1; fi
  done
  [ $up -eq 0 ] && SLURM_CONF=$conf sinfo
  return $up
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|stop|status|env  (state in \$FURROW_SLURM_DIR, default /tmp/furrow-slurm)" >&2; exit 2 ;;
esac
