#!/bin/bash
# flexride compare on the double-wishbone sedan with its body model (scenarios/
# dw_rigid_vs_flex_40kph.yaml, vehicles/sedan_dw_flex.yaml: the modes loaded at the
# coil-overs' chassis ends, nodes 9001-9004), shortened: both runs complete, every number of
# compare.csv is finite, the flexible run's coil-over (mount) forces are nonzero and carry the
# static load (their sum near the sprung weight's share), its elastic motion at the
# measurement points is nonzero, and the flexible vertical driver-seat rmsi_peak differs from
# the rigid one.
# usage: cli_dw_flex.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_dw_flex_tmp
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }

"$fr" compare "$src/scenarios/dw_rigid_vs_flex_40kph.yaml" --set duration=0.5 \
  --set solver.run_in=0.1 --set road.1.x=3.0 --set output.plots=false -q --out "$tmp/out" ||
  fail "flexride compare exited $?"
c=$tmp/out/compare.csv f=$tmp/out/flexible/channels.csv
[ -s "$c" ] && [ -s "$f" ] || fail "no compare.csv or flexible/channels.csv"
# every value of compare.csv's numeric columns finite (an empty diff: below significance)
awk -F, 'NR > 1 { for (k = 4; k <= NF; k++) if ($k != "" && ($k ~ /nan|inf/ || $k + 0 != $k + 0)) { print NR ": " $0; bad = 1 } }
  END { exit bad }' "$c" || fail "compare.csv: a value not finite"
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
res=$(awk -F, -v a="$(col "$f" 'FL_strut_force\[N\]')" -v b="$(col "$f" 'FR_strut_force\[N\]')" \
  -v r="$(col "$f" 'RL_strut_force\[N\]')" -v s="$(col "$f" 'RR_strut_force\[N\]')" \
  -v z="$(col "$f" 'driver_seat_elastic_dz\[m\]')" '
  function ab(x) { return x < 0 ? -x : x }
  NR == 1 { next }
  { m = ab($a); if (ab($b) < m) m = ab($b); if (ab($r) < m) m = ab($r); if (ab($s) < m) m = ab($s)
    if (NR == 2 || m < fmin) fmin = m
    e = $z < 0 ? -$z : $z; if (e > emax) emax = e }
  NR == 2 { sum0 = -($a + $b + $r + $s) } # strut_force: the unit in compression negative
  END { printf "%.6g %.6g %.6g\n", fmin, sum0, emax }' "$f")
echo "flexible run: smallest |coil-over force| $(echo "$res" | cut -d' ' -f1) N, their sum at t = 0" \
  "$(echo "$res" | cut -d' ' -f2) N, driver seat elastic |dz| up to $(echo "$res" | cut -d' ' -f3) m"
echo "$res" | awk '{ exit !($1 > 100 && $2 > 10000 && $2 < 30000 && $3 > 1e-7 && $3 < 1e-2) }' ||
  fail "the flexible run's coil-over forces or elastic motion: $res"
awk -F, '$1 == "driver_seat" && $2 == "z" && $3 == "rmsi_peak" { found = 1; d = $6 < 0 ? -$6 : $6
  print "driver seat z rmsi_peak: rigid " $4 ", flexible " $5 " m/s^2 (" $6 " %)"; exit !(d > 1) }
  END { if (!found) exit 1 }' "$c" || fail "compare.csv: the driver seat z rmsi_peak"
echo "cli_dw_flex: ok"
