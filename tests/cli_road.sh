#!/bin/bash
# flexride road export end to end: the ISO 8608 scenario's road written as OpenCRG (binary
# doubles) and run back as a crg road gives the same road heights under all four wheels
# (1e-12 m) and the same run; bad usage and a bad crg road refused with exit 2, nothing written.
# usage: cli_road.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_road_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$fr" road export scenarios/iso8608_C_60kph.yaml --out "$tmp/iso.crg" --increment 0.02 \
  --format KDBI > "$tmp/export.txt" || fail "export"
x0=$(grep -oE 'x0: [-0-9.e+]+' "$tmp/export.txt" | head -1 | cut -c5-)
[ -n "$x0" ] || fail "export printed no x0: $(cat "$tmp/export.txt")"
grep -q "^\$ROAD_CRG" "$tmp/iso.crg" || fail "no \$ROAD_CRG block"
cat > "$tmp/back.yaml" << EOT
vehicle: $src/vehicles/sedan.yaml
speed: 60
duration: 8.0
road:
  - {type: crg, file: iso.crg, x0: $x0}
solver:
  dt: 0.0005
output:
  rate: 2000
EOT
set_short=(--set duration=0.5 --set output.plots=false)
"$fr" run scenarios/iso8608_C_60kph.yaml "${set_short[@]}" --out "$tmp/orig" -q || fail "run orig"
"$fr" run "$tmp/back.yaml" "${set_short[@]}" --out "$tmp/back" -q || fail "run back"
python3 - "$tmp/orig/channels.csv" "$tmp/back/channels.csv" << 'EOT' || fail "profiles differ"
import csv, sys
a = list(csv.reader(open(sys.argv[1]))); b = list(csv.reader(open(sys.argv[2])))
assert len(a) == len(b) > 100, (len(a), len(b))
cols = [i for i, n in enumerate(a[0]) if 'road_height' in n]
assert len(cols) == 4, a[0]
road = max(abs(float(x[i]) - float(y[i])) for x, y in zip(a[1:], b[1:]) for i in cols)
run = max(abs(float(x[i]) - float(y[i])) for x, y in zip(a[1:], b[1:]) for i in range(len(x)))
print("road heights differ by at most %.3g m, any channel by %.3g" % (road, run))
assert road <= 1e-12 and run <= 1e-6
EOT
# usage and input errors: exit 2, nothing written
"$fr" road export scenarios/iso8608_C_60kph.yaml --out "$tmp/x.crg" --format XYZ 2> "$tmp/e1"
[ $? -eq 2 ] && [ ! -e "$tmp/x.crg" ] && grep -q "expected LRFI, LDFI, KRBI or KDBI" "$tmp/e1" ||
  fail "bad --format: $(cat "$tmp/e1")"
"$fr" road export scenarios/iso8608_C_60kph.yaml 2> "$tmp/e2"
[ $? -eq 2 ] && grep -q "expected --out" "$tmp/e2" || fail "no --out: $(cat "$tmp/e2")"
"$fr" road export "$tmp/nope.yaml" --out "$tmp/x.crg" 2> "$tmp/e3"
[ $? -eq 2 ] && [ ! -e "$tmp/x.crg" ] || fail "missing scenario: $(cat "$tmp/e3")"
# a crg road that lies about its size: the run refused before any work, nothing written
sed 's/REFERENCE_LINE_END_U     = /REFERENCE_LINE_END_U     = 1/' "$tmp/iso.crg" > "$tmp/lies.crg"
sed 's/iso.crg/lies.crg/' "$tmp/back.yaml" > "$tmp/lies.yaml"
"$fr" run "$tmp/lies.yaml" --out "$tmp/lies" 2> "$tmp/e4"
[ $? -eq 2 ] && [ ! -e "$tmp/lies" ] && grep -q "lies.yaml:5:.*lies.crg:8:1: REFERENCE_LINE_END_U: expected" "$tmp/e4" ||
  fail "lying header: $(cat "$tmp/e4")"
echo "cli_road: ok"
