#!/bin/bash
# CLI checks of flexride kc on the bundled sedan: a travel where the strut leaves its length
# range stops the test with exit 1 (a run that failed, what it wrote kept) naming the corner,
# the joint and the travel, and kc.csv holds the increments solved before it (ascending, both
# wheels) with summary.json's status failed; two runs give bit-identical kc.csv and
# summary.json; the report prints '-', never 'nan', for a figure whose test did not run; a
# vehicle at the lock of its linkage fails with a message (exit 2), never an abort, and leaves
# no staging folder; a rack sweep past the steering lock stops there (exit 1) with the rows
# before it.
# usage: cli_kc.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_kc_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

# the failing travel: 0..130 mm solved, 140 mm cannot close
"$fr" kc vehicles/sedan.yaml --axle front --test parallel --travel 0:400:10 --no-plots \
  --out "$tmp/fail" -q > /dev/null 2> "$tmp/fail.txt"; rc=$?
[ $rc -eq 1 ] || fail "failing travel: exit $rc, not 1: $(cat "$tmp/fail.txt")"
grep -q 'travel 140 mm: corner FL, joint strut: ' "$tmp/fail.txt" ||
  fail "failing travel: message '$(cat "$tmp/fail.txt")' lacks the travel, corner and joint"
[ -f "$tmp/fail/kc.csv" ] || fail "failing travel: no kc.csv"
[ "$(wc -l < "$tmp/fail/kc.csv")" -eq 29 ] || fail "failing travel: kc.csv has $(wc -l < "$tmp/fail/kc.csv") lines, not 1 + 2 x 14"
awk -F, 'NR > 1 { w = (NR % 2 == 0) ? "FL" : "FR"; t = 10 * int((NR - 2) / 2)
                  d = $3 - t
                  if ($1 != "parallel" || $2 != w || d > 1e-6 || d < -1e-6) exit 1 }' "$tmp/fail/kc.csv" ||
  fail "failing travel: kc.csv rows are not parallel FL/FR at 0, 10, ... 130 mm"
grep -q '"status": "failed"' "$tmp/fail/summary.json" || fail "failing travel: summary.json status"
grep -q '"error": "kc parallel test at travel 140 mm: corner FL, joint strut' "$tmp/fail/summary.json" ||
  fail "failing travel: summary.json error"

# bit for bit: every test of both axles twice
for r in 1 2; do
  "$fr" kc vehicles/sedan.yaml --no-plots --out "$tmp/run$r" -q || fail "sedan run $r"
done
for f in kc.csv summary.json; do
  cmp -s "$tmp/run1/$f" "$tmp/run2/$f" || fail "two runs differ in $f"
done

# the report of a parallel travel alone: the figures of the other tests are '-'
"$fr" kc vehicles/e90_front_kc.yaml --rigid-joints --test parallel --no-plots \
  --out "$tmp/e90" > "$tmp/e90.txt" || fail "e90 run"
grep -q 'anti-dive -[0-9.]* %, anti-lift - %, anti-squat - %' "$tmp/e90.txt" ||
  fail "e90 report: $(cat "$tmp/e90.txt")"
grep -qi 'nan' "$tmp/e90.txt" && fail "e90 report prints nan: $(cat "$tmp/e90.txt")"
# the rack past the steering lock: with bushings the sweep stops at 118 mm (exit 1), 3 mm past
# the rigid linkage's lock, naming the corner and the lock; the rows 0 .. 117 mm kept
"$fr" kc vehicles/sedan.yaml --axle front --test steer --rack -200:200:1 --no-plots \
  --out "$tmp/lock_rack" -q > /dev/null 2> "$tmp/lock_rack.txt"; rc=$?
[ $rc -eq 1 ] || fail "rack past the lock: exit $rc, not 1: $(cat "$tmp/lock_rack.txt")"
grep -q 'rack travel 118 mm: corner FR: the linkage is at or past a lock' "$tmp/lock_rack.txt" ||
  fail "rack past the lock: message '$(cat "$tmp/lock_rack.txt")'"
[ "$(wc -l < "$tmp/lock_rack/kc.csv")" -eq 237 ] ||
  fail "rack past the lock: kc.csv has $(wc -l < "$tmp/lock_rack/kc.csv") lines, not 1 + 2 x 118"
awk -F, 'NR > 1 && ($18 < -1e-9 || $18 > 117.5 || $5 > 55 || $5 < -55) { exit 1 }' \
  "$tmp/lock_rack/kc.csv" || fail "rack past the lock: a row beyond 117 mm or a toe beyond 55 deg"
grep -q '"status": "failed"' "$tmp/lock_rack/summary.json" || fail "rack past the lock: status"

# the spring's share of the wheel rate on a one-sided travel grid (no row below design): the
# centred grid's 33.240 N/mm (once 29.264, dMR/dz taken as 0) and its roll centre migration
"$fr" kc vehicles/e90_front_kc.yaml --rigid-joints --test parallel --travel 0:80:1 --no-plots \
  --out "$tmp/e90_up" > "$tmp/e90_up.txt" || fail "e90 one-sided run"
grep -q 'wheel rate 33.306 N/mm (spring 33.240 N/mm)' "$tmp/e90_up.txt" &&
  grep -q 'migration -3.377 mm/mm' "$tmp/e90_up.txt" ||
  fail "e90 one-sided grid: $(cat "$tmp/e90_up.txt")"

# a valid corner at the lock of its linkage (tests/kc/lock_pose.yaml): with and without
# rigid joints refused before any solve (exit 2, the file, corner and lock named), never an
# abort, nothing written and no staging folder
for j in "" --rigid-joints; do
  "$fr" kc tests/kc/lock_pose.yaml $j --no-plots --out "$tmp/lock$j" -q > /dev/null \
    2> "$tmp/lock.txt"; rc=$?
  [ $rc -eq 2 ] || fail "lock pose $j: exit $rc, not 2: $(cat "$tmp/lock.txt")"
  grep -q 'lock_pose.yaml: the design pose of its hard points: corner FL: the linkage is at or past a lock' \
    "$tmp/lock.txt" || fail "lock pose $j: message '$(cat "$tmp/lock.txt")'"
  [ ! -e "$tmp/lock$j" ] || fail "lock pose $j: output folder written"
  [ -z "$(find "$tmp" -name '.flexride.tmp*')" ] || fail "lock pose $j: staging folder left"
done

rm -rf "$tmp"
echo "cli_kc: ok"
