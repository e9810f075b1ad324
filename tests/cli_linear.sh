#!/bin/bash
# CLI checks of flexride linear: the bump-bar sedan's modes.csv (its header, bounce, pitch,
# roll and the axles' wheel hop named), frf.csv (500 log-spaced frequencies from 0.5 to 80 Hz,
# every input to every output, finite), modes.json (each mode's energy shares summing to 1);
# two runs bit for bit; the flexible body's warning; a vehicle that does not settle (a rough
# road under the wheels) exit 1 naming the residual, nothing written; bad options exit 2,
# nothing written.
# usage: cli_linear.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_linear_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

for r in 1 2; do
  "$fr" linear scenarios/bump_bar_40kph.yaml --out "$tmp/run$r" > "$tmp/out$r.txt" 2>&1 ||
    fail "bump bar run $r: $(cat "$tmp/out$r.txt")"
done
d=$tmp/run1
[ "$(head -1 "$d/modes.csv")" = "mode,freq[Hz],damping[-],description" ] || fail "modes.csv header"
for m in bounce pitch roll "front axle hop" "rear axle hop"; do
  grep -q ",$m\$" "$d/modes.csv" || fail "modes.csv has no '$m' mode"
done
# bounce and pitch first, near the free decay's 1.41 and 1.47 Hz (dampers on: a little higher)
awk -F, 'NR == 2 && ($4 != "bounce" || $2 < 1.38 || $2 > 1.50) { exit 1 }
         NR == 3 && ($4 != "pitch" || $2 < 1.43 || $2 > 1.56) { exit 1 }' "$d/modes.csv" ||
  fail "modes.csv: bounce and pitch not first near 1.41 and 1.47 Hz: $(sed -n 2,3p "$d/modes.csv")"
[ "$(head -1 "$d/frf.csv")" = "freq[Hz],input,output,unit,magnitude,phase[deg]" ] ||
  fail "frf.csv header"
# (4 tire inputs + 2 tracks) x (4 points x 3 + 4 tire loads) outputs x 500 frequencies
[ "$(wc -l < "$d/frf.csv")" -eq $((1 + 500 * 6 * 16)) ] ||
  fail "frf.csv has $(wc -l < "$d/frf.csv") lines, not 1 + 500 x 96"
# a track's input is its front and rear wheels' with the wheelbase delay: at the lowest
# frequency nearly their sum (driver seat az), and the delay's notch at V / L (4.03 Hz) shows
python3 - "$d/frf.csv" <<'PY' || fail "frf.csv: the track inputs"
import csv, sys
rows = {}
for r in csv.DictReader(open(sys.argv[1])):
    rows[(r["freq[Hz]"], r["input"], r["output"])] = float(r["magnitude"])
f0 = "0.5"
fl, rl, tl = (rows[(f0, i, "driver_seat_az")] for i in ("road_FL", "road_RL", "track_left"))
assert tl < fl + rl and tl > 0.8 * (fl + rl), (fl, rl, tl)
PY
awk -F, 'NR > 1 { if (!($5 + 0 == $5 + 0) || $5 ~ /nan|inf/ || $6 ~ /nan|inf/) exit 1
                  f[$1] = 1 }
         END { n = 0; for (k in f) n++; if (n != 500) exit 1 }' "$d/frf.csv" ||
  fail "frf.csv: a value not finite, or not 500 frequencies"
[ "$(sed -n 2p "$d/frf.csv" | cut -d, -f1)" = "0.5" ] && [ "$(tail -1 "$d/frf.csv" | cut -d, -f1)" = "80" ] ||
  fail "frf.csv: the grid is not 0.5 to 80 Hz"
python3 - "$d/modes.json" <<'PY' || fail "modes.json: energy shares"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["model"]["coordinates"] > 6 and d["modes"]
for m in d["modes"]:
    s = sum(m["energy_share"].values())
    assert abs(s - 1) < 1e-9, (m["mode"], s)
    assert abs(sum(m["chassis_share"].values()) - m["energy_share"]["chassis"]) < 1e-9
PY
for f in modes.csv modes.json frf.csv; do
  cmp -s "$tmp/run1/$f" "$tmp/run2/$f" || fail "two runs differ in $f"
done

# the ISO 8608 road's response: psd.csv and summary.json, the road's G_d(n0) and tracks stated
"$fr" -q linear scenarios/iso8608_C_60kph.yaml --out "$tmp/iso" --freq 1:20:10 2> "$tmp/iso.txt" ||
  fail "iso8608: $(cat "$tmp/iso.txt")"
[ "$(wc -l < "$tmp/iso/psd.csv")" -eq 201 ] || fail "iso8608: psd.csv is not 200 bands"
python3 - "$tmp/iso/summary.json" <<'PY' || fail "iso8608: summary.json"
import json, math, sys
d = json.load(open(sys.argv[1]))
r = d["road"]
assert abs(r["gd_n0_m3"] / 256e-6 - 1) < 1e-9 and r["track_coherence"] == 0.0, r
assert abs(r["wheelbase_delay_s"] - 2.757 / (60 / 3.6)) < 1e-3, r
for p, v in d["points"].items():
    for k in "xyz":
        assert 0 < v[k]["a_w"] < 1.2 * v[k]["rms"], (p, k, v[k])
        assert math.isfinite(v[k]["a_w"])
assert 0.3 < d["points"]["driver_seat"]["z"]["a_w"] < 3
PY
[ ! -e "$tmp/run1/psd.csv" ] || fail "bump bar: a psd.csv without a random road"

# the flexible body held rigid: said
"$fr" -q linear scenarios/rigid_vs_flex_40kph.yaml --out "$tmp/flex" --freq 1:20:10 \
  2> "$tmp/flex.txt" || fail "flexible body: $(cat "$tmp/flex.txt")"
grep -q "warning: linear: the flexible body's elastic coordinates are not in the linear model" \
  "$tmp/flex.txt" || fail "flexible body: no warning: $(cat "$tmp/flex.txt")"
[ "$(wc -l < "$tmp/flex/frf.csv")" -eq $((1 + 10 * 6 * 16)) ] || fail "--freq 1:20:10: rows"

# no equilibrium: the wheels on the rough road (exit 1, the residual named, nothing written)
"$fr" -q linear scenarios/iso8608_C_60kph.yaml --set x_start=100 --out "$tmp/rough" \
  2> "$tmp/rough.txt"; rc=$?
[ $rc -eq 1 ] || fail "rough road: exit $rc, not 1: $(cat "$tmp/rough.txt")"
grep -q "linear: no equilibrium to linearise about: .*residual" "$tmp/rough.txt" ||
  fail "rough road: message '$(cat "$tmp/rough.txt")'"
[ ! -e "$tmp/rough" ] || fail "rough road: wrote $tmp/rough"

# bad options: exit 2, nothing written
for a in "--freq 80:0.5:100" "--freq 0.5:80:1" "--freq x" "--bogus 1" "--set nosuchkey=1"; do
  # shellcheck disable=SC2086
  "$fr" -q linear scenarios/bump_bar_40kph.yaml $a --out "$tmp/bad" 2> "$tmp/bad.txt"; rc=$?
  [ $rc -eq 2 ] || fail "'$a': exit $rc, not 2"
  [ ! -e "$tmp/bad" ] || fail "'$a': wrote $tmp/bad"
done
rm -rf "$tmp"
echo "cli_linear: ok"
