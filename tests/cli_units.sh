#!/bin/bash
# Units of every table: each column of every CSV file each command writes is name[unit]
# ([-] dimensionless), bare only for the labels (test, wheel, point, dir, metric, mode, case,
# status, error, factor, level, cases, description, basis); a study's factor columns carry the
# unit its study gives them (tests/sweep/small.yaml);
# every table on stdout has its units line ([...]) right under its header; the --set examples
# of compare --help run on the bundled comparison scenario.
# usage: cli_units.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_units_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
labels='^(test|wheel|point|dir|metric|mode|case|status|error|factor|level|cases|description|basis)$'

"$fr" run scenarios/bump_bar_40kph.yaml --set duration=1.2 --set output.plots=false \
  --out "$tmp/run" > "$tmp/run.txt" || fail "run"
"$fr" compare scenarios/rigid_vs_flex_40kph.yaml --set duration=0.5 --set output.plots=false \
  --out "$tmp/cmp" > "$tmp/cmp.txt" || fail "compare"
"$fr" kc vehicles/sedan.yaml --axle front --test parallel --test aligning --travel -20:20:10 \
  --no-plots --out "$tmp/kc" > "$tmp/kc.txt" || fail "kc"
"$fr" modes vehicles/sedan_body.bdf --modes 8 --out "$tmp/modes" > "$tmp/modes.txt" || fail "modes"
"$fr" frf vehicles/sedan_body.bdf --input 9001:z --output 9001:z --modes 8 --range 2:40 \
  --out "$tmp/frf" > "$tmp/frf.txt" || fail "frf"
"$fr" beam scenarios/paper_table1.yaml --out "$tmp/beam" > "$tmp/beam.txt" || fail "beam"
"$fr" metrics "$tmp/run/channels.csv" --out "$tmp/metrics" > "$tmp/metrics.txt" 2> /dev/null ||
  fail "metrics"
"$fr" sweep tests/sweep/small.yaml --jobs 2 --out "$tmp/sweep" > "$tmp/sweep.txt" 2> /dev/null ||
  fail "sweep"

# every CSV header
n=0
while IFS= read -r f; do
  head -1 "$f" | tr ',' '\n' | while IFS= read -r c; do
    [[ $c =~ ^[A-Za-z0-9_.]+\[[^]]+\]$ ]] && continue
    [[ $c =~ $labels ]] && continue
    echo "$f: column '$c' has no [unit]"
  done
  n=$((n + 1))
done < <(find "$tmp" -name '*.csv' | sort) > "$tmp/bad.txt"
[ -s "$tmp/bad.txt" ] && fail "$(cat "$tmp/bad.txt")"
[ "$(find "$tmp" -name '*.csv' | wc -l)" -ge 14 ] || fail "fewer CSV files than expected: $(find "$tmp" -name '*.csv')"

# the K&C force and torque columns: each in its unit, the torque only in the aligning rows
head -1 "$tmp/kc/kc.csv" | grep -q ',force\[N\],torque\[N m\]$' || fail "kc.csv: $(head -1 "$tmp/kc/kc.csv")"
awk -F, 'NR > 1 && $1 == "aligning" { if ($19 != 0) exit 1; if ($20 == -200) t = 1 }
         NR > 1 && $1 == "parallel" && ($19 != 0 || $20 != 0) { exit 1 }
         END { exit !t }' "$tmp/kc/kc.csv" ||
  fail "kc.csv: force/torque columns"

# every stdout table: the line under its header holds the units
units_under() { # FILE HEADER_REGEX
  awk -v h="$2" 'found { if ($0 ~ /\[/) ok = 1; exit } $0 ~ h { found = 1 } END { exit !ok }' "$1"
}
units_under "$tmp/run.txt" '^point +dir +rmsi_peak' || fail "run table: $(cat "$tmp/run.txt")"
units_under "$tmp/cmp.txt" '^point +dir +metric' || fail "compare table: $(cat "$tmp/cmp.txt")"
units_under "$tmp/cmp.txt" '^point +mode +frequency +share' || fail "compare participation table: $(cat "$tmp/cmp.txt")"
grep -Eq '^driver_seat +8 +30\.19 +[0-9.]+  vertical bending$' "$tmp/cmp.txt" ||
  fail "compare participation: the driver seat's mode 8: $(grep -A14 '^modal participation' "$tmp/cmp.txt")"
units_under "$tmp/modes.txt" '^ *mode +frequency' || fail "modes table: $(cat "$tmp/modes.txt")"
units_under "$tmp/frf.txt" '^pair ' || fail "frf table: $(cat "$tmp/frf.txt")"
units_under "$tmp/beam.txt" '^mode +theory' || fail "beam modes table: $(cat "$tmp/beam.txt")"
units_under "$tmp/beam.txt" '^ +N +driver' || fail "beam convergence table"
units_under "$tmp/beam.txt" '^point +x +a_w' || fail "beam seat table"
units_under "$tmp/metrics.txt" '^channel +W +a_w' || fail "metrics table: $(cat "$tmp/metrics.txt")"
grep -q '^points.driver_seat.z.rmsi_peak .*\[m/s^2\]$' "$tmp/sweep.txt" || fail "sweep report: $(cat "$tmp/sweep.txt")"

# a flexible run names its modes (described on the whole deck before the cut to the vehicle's
# nodes): the description column of modes.csv, the same in summary.json's body.modes; the stick
# body's first vertical bending (30.2 Hz) and its twisting 37.0 Hz mode
fm=$tmp/cmp/flexible
head -1 "$fm/modes.csv" | grep -q ',share_floor\[-\],description$' || fail "run modes.csv header: $(head -1 "$fm/modes.csv")"
[ "$(tail -n +2 "$fm/modes.csv" | awk -F, '{ print $NF }' | tr '\n' ,)" = \
  "$(grep -o '"description": *"[^"]*"' "$fm/summary.json" | sed 's/.*: *"//; s/"$//' | tr '\n' ,)" ] ||
  fail "summary.json descriptions differ from modes.csv's"
awk -F, '$1 == 8 && $NF == "vertical bending" { v = 1 } $1 == 10 && $NF ~ /^torsion/ { t = 1 }
         NR > 1 && $NF == "" { exit 1 } END { exit !(v && t) }' "$fm/modes.csv" ||
  fail "run modes.csv descriptions: $(cut -d, -f1,2,9 "$fm/modes.csv" | head -8)"

# the --set examples compare --help gives are taken by the bundled comparison scenario
sets=$("$fr" compare --help | sed -n 's/.*flexride run (\(.*\))$/\1/p' | tr -d ' ' | tr ',' ' ')
[ -n "$sets" ] || fail "compare --help: no --set examples found"
args=()
for kv in $sets; do args+=(--set "$kv"); done
"$fr" -q compare scenarios/rigid_vs_flex_40kph.yaml --set duration=0.3 --set output.plots=false \
  "${args[@]}" --out "$tmp/help" 2> "$tmp/help.err" || fail "compare --help's examples ($sets) refused: $(cat "$tmp/help.err")"
rm -rf "$tmp"
echo "cli_units: ok"
