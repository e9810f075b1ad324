#!/usr/bin/env bash
# Bit-for-bit regression of every bundled scenario (the rigid vs flexible one through flexride
# compare) and of flexride kc on the bundled vehicles: runs each with the flexride binary and
# compares the SHA-256 of its output files with tests/golden/checksums.txt.
#   golden_checksums.sh FLEXRIDE SOURCE_DIR WORK_DIR           check
#   golden_checksums.sh FLEXRIDE SOURCE_DIR WORK_DIR --update  rewrite checksums.txt
# Vehicle runs go without plots (a plot written or skipped is noted in summary.json, and
# gnuplot may be missing); the PNG files of beam runs are not compared.
set -euo pipefail
flexride=$1 src=$2 work=$3 mode=${4:-check}
golden=$src/tests/golden/checksums.txt
cd "$src" # summary.json names the inputs by the paths given: relative, the same in every checkout
rm -rf "$work"
mkdir -p "$work"
out=$work/checksums.txt
: > "$out"
for s in bump_bar_40kph impulse_40kph iso8608_C_60kph bar_1kph; do
  "$flexride" --quiet run "scenarios/$s.yaml" --set output.plots=false --out "$work/$s"
  for f in channels.csv spectra.csv summary.json; do
    echo "$(sha256sum < "$work/$s/$f" | cut -d' ' -f1)  $s/$f" >> "$out"
  done
done
# the comparison rigid vs flexible body; the body's modes come from LAPACK through OpenBLAS,
# whose sums depend on its thread count: one thread, as on any machine
s=rigid_vs_flex_40kph
OPENBLAS_NUM_THREADS=1 "$flexride" --quiet compare "scenarios/$s.yaml" --set output.plots=false \
  --out "$work/$s"
for f in compare.csv summary.json rigid/channels.csv flexible/channels.csv flexible/modes.csv \
  flexible/summary.json; do
  echo "$(sha256sum < "$work/$s/$f" | cut -d' ' -f1)  $s/$f" >> "$out"
done
# the K&C rig: both axles of the sedan, every test, bushings on; the E90 kinematics
"$flexride" --quiet kc vehicles/sedan.yaml --no-plots --out "$work/kc_sedan"
"$flexride" --quiet kc vehicles/e90_front_kc.yaml --rigid-joints --no-plots --out "$work/kc_e90"
for s in kc_sedan kc_e90; do
  for f in kc.csv summary.json; do
    echo "$(sha256sum < "$work/$s/$f" | cut -d' ' -f1)  $s/$f" >> "$out"
  done
done
for s in paper_table1 beam_study; do
  "$flexride" --quiet beam "scenarios/$s.yaml" --out "$work/$s"
  for f in $(cd "$work/$s" && ls | grep -v '\.png$' | sort); do
    echo "$(sha256sum < "$work/$s/$f" | cut -d' ' -f1)  $s/$f" >> "$out"
  done
done
if [ "$mode" = --update ]; then
  cp "$out" "$golden"
  echo "golden_checksums: wrote $golden ($(wc -l < "$golden") files)"
  exit 0
fi
if ! diff -u "$golden" "$out"; then
  echo "golden_checksums: outputs differ from tests/golden/checksums.txt (above: - expected, + got)" >&2
  exit 1
fi
echo "golden_checksums: $(wc -l < "$out") files bit for bit as tests/golden/checksums.txt"
