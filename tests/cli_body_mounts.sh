#!/bin/bash
# CLI checks of the strut-mount nodes of flexride modes and flexride frf: the vehicle file's
# body.mounts with --vehicle (a copy of the sedan deck with its mounts renumbered 9801-9804
# gives the modes and FRFs of the deck itself), the deck's nodes 9001-9004 without one (with a
# warning), and exit 2 with nothing written where neither names them.
# usage: cli_body_mounts.sh SOURCE_DIR BINARY_DIR
set -u
src=$(cd "$1" && pwd) bin=$2
fr=${FR_CLI:-$bin/tools/flexride}
tmp=$bin/cli_body_mounts_tmp
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
# the numbers of two CSV files (same shape, header skipped) within 1e-9 of their column's
# largest magnitude (the renumbered deck orders its DOFs otherwise: roundoff), text fields equal
same() {
  awk -F, 'NR == FNR { if (FNR > 1) for (i = 1; i <= NF; i++) { a[FNR, i] = $i
                        if ($i + 0 == $i && ($i < 0 ? -$i : $i) > s[i]) s[i] = ($i < 0 ? -$i : $i) }
                       n = FNR; next }
           FNR > 1 { for (i = 1; i <= NF; i++) {
                       d = a[FNR, i] - $i
                       if ($i + 0 == $i ? (d < 0 ? -d : d) > 1e-9 * s[i] : a[FNR, i] != $i) bad++ } }
           END { exit bad || FNR != n }' "$1" "$2"
}

# the deck with nodes 9001-9004 as 9801-9804 (every field that names them), and the vehicle
awk -F, -v OFS=, '!/^\$/ { for (i = 2; i <= NF; i++) if ($i ~ /^900[1-4]$/) $i = 98 substr($i, 3) }
  { print }' "$src/vehicles/sedan_body.bdf" > "$tmp/renum.bdf"
grep -q '^GRID,9801,' "$tmp/renum.bdf" && ! grep -q '^[^$]*,900[1-4]\(,\|$\)' "$tmp/renum.bdf" ||
  fail "renumbered deck"
sed -e "s#^  model: .*#  model: renum.bdf#" -e "s#corners/#$src/vehicles/corners/#" \
  -e "s#mounts: {.*}#mounts: {FL: 9801, FR: 9802, RL: 9803, RR: 9804}#" \
  "$src/vehicles/sedan_flex.yaml" > "$tmp/renum.yaml"

# Craig-Bampton and residual modes at the vehicle's mounts: those of the deck at 9001-9004
for opt in "--method cb --modes 10" "--modes 12 --residual-vector --blocks 1"; do
  "$fr" modes "$src/vehicles/sedan_body.bdf" $opt --out "$tmp/ref" -q 2> "$tmp/err.txt" ||
    fail "modes $opt: $(cat "$tmp/err.txt")"
  grep -q "warning: .*the deck's nodes 9001-9004" "$tmp/err.txt" || fail "modes $opt: no warning: $(cat "$tmp/err.txt")"
  "$fr" modes "$tmp/renum.bdf" $opt --vehicle "$tmp/renum.yaml" --out "$tmp/veh" -q 2> "$tmp/err.txt" ||
    fail "modes $opt --vehicle: $(cat "$tmp/err.txt")"
  [ ! -s "$tmp/err.txt" ] || fail "modes $opt --vehicle: warned: $(cat "$tmp/err.txt")"
  same "$tmp/ref/modes.csv" "$tmp/veh/modes.csv" || fail "modes $opt: the vehicle's mounts give other modes"
  # neither --interface nor --vehicle on a deck without 9001-9004: refused, nothing written
  "$fr" modes "$tmp/renum.bdf" $opt --out "$tmp/none" -q 2> "$tmp/err.txt"; rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/none" ] && grep -q -- "needs --interface or --vehicle" "$tmp/err.txt" ||
    fail "modes $opt without mounts: $rc $(cat "$tmp/err.txt")"
done

# frf: the preset's points and the Craig-Bampton interface at the vehicle's mounts
"$fr" frf "$src/vehicles/sedan_body.bdf" --preset ipi --method cb --modes 10 --range 1:20 --out "$tmp/fref" -q 2> "$tmp/err.txt" ||
  fail "frf: $(cat "$tmp/err.txt")"
grep -q "warning: .*the deck's nodes 9001-9004" "$tmp/err.txt" || fail "frf: no warning: $(cat "$tmp/err.txt")"
"$fr" frf "$tmp/renum.bdf" --preset ipi --method cb --modes 10 --range 1:20 --vehicle "$tmp/renum.yaml" --out "$tmp/fveh" -q 2> "$tmp/err.txt" ||
  fail "frf --vehicle: $(cat "$tmp/err.txt")"
head -1 "$tmp/fveh/frf.csv" | grep -q '9801' || fail "frf --vehicle header: $(head -1 "$tmp/fveh/frf.csv")"
cut -d, -f1,2,4,6,8,10,12,14,16 "$tmp/fref/frf.csv" > "$tmp/fref.csv" # freq, mag and re
cut -d, -f1,2,4,6,8,10,12,14,16 "$tmp/fveh/frf.csv" > "$tmp/fveh.csv"
same "$tmp/fref.csv" "$tmp/fveh.csv" || fail "frf --vehicle: other values"
"$fr" frf "$tmp/renum.bdf" --preset ipi --range 1:20 --out "$tmp/fnone" -q 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/fnone" ] && grep -q -- "needs --vehicle" "$tmp/err.txt" ||
  fail "frf without mounts: $rc $(cat "$tmp/err.txt")"
"$fr" frf "$tmp/renum.bdf" --input 9801:z --output 9801:z --vehicle "$tmp/renum.yaml" --out "$tmp/fnone" -q 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/fnone" ] && grep -q -- "--vehicle: its strut mounts serve" "$tmp/err.txt" ||
  fail "frf --vehicle unused: $rc $(cat "$tmp/err.txt")"
echo "cli_body_mounts: OK"
