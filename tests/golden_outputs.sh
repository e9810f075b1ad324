#!/usr/bin/env bash
# Regression of every bundled scenario (the rigid vs flexible one through flexride compare), of
# flexride kc on the bundled vehicles and of the beam runs, against tests/golden/outputs/:
#  - across machines by their numbers: every number of every output file within a relative
#    tolerance of the golden copy (golden_numbers, which states the rule), the worst difference
#    and its file, row and column printed;
#  - on this machine bit for bit: every run is made twice and the two sets of files are equal.
#   golden_outputs.sh FLEXRIDE GOLDEN_NUMBERS SOURCE_DIR WORK_DIR           check
#   golden_outputs.sh FLEXRIDE GOLDEN_NUMBERS SOURCE_DIR WORK_DIR --update  rewrite the copies
# Tolerance: 1e-9 relative to the scale of each quantity. The vehicle runs' small dense solves
# are plain C (the same bits under every OpenBLAS kernel); what differs between machines is
# the LAPACK eigensolution of the flexible body's modes (eigenvalues to about eps x the largest)
# and glibc's libm, whose exp/sin/pow variants differ in rare last bits between CPUs with and
# without FMA. Measured: between OpenBLAS's kernels (SkylakeX, Cooperlake, Haswell, Zen,
# Sandybridge) up to 3e-11 of scale; on a CPU without AVX and FMA (Nehalem, emulated by
# qemu-x86_64 -cpu Nehalem: other libm variants and OpenBLAS kernels) up to 1.6e-10. 1e-9
# leaves that noise a factor of 6 and more, while a change of the model, the step or a
# parameter moves these numbers by 1e-6 and far more.
# The beam runs are compared at 1e-3 (BEAM_RTOL): their forced response is integrated by CVODE
# with adaptive steps (rtol 1e-8), whose choices are not continuous in the last bits of its
# inputs: on the emulated Nehalem CVODE took 4294 steps for 4104 and the results moved by up to
# 8e-5 of scale (the integrator's own error); the finite-element modes and the Newmark run on
# them differ by up to 2e-7 (a dense eigensolver's eps x lambda_max over ten decades of
# eigenvalues). The step count itself is compared on a scale of 1e6 steps, and the relative
# difference of the Newmark run from CVODE's (newmark_rms_diff) on the scale of its operands, 1.
# The crest factor of a channel at rounding level (its a_w below 1e-6 of the file's largest:
# the lateral channels of a symmetric run) is a ratio of two noises and is not compared.
# The static solve's residuals (summary.json) are rounding noise of a force balance of the weight:
# compared on the scale of the weight (2e4 N, 2e4 N m), as the equilibrium they measure.
# Vehicle runs go without plots; the PNG files of beam runs are not compared.
set -euo pipefail
flexride=$1 numbers=$2 src=$3 work=$4 mode=${5:-check}
RTOL=1e-9 BEAM_RTOL=1e-3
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
    paper_table1/summary.json | beam_study/summary.json | beam_study/study_*.csv) tol=$BEAM_RTOL ;;
  esac
  "$numbers" check "$golden/$f" "$work/a/$f" "$tol" force_residual_N=2e4 moment_residual_N_m=2e4 \
    crest_factor/a_w=1e-6 steps=1e6 newmark_rms_diff=1 |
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
