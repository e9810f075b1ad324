#!/usr/bin/env bash
# Regression of every bundled scenario (the rigid vs flexible one through flexride compare), of
# flexride kc on the bundled vehicles and of the beam runs, against tests/golden/outputs/:
#  - across machines by their numbers: every number of every output file within a relative
#    tolerance of the golden copy (golden_numbers, which states the rule), the worst difference
#    and its file, row and column printed;
#  - on this machine bit for bit: every run is made twice and the two sets of files are equal.
#   golden_outputs.sh FLEXRIDE GOLDEN_NUMBERS SOURCE_DIR WORK_DIR           check
#   golden_outputs.sh FLEXRIDE GOLDEN_NUMBERS SOURCE_DIR WORK_DIR --update  rewrite the copies
# Tolerance: 1e-9 relative to the scale of each quantity. The runs use no BLAS kernel on their
# path except the dense eigensolver of the flexible body's modes, whose eigenvalues LAPACK gives
# to about eps x the largest one: between OpenBLAS's kernels (SkylakeX, Haswell, Zen,
# Sandybridge) the flexible run's numbers differ by up to 3e-11 of their scale, and every other
# run's not at all (the small dense solves are plain C, libm rounds correctly in all but rare
# last bits). 1e-9 leaves that noise a factor of 30, while a change of the model, the step or
# a parameter moves these numbers by 1e-6 and far more. The beam's finite-element modes and the
# Newmark run on them are compared at 1e-6 (FE_RTOL): its 40-element free-free beam has
# lambda_max / lambda_1 of about 1e10, so a dense eigensolver's eps x lambda_max is 1e-7 of the
# lowest modes' values and shapes (measured: 3e-7 between kernels).
# The static solve's residuals (summary.json) are rounding noise of a force balance of the weight:
# compared on the scale of the weight (2e4 N, 2e4 N m), as the equilibrium they measure.
# Vehicle runs go without plots; the PNG files of beam runs are not compared.
set -euo pipefail
flexride=$1 numbers=$2 src=$3 work=$4 mode=${5:-check}
RTOL=1e-9 FE_RTOL=1e-6
golden=$src/tests/golden/outputs
cd "$src" # summary.json names the inputs by the paths given: relative, the same in every checkout
rm -rf "$work"
mkdir -p "$work"
export FLEXRIDE_CACHE=$work/cache # the body's modes solved here, not read from a user's cache

runs() { # runs OUT: every golden run into OUT; lists its files (relative) on stdout
  local out=$1 s f
  for s in bump_bar_40kph impulse_40kph iso8608_C_60kph bar_1kph; do
    "$flexride" --quiet run "scenarios/$s.yaml" --set output.plots=false --out "$out/$s" >&2
    for f in channels.csv spectra.csv summary.json; do echo "$s/$f"; done
  done
  s=rigid_vs_flex_40kph
  "$flexride" --quiet compare "scenarios/$s.yaml" --set output.plots=false --out "$out/$s" >&2
  for f in compare.csv summary.json rigid/channels.csv flexible/channels.csv flexible/modes.csv \
    flexible/summary.json; do echo "$s/$f"; done
  # the K&C rig: both axles of the sedan, every test, bushings on; the E90 kinematics
  "$flexride" --quiet kc vehicles/sedan.yaml --no-plots --out "$out/kc_sedan" >&2
  "$flexride" --quiet kc vehicles/e90_front_kc.yaml --rigid-joints --no-plots --out "$out/kc_e90" >&2
  for s in kc_sedan kc_e90; do for f in kc.csv summary.json; do echo "$s/$f"; done; done
  for s in paper_table1 beam_study; do
    "$flexride" --quiet beam "scenarios/$s.yaml" --out "$out/$s" >&2
    (cd "$out/$s" && ls | grep -v '\.png$' | sort | sed "s|^|$s/|")
  done
}

runs "$work/a" > "$work/files.txt"
if [ "$mode" = --update ]; then
  rm -rf "$golden"
  while read -r f; do
    mkdir -p "$(dirname "$golden/$f")"
    "$numbers" make "$golden/$f" "$work/a/$f"
  done < "$work/files.txt"
  echo "golden_outputs: wrote $(wc -l < "$work/files.txt") golden copies under $golden"
  exit 0
fi

fail=0
# the golden copies and the files made must be the same set
diff <(cd "$golden" && find . -type f | sed 's|^\./||' | sort) <(sort "$work/files.txt") ||
  { echo "golden_outputs: the files made differ from tests/golden/outputs (above)" >&2; fail=1; }
while read -r f; do
  [ -f "$golden/$f" ] || continue
  tol=$RTOL
  case $f in
    paper_table1/mode_shapes.csv | beam_study/mode_shapes.csv | paper_table1/modes.csv | \
    beam_study/modes.csv | paper_table1/channels.csv | beam_study/channels.csv | \
    paper_table1/summary.json | beam_study/summary.json) tol=$FE_RTOL ;;
  esac
  "$numbers" check "$golden/$f" "$work/a/$f" "$tol" force_residual_N=2e4 moment_residual_N_m=2e4 |
    sed "s|$work/a/||" || fail=1
done < "$work/files.txt"

# the same runs again: bit for bit on one machine
runs "$work/b" > /dev/null
if ! diff -r -q -x '*.png' "$work/a" "$work/b"; then
  echo "golden_outputs: a second run on this machine gave other bytes (above)" >&2
  fail=1
fi
[ $fail -eq 0 ] || { echo "golden_outputs: FAILED" >&2; exit 1; }
echo "golden_outputs: $(wc -l < "$work/files.txt") files within tolerance of tests/golden/outputs," \
  "and bit for bit on a second run"
