# Shared by tools/scripts/sweep_slurm.sh and tools/scripts/sweep_parallel.sh (sourced): flexride from
# $FLEXRIDE or this source tree's build/tools/flexride, checked; it, the study and OUT_DIR
# made absolute, OUT_DIR's parent made, so every node sees the same paths.
sweep_abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }

# sweep_paths NAME: sets flexride, study and out (study and out given); NAME for messages.
sweep_paths() {
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  flexride=${FLEXRIDE:-$root/build/tools/flexride}
  [ -x "$flexride" ] || {
    echo "$1: no flexride at '$flexride' (build it, or set FLEXRIDE)" >&2
    exit 2
  }
  flexride=$(sweep_abs "$flexride")
  study=$(sweep_abs "$study")
  mkdir -p "$(dirname "$out")"
  out=$(sweep_abs "$out")
}
