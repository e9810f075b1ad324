#!/bin/bash
# CLI checks of flexride sweep and sweep-merge on the small studies of tests/sweep: a 2x2x2
# factorial with --jobs 2; a rerun skips every case and gives the same table; a sweep killed
# (SIGKILL, the parent and its cases) at a random moment and rerun gives the same table as the
# uninterrupted one; three shards and sweep-merge give it too; a failing case is recorded with
# its error while the others finish (exit 0); a Latin hypercube puts one sample per stratum;
# bad input (an unknown dotted key, an unknown element group of the body, an empty value list, a refused value, a shard out of range,
# another study in the same folder, a case or factor name that is no file name or names two, a
# design above 10000 cases without --max-cases) is exit 2 with nothing written.
# usage: cli_sweep.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_sweep_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

# the reference: every case, two at once
"$fr" -q sweep tests/sweep/small.yaml --jobs 2 --out "$tmp/a" 2> "$tmp/a.txt" || fail "small: exit $?: $(cat "$tmp/a.txt")"
[ "$(ls "$tmp/a/cases" | wc -l)" -eq 8 ] || fail "small: $(ls "$tmp/a/cases" | wc -l) case folders, not 8"
[ "$(grep -c ',ok,' "$tmp/a/sweep.csv")" -eq 8 ] || fail "small: not 8 ok rows: $(cat "$tmp/a/sweep.csv")"
head -1 "$tmp/a/sweep.csv" | grep -q '^case,damper\[-\],speed\[km/h\],front_spring\[N/m\],status,points.driver_seat.z.rmsi_peak\[m/s^2\],points.rear_seat.z.rmsi_peak\[m/s^2\],static.wheel_loads_N.FL\[N\],error$' ||
  fail "small: sweep.csv header $(head -1 "$tmp/a/sweep.csv")"
grep -q '"best"' "$tmp/a/sweep.json" || fail "small: sweep.json has no best cases"
# main effects: each factor's two levels over its four cases
[ "$(grep -c ',4$' "$tmp/a/effects.csv")" -eq 6 ] || fail "small: effects.csv $(cat "$tmp/a/effects.csv")"
awk -F, 'NR > 1 && $1 == "damper" { s += $3; n++ } END { exit n != 2 }' "$tmp/a/effects.csv" || fail "small: damper levels"
# the damper's low level: its mean of the driver seat's z rmsi_peak, recomputed from sweep.csv
m1=$(awk -F, 'NR > 1 && $2 < 1 { s += $6; n++ } END { printf "%.12g", s / n }' "$tmp/a/sweep.csv")
m2=$(awk -F, '$1 == "damper" && $2 < 1 { printf "%.12g", $3 }' "$tmp/a/effects.csv")
[ "$m1" = "$m2" ] || fail "small: effects.csv's mean $m2 against sweep.csv's $m1"
# the factorial's order: the last factor fastest
sed -n 2,3p "$tmp/a/sweep.csv" | cut -d, -f2-4 | tr '\n' ' ' | grep -q '^0.8.*,35,26000 0.8.*,35,33000 $' ||
  fail "small: case order $(sed -n 2,3p "$tmp/a/sweep.csv" | cut -d, -f2-4)"

# a rerun: nothing to run, the same table
"$fr" sweep tests/sweep/small.yaml --out "$tmp/a" 2> "$tmp/a2.txt" || fail "rerun: exit $?"
grep -q '8 finished before, 0 to run' "$tmp/a2.txt" || fail "rerun: $(cat "$tmp/a2.txt")"

# killed at a random moment (the whole process group), then rerun
for k in 1 2; do
  d=$tmp/kill$k
  setsid "$fr" -q sweep tests/sweep/small.yaml --jobs 2 --out "$d" 2> /dev/null &
  pid=$!
  sleep "0.$(( (RANDOM % 8) + 2 ))"
  kill -9 -- -"$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  ls "$d/cases" > "$tmp/killed$k.txt" 2> /dev/null
  "$fr" -q sweep tests/sweep/small.yaml --jobs 2 --out "$d" 2> "$tmp/kill$k.txt" || fail "after kill $k: exit $?: $(cat "$tmp/kill$k.txt")"
  cmp -s "$tmp/a/sweep.csv" "$d/sweep.csv" || fail "after kill $k: sweep.csv differs from the uninterrupted run"
  [ -z "$(ls -a "$d/cases" | grep '\.tmp\.')" ] || fail "after kill $k: temporary folders left"
  echo "kill $k: $(grep -c . "$tmp/killed$k.txt") of 8 case folders (or temporary ones) there when killed; rerun equal"
done

# three shards and the merge
for k in 1 2 3; do
  "$fr" -q sweep tests/sweep/small.yaml --shard "$k/3" --out "$tmp/s" 2> /dev/null || fail "shard $k/3: exit $?"
done
[ ! -f "$tmp/s/sweep.csv" ] || fail "shards: a sharded sweep merged by itself"
"$fr" sweep-merge "$tmp/s" || fail "sweep-merge: exit $?"
cmp -s "$tmp/a/sweep.csv" "$tmp/s/sweep.csv" || fail "shards: sweep.csv differs from the single run"
cmp -s "$tmp/a/sweep.json" "$tmp/s/sweep.json" || fail "shards: sweep.json differs from the single run"
cmp -s "$tmp/a/effects.csv" "$tmp/s/effects.csv" || fail "shards: effects.csv differs from the single run"
# a merge with cases missing: the table, status missing, exit 1
rm -rf "$tmp/s/cases/00003"
"$fr" sweep-merge "$tmp/s" 2> "$tmp/m.txt"; rc=$?
[ $rc -eq 1 ] || fail "merge with a missing case: exit $rc"
grep -q '^00003,.*,missing,' "$tmp/s/sweep.csv" || fail "merge with a missing case: no missing row"

# a failing case is recorded, the others finish
"$fr" sweep tests/sweep/failing.yaml --jobs 2 --out "$tmp/f" 2> "$tmp/f.txt" || fail "failing: exit $?: $(cat "$tmp/f.txt")"
grep -q '1 of 3 cases run failed' "$tmp/f.txt" || fail "failing: $(cat "$tmp/f.txt")"
grep -q '^00001,0.26214399999999999,failed,.*settling at rest: ' "$tmp/f/sweep.csv" || fail "failing: $(cat "$tmp/f/sweep.csv")"
[ "$(grep -c ',ok,' "$tmp/f/sweep.csv")" -eq 2 ] || fail "failing: the other cases did not finish"

# a Latin hypercube: one sample per stratum of each factor
"$fr" -q sweep tests/sweep/lhs.yaml --out "$tmp/l" 2> /dev/null || fail "lhs: exit $?"
awk -F, 'NR > 1 { s = int(($2 - 0.7) / 0.1); t = int(($3 - 30) / (20 / 6)); if (a[s]++ || b[t]++) exit 1; n++ }
         END { exit n != 6 }' "$tmp/l/sweep.csv" || fail "lhs: not one sample per stratum: $(cat "$tmp/l/sweep.csv")"

# bad input: exit 2, the mark named, nothing written
bad() {
  "$fr" sweep "$@" --out "$tmp/bad" 2> "$tmp/bad.txt"; rc=$?
  [ $rc -eq 2 ] || fail "$*: exit $rc, not 2"
  [ ! -e "$tmp/bad" ] || fail "$*: wrote $tmp/bad"
}
bad tests/sweep/unknown_key.yaml
grep -q 'unknown_key.yaml:4:12: factor damper at 0.8: .*damper_scal: unknown key' "$tmp/bad.txt" || fail "unknown key: $(cat "$tmp/bad.txt")"
bad tests/sweep/empty_values.yaml
grep -q 'empty_values.yaml:4:.*values: expected at least one value' "$tmp/bad.txt" || fail "empty values: $(cat "$tmp/bad.txt")"
bad tests/sweep/negative.yaml
grep -q 'negative.yaml:4:12: factor damper at -0.5: .*damper_scale: expected a number >= 0' "$tmp/bad.txt" || fail "negative: $(cat "$tmp/bad.txt")"
bad tests/sweep/unknown_group.yaml
grep -q "unknown_group.yaml:4:12: factor mounts at 2: .*body.scale_section.STRUT_XX: expected an element group of the body model" "$tmp/bad.txt" || fail "unknown group: $(cat "$tmp/bad.txt")"
bad tests/sweep/bad_unit.yaml
grep -q "bad_unit.yaml:5:.*unit: expected a unit of letters, digits and / ^ \* . % ( ) -, found 'N,m'" "$tmp/bad.txt" ||
  fail "bad unit: $(cat "$tmp/bad.txt")"
bad tests/sweep/small.yaml --shard 4/3
grep -q -- '--shard: expected K/N with 1 <= K <= N' "$tmp/bad.txt" || fail "shard: $(cat "$tmp/bad.txt")"
bad tests/sweep/small.yaml --shard 0/3
# names that name files and columns: a case climbing out of the sweep folder (it wrote
# DIR/../evil with exit 0), an absolute name, a leading dot or dash, a slash, a space; a
# factor named like a column of sweep.csv; two factors or two cases of one name
bad tests/sweep/escape.yaml
grep -q "escape.yaml:9:12: cases.0.name: expected a name of 1 to 63 letters, digits and _ . + - (the first neither '.' nor '-'), found '../../evil'" "$tmp/bad.txt" ||
  fail "escape: $(cat "$tmp/bad.txt")"
[ ! -e "$tmp/evil" ] || fail "escape: wrote $tmp/evil outside the sweep folder"
mkdir -p "$tmp/names"
for name in /tmp/flexride_abs .hidden -dash a/b 'x y' '..' ''; do
  f=$tmp/names/case.yaml
  printf 'name: n\nscenario: %s/scenarios/bump_bar_40kph.yaml\ndesign: cases\nfactors:\n  - {name: speed, keys: [speed]}\ncases:\n  - {name: "%s", values: [30]}\n' "$src" "$name" > "$f"
  bad "$f"
  grep -q "case.yaml:7:12: cases.0.name: expected a name of 1 to 63 letters.*, found '$name'" "$tmp/bad.txt" ||
    fail "case name '$name': $(cat "$tmp/bad.txt")"
  f=$tmp/names/factor.yaml
  printf 'name: n\nscenario: %s/scenarios/bump_bar_40kph.yaml\nfactors:\n  - {name: "%s", keys: [speed], values: [30]}\n' "$src" "$name" > "$f"
  bad "$f"
  grep -q "factor.yaml:4:12: factors.0.name: expected a name of 1 to 63 letters.*, found '$name'" "$tmp/bad.txt" ||
    fail "factor name '$name': $(cat "$tmp/bad.txt")"
done
[ ! -e /tmp/flexride_abs ] || fail "an absolute case name wrote /tmp/flexride_abs"
printf 'name: n\nscenario: %s/scenarios/bump_bar_40kph.yaml\nfactors:\n  - {name: status, keys: [speed], values: [30]}\n' "$src" > "$tmp/names/column.yaml"
bad "$tmp/names/column.yaml"
grep -q "column.yaml:4:12: factors.0.name: expected a factor name other than sweep.csv's columns case, status and error, found 'status'" "$tmp/bad.txt" ||
  fail "factor named status: $(cat "$tmp/bad.txt")"
bad tests/sweep/dup_factor.yaml
grep -q "dup_factor.yaml:6:12: factors.1.name: expected a factor name of its own, found 'sp' (the factor at tests/sweep/dup_factor.yaml:5:12)" "$tmp/bad.txt" ||
  fail "two factors sp: $(cat "$tmp/bad.txt")"
bad tests/sweep/dup_case.yaml
grep -q "dup_case.yaml:11:12: cases.2.name: expected a case name of its own, found 'a' (the case at tests/sweep/dup_case.yaml:9:12" "$tmp/bad.txt" ||
  fail "cases A and a: $(cat "$tmp/bad.txt")"
# a merge of a study.json whose case names climb out (a folder written by hand)
mkdir -p "$tmp/tamper" && sed 's/"name": "00000"/"name": "..\/..\/x"/' "$tmp/a/study.json" > "$tmp/tamper/study.json"
"$fr" sweep-merge "$tmp/tamper" 2> "$tmp/tamper.txt"; rc=$?
[ $rc -eq 2 ] || fail "merge of a climbing case name: exit $rc"
grep -q "study.json: case 0: expected a name of 1 to 63 letters" "$tmp/tamper.txt" || fail "merge of a climbing case name: $(cat "$tmp/tamper.txt")"
[ ! -e "$tmp/tamper/sweep.csv" ] || fail "merge of a climbing case name: wrote sweep.csv"

# a design above 10000 cases needs --max-cases (66000 planned silently before); with it, the
# study loads at once (each factor checked at its ends: 33000 checks took 48 s) and runs
bad tests/sweep/many_cases.yaml
grep -q "many_cases.yaml:6:6: factors: expected at most 10000 cases (--max-cases N runs up to 100000), found 66000" "$tmp/bad.txt" ||
  fail "many cases: $(cat "$tmp/bad.txt")"
bad tests/sweep/many_cases.yaml --max-cases 0
grep -q -- "--max-cases: expected 1..100000, found '0'" "$tmp/bad.txt" || fail "--max-cases 0: $(cat "$tmp/bad.txt")"
t0=$(date +%s)
"$fr" -q sweep tests/sweep/many_cases.yaml --max-cases 66000 --shard 1/66000 --out "$tmp/many" 2> "$tmp/many.txt" ||
  fail "many cases with --max-cases: exit $?: $(cat "$tmp/many.txt")"
t=$(( $(date +%s) - t0 ))
[ "$(ls "$tmp/many/cases")" = 00000 ] || fail "many cases: case folders $(ls "$tmp/many/cases" | head)"
[ "$t" -lt 20 ] || fail "many cases: $t s to load and run one case"
rm -rf "$tmp/many"
echo "many cases: 66000 planned, one run, $t s"

# another study in the same folder
"$fr" sweep tests/sweep/lhs.yaml --out "$tmp/a" 2> "$tmp/other.txt"; rc=$?
[ $rc -eq 2 ] || fail "another study: exit $rc"
grep -q 'holds another study' "$tmp/other.txt" || fail "another study: $(cat "$tmp/other.txt")"
echo "cli_sweep: all checks passed"
