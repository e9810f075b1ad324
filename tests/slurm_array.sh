#!/usr/bin/env bash
# A real one-node Slurm (tools/scripts/slurm_local.sh: munged, slurmctld, slurmd in a private folder)
# runs a job array and a job that depends on it:
#   part 1: `sbatch --array=0-3` of a script that writes one file per task (its task id and a
#           value computed from it), then a job with --dependency=afterok on the array that
#           merges them; the merged file must equal what a plain loop over the same script
#           gives, and the merge must have seen all four task files (the dependency held);
#           an array with a failing task must leave its afterok merge cancelled, not run.
#   part 2: tools/scripts/sweep_slurm.sh (3 array tasks and the merge) and tools/scripts/sweep_parallel.sh
#           (3 shards, 2 at once) run a study; each merged table (*.csv in the output folder)
#           must equal the single-process run's bit for bit. First with a stand-in for
#           `flexride sweep`/`sweep-merge` (same interface; a case run twice or missing fails),
#           then, only where `flexride sweep --help` exits 0, with flexride itself on
#           tests/sweep/slurm_study.yaml (or $SLURM_TEST_STUDY).
# Exit 77 (skipped) where Slurm cannot start here: not root, slurm-wlm or munge not installed
# (and, outside CI, a daemon that does not come up). Slurm is stopped on every exit.
#   bash tests/slurm_array.sh FLEXRIDE SOURCE_DIR WORK_DIR
set -euo pipefail
[ $# -eq 3 ] || {
  echo "usage: bash tests/slurm_array.sh FLEXRIDE SOURCE_DIR WORK_DIR" >&2
  exit 2
}
flexride=$1
src=$(cd "$2" && pwd)
work=$3
slurm_local=$src/tools/scripts/slurm_local.sh

# A run killed before its cleanup may have left its daemons: stop them before the folder goes.
if [ -f "$work/slurm/slurm.conf" ]; then bash "$slurm_local" stop "$work/slurm" >/dev/null 2>&1 || true; fi
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
sd=$work/slurm
t_start=$(date +%s)

cleanup() {
  local rc=$?
  bash "$slurm_local" stop "$sd" >/dev/null 2>&1 || true
  if [ $rc -ne 0 ] && [ $rc -ne 77 ] && [ -d "$sd/log" ]; then
    echo "--- slurm logs (last lines) ---" >&2
    tail -n 15 "$sd"/log/*.log "$sd"/munge/munged.log >&2 2>/dev/null || true
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "slurm_array: FAIL: $*" >&2
  exit 1
}

set +e
bash "$slurm_local" start "$sd"
rc=$?
set -e
if [ $rc -eq 77 ]; then
  echo "slurm_array: SKIPPED: Slurm cannot start here (see the reason above)"
  exit 77
elif [ $rc -ne 0 ]; then
  if [ "${CI:-}" = true ]; then fail "the local Slurm did not come up (exit $rc)"; fi
  echo "slurm_array: SKIPPED: the local Slurm did not come up (exit $rc; logs above)"
  exit 77
fi
export SLURM_CONF=$sd/slurm.conf
echo "slurm_array: Slurm up after $(($(date +%s) - t_start)) s"

job_state() { # job_state ID: COMPLETED, CANCELLED, FAILED... (Slurm keeps it MinJobAge s)
  scontrol show job -o "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'
}

# The sbatch calls end in a bounded time even if a job never runs.
wait_s=${SLURM_TEST_WAIT:-90}

# --- part 1: an array and a dependent merge ---------------------------------------------------
p1=$work/array
mkdir -p "$p1/tasks"
cat >"$p1/task.sh" <<'EOF'
#!/bin/bash
# One array task: task id i -> the sum of k*k mod 7919 for k = 1 .. 1000*(i+1).
set -eu
i=$SLURM_ARRAY_TASK_ID
v=$(awk -v n=$((1000 * (i + 1))) 'BEGIN { s = 0; for (k = 1; k <= n; k++) s = (s + k * k) % 7919; print s }')
printf '%d %s\n' "$i" "$v" >"$1/task_$i.tmp"
mv "$1/task_$i.tmp" "$1/task_$i.txt"
EOF
cat >"$p1/merge.sh" <<'EOF'
#!/bin/bash
# The merge: every task's line in task order, and how many task files it found.
set -eu
n=$(ls "$1"/task_*.txt | wc -l)
{ echo "tasks $n"; for f in $(ls "$1"/task_*.txt | sort -V); do cat "$f"; done; } >"$2"
EOF
chmod +x "$p1/task.sh" "$p1/merge.sh"

# The reference: the same script in a plain loop.
mkdir -p "$p1/loop"
for i in 0 1 2 3; do SLURM_ARRAY_TASK_ID=$i "$p1/task.sh" "$p1/loop"; done
"$p1/merge.sh" "$p1/loop" "$p1/expected.txt"

array_id=$(sbatch --parsable --array=0-3 --job-name=fr_array -o "$p1/task_%a.out" \
  "$p1/task.sh" "$p1/tasks")
array_id=${array_id%%;*}
[[ $array_id =~ ^[0-9]+$ ]] || fail "sbatch --array gave no job id: '$array_id'"
set +e
timeout "$wait_s" sbatch --parsable --wait --job-name=fr_merge \
  --dependency=afterok:"$array_id" --kill-on-invalid-dep=yes -o "$p1/merge.out" \
  "$p1/merge.sh" "$p1/tasks" "$p1/merged.txt" >"$p1/merge_id.txt"
rc=$?
set -e
[ $rc -eq 0 ] || fail "the merge job (after array job $array_id) ended with $rc; $(squeue -h 2>&1)"
merge_id=$(sed -n 's/^\([0-9]*\).*/\1/p' "$p1/merge_id.txt")
state=$(job_state "$merge_id")
[ "$state" = COMPLETED ] || fail "the merge job '$merge_id' is '$state', expected COMPLETED"
[ -s "$p1/merged.txt" ] || fail "the merge job wrote no $p1/merged.txt"
cmp -s "$p1/expected.txt" "$p1/merged.txt" || {
  diff "$p1/expected.txt" "$p1/merged.txt" >&2 || true
  fail "the merged array result differs from the plain loop's"
}
grep -qx 'tasks 4' "$p1/merged.txt" || fail "the merge did not see the 4 task files"
echo "slurm_array: part 1 ok: array job $array_id (4 tasks) and its afterok merge equal the" \
  "plain loop ($(tr '\n' ' ' <"$p1/merged.txt"))"

# A task that fails holds the afterok merge back: Slurm cancels it and it writes nothing.
mkdir -p "$p1/bad"
bad_id=$(sbatch --parsable --array=0-1 --job-name=fr_bad -o /dev/null \
  --wrap '[ "$SLURM_ARRAY_TASK_ID" -eq 0 ] || exit 3')
bad_id=${bad_id%%;*}
set +e
timeout "$wait_s" sbatch --parsable --wait --job-name=fr_bad_merge \
  --dependency=afterok:"$bad_id" --kill-on-invalid-dep=yes -o /dev/null \
  "$p1/merge.sh" "$p1/tasks" "$p1/bad/merged.txt" >"$p1/bad/merge_id.txt" 2>"$p1/bad/sbatch.err"
rc=$?
set -e
# (sbatch --wait returns 0 for a job cancelled before it ran: its state tells.)
[ $rc -ne 124 ] || fail "the merge after a failed array task was neither run nor cancelled"
bad_merge=$(sed -n 's/^\([0-9]*\).*/\1/p' "$p1/bad/merge_id.txt")
state=$(job_state "$bad_merge")
[ "$state" = CANCELLED ] ||
  fail "the merge job '$bad_merge' after a failed array task is '$state', expected CANCELLED"
[ ! -e "$p1/bad/merged.txt" ] || fail "the merge ran although an array task failed"
echo "slurm_array: part 1 ok: a failed array task ($bad_id) cancels its afterok merge" \
  "($bad_merge: $state)"

# --- part 2: a study through tools/scripts/sweep_slurm.sh and tools/scripts/sweep_parallel.sh -----------------
# check_sweep NAME FLEXRIDE STUDY: the study run by one process, through Slurm (3 shards) and
# through GNU parallel (3 shards, 2 at once, where parallel is installed) merges to the same
# tables (every *.csv of the single run's folder, byte for byte).
check_sweep() {
  local name=$1 fr=$2 study=$3 d=$work/$1 rc t tables via="Slurm"
  mkdir -p "$d"
  "$fr" sweep "$study" --out "$d/single" >"$d/single.log" 2>&1 ||
    fail "$name: the single-process sweep failed: $(tail -n 5 "$d/single.log")"
  "$fr" sweep-merge "$d/single" >>"$d/single.log" 2>&1 ||
    fail "$name: sweep-merge of the single-process run failed: $(tail -n 5 "$d/single.log")"
  tables=$(cd "$d/single" && find . -maxdepth 1 -name '*.csv' -printf '%f\n' | sort)
  [ -n "$tables" ] || fail "$name: the single-process sweep wrote no *.csv table in $d/single"
  set +e
  FLEXRIDE=$fr timeout "$wait_s" bash "$src/tools/scripts/sweep_slurm.sh" --wait "$study" \
    "$d/slurm" 3 >"$d/slurm.ids" 2>"$d/slurm.log"
  rc=$?
  set -e
  [ $rc -eq 0 ] || fail "$name: tools/scripts/sweep_slurm.sh ended with $rc: $(tail -n 5 "$d/slurm.log")"
  for t in $tables; do
    cmp -s "$d/single/$t" "$d/slurm/$t" || fail "$name: $t through Slurm differs from the single run's"
  done
  if command -v parallel >/dev/null 2>&1; then
    set +e
    FLEXRIDE=$fr SWEEP_SHARDS=3 timeout "$wait_s" bash "$src/tools/scripts/sweep_parallel.sh" "$study" \
      "$d/parallel" - 2 >"$d/parallel.log" 2>&1
    rc=$?
    set -e
    [ $rc -eq 0 ] ||
      fail "$name: tools/scripts/sweep_parallel.sh ended with $rc: $(tail -n 5 "$d/parallel.log")"
    for t in $tables; do
      cmp -s "$d/single/$t" "$d/parallel/$t" ||
        fail "$name: $t through GNU parallel differs from the single run's"
    done
    via="Slurm and GNU parallel"
  fi
  echo "slurm_array: part 2 ok ($name): the study through $via (3 shards;" \
    "$(tr '\n' ' ' <"$d/slurm.ids")) merges to the single-process tables: ${tables//$'\n'/ }"
}

# A stand-in for flexride sweep / sweep-merge with the same interface: 11 cases; a shard
# refuses a case already written (a case run twice), the merge refuses a missing one.
mkdir -p "$work/standin"
cat >"$work/standin/flexride" <<'EOF'
#!/bin/bash
set -eu
if [ "$1" = sweep-merge ]; then
  for i in $(seq 0 10); do cat "$2/case_$i.txt"; done >"$2/table.csv"
  exit 0
fi
[ "$1" = sweep ] || exit 2
k=1 n=1 out=out
shift 2
while [ $# -gt 0 ]; do
  case "$1" in
    --shard) k=${2%/*} n=${2#*/} ;;
    --out) out=$2 ;;
    --jobs) ;;
    *) exit 2 ;;
  esac
  shift 2
done
[ "$k" -ge 1 ] && [ "$k" -le "$n" ] || exit 2
mkdir -p "$out"
for i in $(seq 0 10); do
  [ $((i % n)) -eq $((k - 1)) ] || continue
  [ ! -e "$out/case_$i.txt" ] || { echo "case $i run twice" >&2; exit 1; }
  echo "$i,$((i * i * 7 % 13))" >"$out/case_$i.txt"
done
EOF
chmod +x "$work/standin/flexride"
echo "cases: 11" >"$work/standin/study.yaml"
check_sweep standin "$work/standin/flexride" "$work/standin/study.yaml"

study=${SLURM_TEST_STUDY:-$src/tests/sweep/slurm_study.yaml}
if ! "$flexride" sweep --help >/dev/null 2>&1; then
  echo "slurm_array: part 2 (flexride) skipped: 'flexride sweep' is not yet available in $flexride"
elif [ ! -f "$study" ]; then
  echo "slurm_array: part 2 (flexride) skipped: no study file $study (SLURM_TEST_STUDY names another)"
else
  check_sweep flexride "$flexride" "$study"
fi
echo "slurm_array: passed in $(($(date +%s) - t_start)) s"
