#!/usr/bin/env bash
# Submits a study to Slurm: a job array with one task per shard, each running
#   flexride sweep STUDY --shard K/N --out OUT_DIR        (K = SLURM_ARRAY_TASK_ID + 1)
# and a job that runs `flexride sweep-merge OUT_DIR` once every shard has ended well
# (--dependency=afterok on the array; cancelled by Slurm if a shard fails; SWEEP_MERGE_AFTER=
# afterany merges whatever the shards finished, even after a failed shard).
#   bash tools/scripts/sweep_slurm.sh [--wait] STUDY OUT_DIR [SHARDS] [-- SBATCH_ARGS...]
# SHARDS defaults to 4. SBATCH_ARGS go to both submissions (e.g. --partition=short
# --time=2:00:00 --cpus-per-task=8: a shard given more than one CPU runs that many cases at
# once, flexride sweep --jobs). --wait: returns when the merge has ended, with its exit code.
# flexride is $FLEXRIDE, else build/tools/flexride of this source tree. Paths are made
# absolute; the nodes must see the same file system. The job scripts and the Slurm logs go to
# $SWEEP_LOG_DIR (default OUT_DIR.slurm/). A shard that is rerun (sbatch again, or scontrol
# requeue) skips the cases it finished. SWEEP_MODES_DECK=BODY.bdf first runs the modes of that
# body deck as an MPI job (SWEEP_MODES_TASKS ranks, default 2, across nodes as Slurm places
# them: srun flexride modes BODY.bdf --solver sparse --out OUT_DIR.modes), the array after it
# (afterok). Prints the job ids on stdout:
#   modes_job=ID    (with SWEEP_MODES_DECK)
#   array_job=ID
#   merge_job=ID
# Exit codes: 0 submitted (with --wait: merged); 1 sbatch or the merge failed; 2 bad usage.
set -euo pipefail

usage() {
  echo "usage: bash tools/scripts/sweep_slurm.sh [--wait] STUDY OUT_DIR [SHARDS] [-- SBATCH_ARGS...]" >&2
  exit 2
}
wait_merge=0
if [ "${1:-}" = --wait ]; then
  wait_merge=1
  shift
fi
[ $# -ge 2 ] || usage
study=$1
out=$2
shift 2
shards=4
if [ $# -gt 0 ] && [ "$1" != -- ]; then
  shards=$1
  shift
fi
if [ $# -gt 0 ]; then
  [ "$1" = -- ] || usage
  shift
fi
sbatch_args=("$@")
[[ $shards =~ ^[1-9][0-9]*$ ]] || {
  echo "sweep_slurm: SHARDS: expected a whole number >= 1, found '$shards'" >&2
  exit 2
}
[ -f "$study" ] || {
  echo "sweep_slurm: STUDY: expected a study file, found no file '$study'" >&2
  exit 2
}
command -v sbatch >/dev/null 2>&1 || {
  echo "sweep_slurm: sbatch not found (Slurm's client tools are needed on this host)" >&2
  exit 1
}

# shellcheck source=tools/scripts/sweep_common.sh
source "$(dirname "$0")/sweep_common.sh"
sweep_paths sweep_slurm
logs=${SWEEP_LOG_DIR:-$out.slurm}
mkdir -p "$logs"
logs=$(sweep_abs "$logs")

# The job scripts, with the paths written in (quoted for bash).
q() { printf '%q' "$1"; }
cat >"$logs/shard.sh" <<EOF
#!/bin/bash
# One shard of $(q "$study"): Slurm array task \$SLURM_ARRAY_TASK_ID of 0..$((shards - 1)).
set -eu
k=\$((SLURM_ARRAY_TASK_ID + 1))
jobs=()
if [ "\${SLURM_CPUS_PER_TASK:-1}" -gt 1 ]; then jobs=(--jobs "\$SLURM_CPUS_PER_TASK"); fi
exec $(q "$flexride") sweep $(q "$study") --shard "\$k/$shards" "\${jobs[@]}" --out $(q "$out")
EOF
cat >"$logs/merge.sh" <<EOF
#!/bin/bash
# The merge of the $shards shards of $(q "$study").
exec $(q "$flexride") sweep-merge $(q "$out")
EOF
chmod +x "$logs/shard.sh" "$logs/merge.sh"

# The modes of a large body deck, one MPI job (the sparse solver on every rank, rank 0 writes).
array_after=()
if [ -n "${SWEEP_MODES_DECK:-}" ]; then
  deck=$(sweep_abs "$SWEEP_MODES_DECK")
  [ -f "$deck" ] || {
    echo "sweep_slurm: SWEEP_MODES_DECK: expected a deck, found no file '$deck'" >&2
    exit 2
  }
  tasks=${SWEEP_MODES_TASKS:-2}
  [[ $tasks =~ ^[1-9][0-9]*$ ]] || {
    echo "sweep_slurm: SWEEP_MODES_TASKS: expected a whole number >= 1, found '$tasks'" >&2
    exit 2
  }
  cat >"$logs/modes.sh" <<EOF
#!/bin/bash
# The normal modes of $(q "$deck") on \$SLURM_NTASKS MPI ranks.
exec srun $(q "$flexride") modes $(q "$deck") --solver sparse --out $(q "$out.modes")
EOF
  chmod +x "$logs/modes.sh"
  modes_id=$(sbatch --parsable --ntasks="$tasks" --job-name=flexride-modes -o "$logs/modes.out" \
    "${sbatch_args[@]}" "$logs/modes.sh")
  modes_id=${modes_id%%;*}
  [[ $modes_id =~ ^[0-9]+$ ]] || {
    echo "sweep_slurm: sbatch gave no job id for the modes: '$modes_id'" >&2
    exit 1
  }
  echo "modes_job=$modes_id"
  array_after=(--dependency="afterok:$modes_id" --kill-on-invalid-dep=yes)
fi

array_id=$(sbatch --parsable --array=0-$((shards - 1)) --job-name=flexride-sweep \
  -o "$logs/shard_%a.out" "${array_after[@]}" "${sbatch_args[@]}" "$logs/shard.sh")
array_id=${array_id%%;*}
[[ $array_id =~ ^[0-9]+$ ]] || {
  echo "sweep_slurm: sbatch gave no job id for the array: '$array_id'" >&2
  exit 1
}
echo "array_job=$array_id"
after=${SWEEP_MERGE_AFTER:-afterok}
case "$after" in afterok | afterany) ;; *)
  echo "sweep_slurm: SWEEP_MERGE_AFTER: expected afterok or afterany, found '$after'" >&2
  exit 2
  ;;
esac
merge_args=(--parsable --job-name=flexride-sweep-merge --dependency="$after:$array_id"
  --kill-on-invalid-dep=yes -o "$logs/merge.out" "${sbatch_args[@]}")
echo "sweep_slurm: array job $array_id ($shards shards of $study), logs in $logs/" >&2
if [ $wait_merge -eq 1 ]; then
  # sbatch --wait prints the id at once and returns when the job has ended; it returns 0 for a
  # job cancelled before it ran (a shard failed), so the job's state decides.
  set +e
  merge_id=$(sbatch --wait "${merge_args[@]}" "$logs/merge.sh")
  rc=$?
  set -e
  merge_id=${merge_id%%;*}
  echo "merge_job=$merge_id"
  state=$(scontrol show job -o "$merge_id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  if [ $rc -ne 0 ] || { [ -n "$state" ] && [ "$state" != COMPLETED ]; }; then
    echo "sweep_slurm: the merge job $merge_id ended ${state:-with $rc}" \
      "(a shard failed? see $logs/)" >&2
    exit 1
  fi
  echo "sweep_slurm: merged in $out" >&2
  exit 0
fi
merge_id=$(sbatch "${merge_args[@]}" "$logs/merge.sh")
merge_id=${merge_id%%;*}
echo "merge_job=$merge_id"
echo "sweep_slurm: merge job $merge_id after it; squeue -j $array_id,$merge_id to follow" >&2
