#!/usr/bin/env bash
# Runs a study with GNU parallel, on this machine or over ssh on a list of hosts: one
#   flexride sweep STUDY --shard K/N --out OUT_DIR
# per shard, then `flexride sweep-merge OUT_DIR` here.
#   bash tools/scripts/sweep_parallel.sh STUDY OUT_DIR HOSTS_FILE|- [JOBS]
# HOSTS_FILE: GNU parallel's --sshloginfile (one host a line, `8/user@host` to run 8 shards at
# once there, `:` for this machine); the hosts must see OUT_DIR, the study and flexride at the
# same paths (a shared file system) and be reachable by ssh without a password.
# `-`: this machine only. JOBS: shards run at once per host (default: this machine's cores
# with `-`, else 1, or the count a line of HOSTS_FILE gives). The study is split into
# SWEEP_SHARDS shards (default: JOBS times the number of hosts), each shard a process of its
# own. flexride is $FLEXRIDE, else build/tools/flexride of this source tree. A rerun skips the
# cases that finished. GNU parallel's job log goes to OUT_DIR.parallel.log.
# Exit codes: 0 every shard and the merge ended well; 1 a shard or the merge failed (the merge
# still runs after a failed shard, and says what is missing); 2 bad usage.
set -euo pipefail

usage() {
  echo "usage: bash tools/scripts/sweep_parallel.sh STUDY OUT_DIR HOSTS_FILE|- [JOBS]" >&2
  exit 2
}
[ $# -ge 3 ] && [ $# -le 4 ] || usage
study=$1
out=$2
hosts=$3
jobs=${4:-}
[ -f "$study" ] || {
  echo "sweep_parallel: STUDY: expected a study file, found no file '$study'" >&2
  exit 2
}
if [ -n "$jobs" ] && ! [[ $jobs =~ ^[1-9][0-9]*$ ]]; then
  echo "sweep_parallel: JOBS: expected a whole number >= 1, found '$jobs'" >&2
  exit 2
fi
if [ "$hosts" != - ] && [ ! -f "$hosts" ]; then
  echo "sweep_parallel: HOSTS_FILE: expected a file of ssh logins or '-', found '$hosts'" >&2
  exit 2
fi
command -v parallel >/dev/null 2>&1 || {
  echo "sweep_parallel: GNU parallel not found (apt-get install parallel)" >&2
  exit 1
}

# shellcheck source=tools/scripts/sweep_common.sh
source "$(dirname "$0")/sweep_common.sh"
sweep_paths sweep_parallel

par=(parallel --halt never --joblog "$out.parallel.log" --line-buffer --tagstring 'shard {}')
if [ "$hosts" = - ]; then
  nhosts=1
  jobs=${jobs:-$(nproc)}
  par+=(--jobs "$jobs")
else
  hosts=$(sweep_abs "$hosts")
  nhosts=$(grep -cvE '^[[:space:]]*(#|$)' "$hosts" || true)
  [ "$nhosts" -ge 1 ] || {
    echo "sweep_parallel: HOSTS_FILE: expected at least one host, found none in $hosts" >&2
    exit 2
  }
  par+=(--sshloginfile "$hosts" --workdir "$PWD")
  if [ -n "$jobs" ]; then par+=(--jobs "$jobs"); else jobs=1; fi
fi
shards=${SWEEP_SHARDS:-$((jobs * nhosts))}
[[ $shards =~ ^[1-9][0-9]*$ ]] || {
  echo "sweep_parallel: SWEEP_SHARDS: expected a whole number >= 1, found '$shards'" >&2
  exit 2
}

echo "sweep_parallel: $shards shards of $study on $nhosts host(s), $jobs at once each" >&2
set +e
"${par[@]}" "$(printf '%q' "$flexride")" sweep "$(printf '%q' "$study")" --shard "{}/$shards" \
  --out "$(printf '%q' "$out")" ::: $(seq 1 "$shards")
failed=$?
"$flexride" sweep-merge "$out"
merged=$?
set -e
if [ $failed -ne 0 ]; then
  echo "sweep_parallel: $failed shard(s) failed (see $out.parallel.log)" >&2
  exit 1
fi
[ $merged -eq 0 ] || exit 1
