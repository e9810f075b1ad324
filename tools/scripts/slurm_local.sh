#!/usr/bin/env bash
# A private one-node Slurm cluster on this machine, for tests and for trying a study's Slurm
# scripts without a cluster (Debian 12: apt-get install slurm-wlm munge; run as root).
#   bash tools/scripts/slurm_local.sh start DIR    # munged, slurmctld, slurmd; waits for the node idle
#   bash tools/scripts/slurm_local.sh status DIR   # the daemons and sinfo
#   bash tools/scripts/slurm_local.sh stop DIR     # cancels the jobs, stops every daemon it started
#   bash tools/scripts/slurm_local.sh env DIR      # prints `export SLURM_CONF=DIR/slurm.conf`
# Everything lives under DIR: the munge key and socket, slurm.conf (ports of its own), state,
# spool, pid and log files (the sockets and spool in a /tmp/slurm_local.* folder of their own
# where DIR's path is too long for a socket). Nothing of a system Slurm or munge (/etc/slurm, /etc/munge,
# /run/munge, ports 6817/6818) is read or touched. The client tools (sbatch, squeue, sinfo...)
# reach this cluster with SLURM_CONF=DIR/slurm.conf.
# Exit codes: 0 ok; 1 a daemon did not start or the node did not come up (logs under DIR);
# 2 bad usage; 77 Slurm cannot run here (not root, a package missing), with the reason.
set -euo pipefail

usage() {
  echo "usage: bash tools/scripts/slurm_local.sh start|stop|status|env DIR" >&2
  exit 2
}
[ $# -eq 2 ] || usage
cmd=$1
dir=$2
case "$cmd" in start | stop | status | env) ;; *) usage ;; esac
# slurm.conf cannot hold a path with spaces, '=' or ','.
check_path() {
  case "$1" in *[[:space:]]* | *=* | *,*)
    echo "slurm_local: DIR: expected a path without spaces, '=' or ',' (slurm.conf), found '$1'" >&2
    exit 2
    ;;
  esac
}
check_path "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
check_path "$dir"
conf=$dir/slurm.conf
timeout_s=${SLURM_LOCAL_TIMEOUT:-45}
# The sockets (munged's, and slurmd's and its steps' in SlurmdSpoolDir) go to DIR/run, or to a
# short folder of their own where DIR is long (a socket's path has at most 107 bytes); that
# folder is named in DIR/rundir and removed by stop.
run=$dir/run
if [ -s "$dir/rundir" ]; then run=$(cat "$dir/rundir"); fi
sock=$run/munge.socket

say() { echo "slurm_local: $*" >&2; }

# Why Slurm cannot run here, or nothing.
cannot_run() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "not root (the daemons run as root with SlurmUser=root)"
    return
  fi
  local b
  for b in munged mungekey slurmctld slurmd sbatch sinfo squeue scontrol scancel; do
    if ! command -v "$b" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$b" ]; then
      echo "$b not found (apt-get install -y --no-install-recommends slurm-wlm munge)"
      return
    fi
  done
}

# Runs a Slurm client tool against this cluster.
client() { SLURM_CONF=$conf "$@"; }

pid_alive() { # pid_alive FILE: the pid in FILE runs
  [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

# A TCP port nobody listens on, from a start that depends on DIR.
free_port() { # free_port START
  local p=$1
  while ss -Hltn "sport = :$p" 2>/dev/null | grep -q .; do p=$((p + 1)); done
  echo "$p"
}

write_conf() {
  local host cpus mem node ctld_port slurmd_port seed
  host=$(hostname -s)
  node=$(slurmd -C 2>/dev/null | head -n 1)
  cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
  mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
  [ -n "$cpus" ] || cpus=$(nproc)
  [ -n "$mem" ] || mem=1000
  seed=$(($(cksum <<<"$dir" | cut -d' ' -f1) % 20000))
  ctld_port=$(free_port $((30000 + seed * 2)))
  slurmd_port=$(free_port $((ctld_port + 1)))
  # The node's sockets, cores and threads as slurmd -C found them (slurmd refuses a node whose
  # CPUs it cannot lay out), its memory a little below what it found (memory in use moves).
  local layout
  layout=$(grep -o 'Boards=[0-9]* SocketsPerBoard=[0-9]* CoresPerSocket=[0-9]* ThreadsPerCore=[0-9]*' \
    <<<"$node" || true)
  cat >"$conf" <<EOF
# A private one-node cluster written by tools/scripts/slurm_local.sh; everything under $dir.
ClusterName=flexride_local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$run/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
MessageTimeout=10
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus ${layout:+$layout }RealMemory=$((mem * 9 / 10)) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

start_munge() {
  mkdir -p "$dir/munge"
  chmod 0700 "$dir/munge"
  if [ ! -s "$dir/munge/munge.key" ]; then
    mungekey --create --keyfile="$dir/munge/munge.key" 2>/dev/null ||
      dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  fi
  chmod 0400 "$dir/munge/munge.key"
  munged --force --socket="$sock" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
    --seed-file="$dir/munge/munged.seed" >>"$dir/log/start.log" 2>&1 || {
    say "munged did not start: $(tail -n 3 "$dir/munge/munged.log" 2>/dev/null)"
    return 1
  }
  local _
  for _ in $(seq 50); do
    [ -S "$sock" ] && return 0
    sleep 0.1
  done
  say "munged's socket $sock did not appear"
  return 1
}

node_state() { client sinfo -h -N -o '%t' 2>/dev/null | head -n 1; }

do_start() {
  local why
  why=$(cannot_run)
  if [ -n "$why" ]; then
    say "cannot start Slurm: $why"
    exit 77
  fi
  if pid_alive "$dir/slurmctld.pid" || pid_alive "$dir/slurmd.pid"; then
    say "already running in $dir (stop it first)"
    exit 1
  fi
  mkdir -p "$dir/state" "$dir/log"
  chmod 0700 "$dir"
  if [ ! -s "$dir/rundir" ] && [ ${#run} -gt 60 ]; then
    mktemp -d /tmp/slurm_local.XXXXXX >"$dir/rundir"
    run=$(cat "$dir/rundir")
    sock=$run/munge.socket
  fi
  mkdir -p "$run/spool"
  chmod 0700 "$run"
  write_conf
  start_munge || exit 1
  slurmctld -f "$conf" >>"$dir/log/start.log" 2>&1 || {
    say "slurmctld did not start: $(tail -n 5 "$dir/log/slurmctld.log" 2>/dev/null)"
    exit 1
  }
  slurmd -f "$conf" >>"$dir/log/start.log" 2>&1 || {
    say "slurmd did not start: $(tail -n 5 "$dir/log/slurmd.log" 2>/dev/null)"
    exit 1
  }
  local t0 state=""
  t0=$(date +%s)
  while [ $(($(date +%s) - t0)) -lt "$timeout_s" ]; do
    state=$(node_state)
    case "$state" in
      idle) break ;;
      down* | drain* | unk*) client scontrol update nodename="$(hostname -s)" state=resume \
        >/dev/null 2>&1 || true ;;
    esac
    if ! pid_alive "$dir/slurmctld.pid" && [ $(($(date +%s) - t0)) -gt 3 ]; then
      say "slurmctld exited: $(tail -n 5 "$dir/log/slurmctld.log" 2>/dev/null)"
      exit 1
    fi
    sleep 0.3
  done
  if [ "$state" != idle ]; then
    say "the node is not idle after ${timeout_s} s (state '${state}'); logs under $dir/log"
    exit 1
  fi
  say "up in $(($(date +%s) - t0)) s: node $(hostname -s) idle; export SLURM_CONF=$conf"
}

# slurmstepd processes of this cluster: they hold its slurmd log or spool open.
our_stepds() {
  local p fd
  for p in $(pgrep -x slurmstepd 2>/dev/null || true); do
    for fd in /proc/"$p"/fd/*; do
      case "$(readlink "$fd" 2>/dev/null)" in "$dir"/* | "$run"/*)
        echo "$p"
        break
        ;;
      esac
    done
  done
}

# Sends TERM to the daemons of the pid files given, waits up to 10 s for them all, then KILL.
stop_pidfiles() { # stop_pidfiles FILE...
  local f pids=() p _ left
  for f in "$@"; do
    if pid_alive "$f"; then pids+=("$(cat "$f")"); fi
  done
  [ ${#pids[@]} -gt 0 ] || return 0
  kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 100); do
    left=()
    for p in "${pids[@]}"; do
      if kill -0 "$p" 2>/dev/null; then left+=("$p"); fi
    done
    [ ${#left[@]} -gt 0 ] || return 0
    sleep 0.1
  done
  say "${left[*]} did not stop on TERM: killed"
  kill -9 "${left[@]}" 2>/dev/null || true
}

do_stop() {
  if [ -f "$conf" ] && pid_alive "$dir/slurmctld.pid"; then
    client scancel --full --quiet --user=root >/dev/null 2>&1 || true
    local _
    for _ in $(seq 30); do
      [ -z "$(client squeue -h -t running,completing -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  local p
  stop_pidfiles "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"
  if [ -s "$dir/rundir" ]; then
    rm -rf "$run"
    rm -f "$dir/rundir"
  fi
  for p in $(our_stepds); do kill -9 "$p" 2>/dev/null || true; done
  say "stopped (state kept under $dir)"
}

do_status() {
  local rc=0 f
  for f in munge/munged slurmctld slurmd; do
    if pid_alive "$dir/$f.pid"; then
      echo "${f#munge/}: running ($(cat "$dir/$f.pid"))"
    else
      echo "${f#munge/}: not running"
      rc=1
    fi
  done
  [ $rc -eq 0 ] && client sinfo -N
  return $rc
}

case "$cmd" in
  start) do_start ;;
  stop) do_stop ;;
  status) do_status ;;
  env) echo "export SLURM_CONF=$conf" ;;
esac
