#!/bin/bash
# CLI checks of the double-wishbone sedan (vehicles/sedan_dw.yaml): flexride run over the bar
# completes (exit 0) with the static ride heights within 5 mm of design at every corner and
# every value of channels.csv and spectra.csv a finite number; flexride kc completes every
# test of both axles (steer on the front's rack, not on the rear's toe links) with status ok
# and the front's bump camber of a short-long arm (negative, over 10 deg/m).
# usage: cli_dw.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_dw_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$fr" run scenarios/bump_bar_40kph_dw.yaml --set duration=1.0 --set output.plots=false \
  --out "$tmp/run" > "$tmp/run.txt" 2>&1; rc=$?
[ $rc -eq 0 ] || fail "run: exit $rc: $(cat "$tmp/run.txt")"
line=$(grep '^ride heights' "$tmp/run.txt") || fail "run: no ride heights line"
n=$(echo "$line" | grep -oE '[A-Z]{2} [0-9.]+ m \([-+][0-9.]+ m\)' |
  awk '{ d = substr($4, 2) + 0; if (d < 0) d = -d; if (d <= 0.005) n++ } END { print n + 0 }')
[ "$n" -eq 4 ] || fail "run: ride heights not within 5 mm of design: $line"
for f in channels.csv spectra.csv; do
  [ -f "$tmp/run/$f" ] || fail "run: no $f"
  awk -F, 'NR > 1 { for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/) exit 1 }
           END { if (NR < 3) exit 1 }' "$tmp/run/$f" || fail "run: $f holds a value that is not a finite number"
done

"$fr" kc vehicles/sedan_dw.yaml --no-plots --out "$tmp/kc" > "$tmp/kc.txt" 2>&1; rc=$?
[ $rc -eq 0 ] || fail "kc: exit $rc: $(tail -3 "$tmp/kc.txt")"
grep -q '"status": "ok"' "$tmp/kc/summary.json" || fail "kc: summary.json status"
grep -q '^steer,FL,' "$tmp/kc/kc.csv" || fail "kc: no steer rows on the front"
grep -q '^steer,RL,' "$tmp/kc/kc.csv" && fail "kc: steer rows on the rear (toe links)"
grep -q '^parallel,RR,' "$tmp/kc/kc.csv" || fail "kc: no rear parallel rows"
awk '/^front axle/ { f = 1 } f && /bump camber/ { sub(/.*bump camber /, ""); print $1 + 0; exit }' \
  "$tmp/kc.txt" | awk '{ exit !($1 < -10) }' || fail "kc: front bump camber: $(grep 'bump camber' "$tmp/kc.txt" | head -1)"
echo "cli_dw: ok"
