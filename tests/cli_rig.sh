#!/bin/bash
# CLI checks of flexride rig (the four-poster rig) on the bundled sedan:
# - physics: a 1 mm heave dwell at 2 Hz (between body bounce, 1.41 Hz, and wheel hop): the
#   seats' steady-state vertical acceleration amplitude over the posts' (a sine fitted over
#   whole cycles) against the H1 estimate of a 0.5-8 Hz sweep (18 octaves per minute, 8 s
#   segments) at 2 Hz, within 3 % and 3 deg;
#   a 0.5 Hz dwell: quasi-static, the transmissibility within 3 % of the single-mode value
#   1 / (1 - (0.5 / 1.41)^2) = 1.14 and in phase (within 5 deg); no drive torque;
# - a drive file moves its posts alone (the effective road under the tire is the post), a
#   random input runs;
# - bad input refused with exit 2 at file:line:col, nothing written: a vehicle of one axle,
#   a sweep above the output's Nyquist rate, a drive file with the wrong posts, a missing
#   post, non-uniform time, a road that is not flat, a speed, a sweep with both a rate and a
#   duration, two inputs, an H1 segment longer than the record; flexride run of a rig
#   scenario.
# usage: cli_rig.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_rig_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

# scn NAME VEHICLE RIG_LINES...: a rig scenario in $tmp/NAME.yaml (the rig: section from line 4)
scn() {
  local name=$1 veh=$2
  shift 2
  {
    echo "vehicle: $src/vehicles/$veh"
    echo "road: [{type: flat}]"
    echo "output: {rate: 2000, plots: false}"
    echo "rig:"
    printf '  %s\n' "$@"
  } > "$tmp/$name.yaml"
}

# fit DIR F A T0 T1 CHANNEL: the channel's amplitude at F Hz over [T0, T1) (whole cycles) over
# the posts' acceleration amplitude A (2 pi F)^2, and its phase against theirs [deg]
fit() {
  awk -F, -v f="$2" -v A="$3" -v t0="$4" -v t1="$5" -v ch="$6" '
    NR == 1 { for (i = 1; i <= NF; i++) if ($i == ch) c = i; if (!c) exit 3; next }
    $1 >= t0 && $1 < t1 { w = 2 * 3.14159265358979 * f; s += $c * sin(w * $1); k += $c * cos(w * $1); n++ }
    END { if (!n) exit 4; amp = 2 * sqrt(s * s + k * k) / n
          ph = atan2(k, s) * 180 / 3.14159265358979 - 180; if (ph < -180) ph += 360
          printf "%.6f %.3f\n", amp / (A * w * w), ph }' "$1/channels.csv"
}
# h1 DIR F COLUMN: the column of transmissibility.csv at f = F
h1() {
  awk -F, -v f="$2" -v col="$3" '
    NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; if (!c) exit 3; next }
    ($1 - f) ^ 2 < 1e-12 { print $c; found = 1 } END { if (!found) exit 4 }' "$1/transmissibility.csv"
}
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= tol) }'; }

# ---- physics ----
"$fr" rig scenarios/four_poster_sweep.yaml --set rig.sweep.f1=8 --set rig.sweep.rate=18 \
  --set rig.transmissibility.segment=8 --set output.plots=false \
  --out "$tmp/sweep" -q 2> "$tmp/sweep.txt" || fail "sweep: $(cat "$tmp/sweep.txt")"
for f in channels.csv summary.json transmissibility.csv; do
  [ -s "$tmp/sweep/$f" ] || fail "sweep: no $f"
done
head -1 "$tmp/sweep/transmissibility.csv" | grep -q '^f\[Hz\],driver_seat_az_FL_mag\[-\],driver_seat_az_FL_phase\[deg\],driver_seat_az_FL_coh\[-\],driver_seat_az_FR_mag' ||
  fail "transmissibility.csv header: $(head -c 200 "$tmp/sweep/transmissibility.csv")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "drive_torque[N m]") c = i; next }
         $c != 0 { exit 1 }' "$tmp/sweep/channels.csv" || fail "sweep: a drive torque on the rig"

scn dwell2 sedan.yaml "phasing: heave" "dwell: {amplitude: 0.001, frequency: 2, cycles: 16}"
"$fr" rig "$tmp/dwell2.yaml" --out "$tmp/dwell2" -q 2> "$tmp/dwell2.txt" ||
  fail "dwell 2 Hz: $(cat "$tmp/dwell2.txt")"
for p in driver_seat rear_seat; do
  read -r T ph <<< "$(fit "$tmp/dwell2" 2 0.001 4 8 "${p}_az[m/s^2]")" || fail "dwell 2 Hz: fit $p"
  H=$(h1 "$tmp/sweep" 2 "${p}_az_FL_mag[-]") || fail "sweep: no H1 at 2 Hz for $p"
  Hp=$(h1 "$tmp/sweep" 2 "${p}_az_FL_phase[deg]") || fail "sweep: no phase at 2 Hz for $p"
  near "$H" "$T" "$(awk -v t="$T" 'BEGIN { print 0.03 * t }')" ||
    fail "$p at 2 Hz: the sweep's H1 $H against the dwell's $T (3 %)"
  near "$Hp" "$ph" 3 || fail "$p at 2 Hz: the sweep's phase $Hp deg against the dwell's $ph"
  echo "$p 2 Hz: dwell $T ($ph deg), sweep H1 $H ($Hp deg)"
done

scn dwell05 sedan.yaml "phasing: heave" "dwell: {amplitude: 0.001, frequency: 0.5, cycles: 6, ramp: 1}"
"$fr" rig "$tmp/dwell05.yaml" --out "$tmp/dwell05" -q 2> "$tmp/dwell05.txt" ||
  fail "dwell 0.5 Hz: $(cat "$tmp/dwell05.txt")"
qs=$(awk 'BEGIN { r = 0.5 / 1.41; print 1 / (1 - r * r) }')
for p in driver_seat rear_seat; do
  read -r T ph <<< "$(fit "$tmp/dwell05" 0.5 0.001 6 12 "${p}_az[m/s^2]")" || fail "dwell 0.5 Hz: fit $p"
  near "$T" "$qs" "$(awk -v q="$qs" 'BEGIN { print 0.03 * q }')" ||
    fail "$p at 0.5 Hz: transmissibility $T, not within 3 % of the quasi-static $qs"
  near "$ph" 0 5 || fail "$p at 0.5 Hz: phase $ph deg, not in phase with the posts"
  echo "$p 0.5 Hz: transmissibility $T ($ph deg), quasi-static single mode $qs"
done

# ---- the rig against the linearised vehicle at rest (flexride linear, an independent method:
# the joints' null space and the force Jacobians, no time stepping): the dwells' steady state
# within 2 % and 2 deg of |sum over the posts of H_road->point| / (2 pi f)^2 ----
"$fr" linear scenarios/four_poster_sweep.yaml --speed 0 --freq 0.5:2:2 --out "$tmp/linear" \
  > "$tmp/linear.txt" 2>&1 || fail "linear at rest: $(cat "$tmp/linear.txt")"
# lin F POINT: the linear model's heave transmissibility and its phase against the posts [deg]
lin() {
  awk -F, -v f="$1" -v out="$2_az" '
    NR > 1 && ($1 - f) ^ 2 < 1e-12 && $3 == out && $2 ~ /^road_/ {
      d = 3.14159265358979 / 180; re += $5 * cos($6 * d); im += $5 * sin($6 * d); n++ }
    END { if (n != 4) exit 4; w = 2 * 3.14159265358979 * f
          ph = atan2(im, re) / d - 180; if (ph < -180) ph += 360
          printf "%.6f %.3f\n", sqrt(re * re + im * im) / (w * w), ph }' "$tmp/linear/frf.csv"
}
for c in "dwell05 0.5 6 12" "dwell2 2 4 8"; do
  read -r d f t0 t1 <<< "$c"
  for p in driver_seat rear_seat; do
    read -r T ph <<< "$(fit "$tmp/$d" "$f" 0.001 "$t0" "$t1" "${p}_az[m/s^2]")" || fail "$d: fit $p"
    read -r L lph <<< "$(lin "$f" "$p")" || fail "linear: no FRF at $f Hz for $p"
    near "$T" "$L" "$(awk -v l="$L" 'BEGIN { print 0.02 * l }')" ||
      fail "$p at $f Hz: the rig's dwell $T against the linear model's $L (2 %)"
    near "$ph" "$lph" 2 || fail "$p at $f Hz: the dwell's phase $ph deg against the linear $lph"
    echo "$p $f Hz: rig dwell $T ($ph deg), linear $L ($lph deg)"
  done
done

# ---- a drive file, a random input ----
awk 'BEGIN { print "time,fl,fr,rl,rr"
             for (k = 0; k <= 1000; k++) { t = k / 1000; printf "%.3f,%.9f,0,0,0\n", t, 0.001 * sin(2 * 3.14159265358979 * 3 * t) } }' \
  > "$tmp/drive.csv"
scn file sedan.yaml "file: drive.csv" "transmissibility: {segment: 0.5}"
"$fr" rig "$tmp/file.yaml" --out "$tmp/file" -q 2> "$tmp/file.txt" || fail "drive file: $(cat "$tmp/file.txt")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "FL_road_height[m]") a = i; if ($i == "FR_road_height[m]") b = i }; next }
         { if ($a > m) m = $a; if ($b != 0) other = 1 }
         END { exit !(m > 0.99e-3 && m < 1.001e-3 && !other) }' "$tmp/file/channels.csv" ||
  fail "drive file: FL's post is not the file's 1 mm, or another post moved"
scn random sedan.yaml "phasing: warp" "random: {rms: 0.001, f0: 1, f1: 20, duration: 2}" \
  "transmissibility: {segment: 1}"
"$fr" rig "$tmp/random.yaml" --out "$tmp/random" -q 2> "$tmp/random.txt" ||
  fail "random: $(cat "$tmp/random.txt")"
[ -s "$tmp/random/transmissibility.csv" ] || fail "random: no transmissibility.csv"

# ---- bad input: exit 2, the mark, nothing written ----
# refused NAME REGEX [flexride arguments...]
refused() {
  local name=$1 re=$2
  shift 2
  "$@" --out "$tmp/out_$name" -q > /dev/null 2> "$tmp/$name.txt"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, not 2: $(cat "$tmp/$name.txt")"
  grep -Eq "$re" "$tmp/$name.txt" || fail "$name: message '$(cat "$tmp/$name.txt")' lacks /$re/"
  [ ! -e "$tmp/out_$name" ] || [ -z "$(ls -A "$tmp/out_$name")" ] || fail "$name: wrote $(ls -A "$tmp/out_$name")"
}
scn one_axle e90_front_kc.yaml "sweep: {amplitude: 0.001, f0: 0.5, f1: 8, rate: 18}"
refused one_axle "e90_front_kc.yaml: expected a vehicle with a front and a rear axle for the rig \(four tires, one on each post\), found the front axle only" \
  "$fr" rig "$tmp/one_axle.yaml"
scn nyquist sedan.yaml "phasing: heave" "sweep: {amplitude: 0.001, f0: 0.5, f1: 1200, rate: 18}"
refused nyquist "nyquist.yaml:6:[0-9]+: rig.sweep.f1: expected a frequency below the output's Nyquist rate 1000 Hz \(output.rate 2000 Hz\), found 1200 Hz" \
  "$fr" rig "$tmp/nyquist.yaml"
refused nyquist_set "^flexride: --set:1:[0-9]+: rig.sweep.f1: expected a frequency below the output's Nyquist rate 1000 Hz \(output.rate 2000 Hz\), found 1000 Hz" \
  "$fr" rig scenarios/four_poster_sweep.yaml --set rig.sweep.f1=1000
printf 'time,fl,fr,rl,rx\n0,0,0,0,0\n0.001,0,0,0,0\n' > "$tmp/posts.csv"
scn posts sedan.yaml "file: posts.csv"
refused posts "posts.csv:1:15: expected column 5 to be 'rr' \(the columns time, fl, fr, rl, rr: one per post\), found 'rx'" \
  "$fr" rig "$tmp/posts.yaml"
printf 'time,fl,fr,rl\n0,0,0,0\n0.001,0,0,0\n' > "$tmp/three.csv"
scn three sedan.yaml "file: three.csv"
refused three "three.csv:1:1: expected the columns time, fl, fr, rl, rr \(one per post\), found 4 column\(s\): no column 'rr'" \
  "$fr" rig "$tmp/three.yaml"
printf 'time,fl,fr,rl,rr\n0,0,0,0,0\n0.001,0,0,0,0\n0.002,0,0,0,0\n0.0035,0,0,0,0\n' > "$tmp/uneven.csv"
scn uneven sedan.yaml "file: uneven.csv"
refused uneven "uneven.csv:5:1: time: expected uniform steps of 0.001 s \(the first\), found 0.0015 s" \
  "$fr" rig "$tmp/uneven.yaml"
refused bar "rig: .*road: expected a flat road under the posts|road: expected a flat road under the posts \(\{type: flat\}\), found road.1 of type bar" \
  "$fr" rig scenarios/four_poster_sweep.yaml --set 'road=[{type: flat}, {type: bar, x: 3, height: 0.01, width: 0.01}]'
refused speed "speed: expected no speed in a scenario with a rig: section" \
  "$fr" rig scenarios/four_poster_sweep.yaml --set speed=40
refused run "four_poster_sweep.yaml: rig: a scenario with a rig: section runs with flexride rig" \
  "$fr" run scenarios/four_poster_sweep.yaml
scn both sedan.yaml "sweep: {amplitude: 0.001, f0: 0.5, f1: 8, rate: 18, duration: 10}"
refused both "both.yaml:5:[0-9]+: rig.sweep: expected one of rate \(octaves per minute\) and duration \[s\], found both" \
  "$fr" rig "$tmp/both.yaml"
scn two sedan.yaml "sweep: {amplitude: 0.001, f0: 0.5, f1: 8, rate: 18}" "dwell: {amplitude: 0.001, frequency: 2, cycles: 4}"
refused two "two.yaml:4:1: rig: expected one input \(sweep, dwell, random or file\), found 2" \
  "$fr" rig "$tmp/two.yaml"
scn seg sedan.yaml "dwell: {amplitude: 0.001, frequency: 2, cycles: 4}"
refused seg "seg.yaml:4:1: rig.transmissibility: expected an H1 segment \(rig.transmissibility.segment, default 8 s\) of at most the record's 2 s, found 8 s" \
  "$fr" rig "$tmp/seg.yaml"
echo "cli_rig: ok"
