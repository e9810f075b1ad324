#!/bin/bash
# flexride run with the one-way body.attachments (vehicles/sedan_flex_links.yaml): the sedan
# over a bar under its left wheels, once with the FL tie rod and anti-roll bar on body nodes
# 9301 and 9311 and once with the FL lower-arm pivots alone (both nodes measured as points).
# Both runs complete; the loads' own share of the elastic deflection (the first run minus the
# second) is nonzero and has their sign: at rest the tie rod pulls the rack outboard (+y at
# the left), and as the left wheel rises over the bar the bar pushes the chassis up at its
# left link (+z), most at the bar. The body's normal modes alone (body.residual false: the
# residual modes at 24 nodes cost most of a run's time; the signs hold for any modal basis).
# usage: cli_flex_links.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_flex_links_tmp
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }

if command -v python3 > /dev/null; then # the deck is its generator's output
  python3 "$src/tools/scripts/gen_sedan_body.py" --links | cmp -s - "$src/vehicles/sedan_body_links.bdf" ||
    fail "vehicles/sedan_body_links.bdf differs from tools/scripts/gen_sedan_body.py --links"
fi
common=(--set "vehicle=$src/vehicles/sedan_flex_links.yaml" --set duration=0.25 --set solver.run_in=0.1
  --set road.1.x=3.0 --set road.1.y_min=0.0 --set road.1.y_max=2.0
  --set vehicle.body.points.tierod_fl=9301 --set vehicle.body.points.arb_fl=9311
  --set body.residual=false --set output.plots=false --set "output.channels=[elastic]" -q)
"$fr" run "$src/scenarios/rigid_vs_flex_40kph.yaml" "${common[@]}" --out "$tmp/on" ||
  fail "run with the FL one-way attachments"
"$fr" run "$src/scenarios/rigid_vs_flex_40kph.yaml" "${common[@]}" \
  --set "vehicle.body.attachments.FL={lca_front: 9201, lca_rear: 9202}" --out "$tmp/off" ||
  fail "run with the FL pivots alone"
# column of a channel in a channels.csv
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
f=$tmp/on/channels.csv g=$tmp/off/channels.csv
cy=$(col "$f" 'tierod_fl_elastic_dy\[m\]') cz=$(col "$f" 'arb_fl_elastic_dz\[m\]')
[ -n "$cy" ] && [ -n "$cz" ] && [ "$cy" = "$(col "$g" 'tierod_fl_elastic_dy\[m\]')" ] &&
  [ "$cz" = "$(col "$g" 'arb_fl_elastic_dz\[m\]')" ] || fail "channels: $(head -1 "$f")"
res=$(paste -d, "$f" "$g" | awk -F, -v cy="$cy" -v cz="$cz" -v n="$(head -1 "$f" | awk -F, '{print NF}')" '
  NR == 1 { next }
  { dy = $cy - $(n + cy); dz = $cz - $(n + cz) }
  NR == 2 { dy0 = dy }
  { a = dz < 0 ? -dz : dz; if (a > amax) { amax = a; zpk = dz; tpk = $1 } }
  END { printf "%.4e %.4e %.4e %.4f\n", dy0, zpk, amax, tpk }')
echo "tie rod node dy at rest, the loads' share: $(echo "$res" | cut -d' ' -f1) m;" \
  "ARB node dz at its largest: $(echo "$res" | cut -d' ' -f2) m at t = $(echo "$res" | cut -d' ' -f4) s"
echo "$res" | awk '{ exit !($1 > 1e-6 && $2 > 5e-6 && $2 == $3 && $4 > 0.15 && $4 < 0.25) }' ||
  fail "the one-way loads' deflection: $res"
echo "cli_flex_links: ok"
