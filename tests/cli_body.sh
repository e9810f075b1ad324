#!/bin/bash
# CLI checks of flexride modes and flexride frf on the sedan body: outputs and their headers,
# exit code 2 and no output for bad input and usage, --quiet silence.
# usage: cli_body.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_body_tmp
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }

"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 12 --out "$tmp/m" > "$tmp/m.txt" || fail "modes run"
head -1 "$tmp/m/modes.csv" | grep -qx 'mode,frequency\[Hz\],zeta\[-\],description' || fail "modes.csv header"
[ "$(wc -l < "$tmp/m/modes.csv")" -eq 19 ] || fail "modes.csv rows"
grep -q '^FBM 2$' "$tmp/m/body.fbm" || fail "body.fbm (version 2: with descriptions)"
grep -q '^nnode 8$' "$tmp/m/body.fbm" || fail "body.fbm default nodes (9001-9004, 9101-9104)"
[ ! -e "$tmp/m/modes.vtk" ] || fail "a VTK file without --vtk"
# the modal file keeps each mode's description from the shapes at every node
[ "$(sed -n '/^descriptions$/,/^nodes$/p' "$tmp/m/body.fbm" | sed '1d;$d' | cut -d' ' -f2- | tr '\n' ,)" = \
  "$(tail -n +2 "$tmp/m/modes.csv" | cut -d, -f4 | tr '\n' ,)" ] || fail "body.fbm descriptions"
# --vtk: the mesh and the shapes at every node, read back by a legacy VTK reader
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 12 --out "$tmp/v" --vtk "$tmp/v.vtk" -q || fail "modes --vtk"
[ "$(awk -f "$src/tests/vtk_check.awk" "$tmp/v.vtk")" = "points 260 cells 378 vectors 12" ] ||
  fail "modes --vtk: $(awk -f "$src/tests/vtk_check.awk" "$tmp/v.vtk")"
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 12 --out "$tmp/vx" --vtk "$tmp/none/v.vtk" -q 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/vx" ] && grep -q -- "--vtk: expected a file in an existing folder" "$tmp/err.txt" ||
  fail "modes --vtk in a missing folder: $rc $(cat "$tmp/err.txt")"
# --vehicle: the nodes the vehicle couples or measures at (mounts, points, attachments), its
# body this deck, else exit 2 with nothing written
"$fr" modes "$src/vehicles/sedan_body_pivots.bdf" --modes 4 --vehicle "$src/vehicles/sedan_flex_pivots.yaml" --out "$tmp/vh" -q || fail "modes --vehicle"
[ "$(sed -n '/^nodes$/,/^shapes$/p' "$tmp/vh/body.fbm" | sed '1d;$d' | cut -d' ' -f1 | tr '\n' ' ')" = \
  "9001 9002 9003 9004 9101 9102 9104 9103 9201 9202 9203 9204 9205 9206 9207 9208 " ] || fail "--vehicle nodes"
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 4 --vehicle "$src/vehicles/sedan_flex_pivots.yaml" --out "$tmp/vh2" -q 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/vh2" ] && grep -q -- "--vehicle: expected a vehicle whose body model is .*sedan_body.bdf" "$tmp/err.txt" ||
  fail "modes --vehicle of another body: $rc $(cat "$tmp/err.txt")"
# --all-nodes: every grid
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 4 --all-nodes --out "$tmp/an" -q || fail "modes --all-nodes"
grep -q '^nnode 260$' "$tmp/an/body.fbm" || fail "--all-nodes: $(grep nnode "$tmp/an/body.fbm")"
grep -q 'torsion' "$tmp/m/modes.csv" || fail "a torsion mode"
[ -z "$("$fr" modes "$src/vehicles/sedan_body.bdf" --modes 8 --quiet --out "$tmp/q")" ] || fail "--quiet prints"

"$fr" modes "$src/vehicles/sedan_body.bdf" --method cb --modes 20 --out "$tmp/cb" > /dev/null || fail "cb run"
grep -q '^method cb$' "$tmp/cb/body.fbm" || fail "cb modal file"

# residual modes of the strut mounts (x, y, z at 9001-9004) in the modal file: 40 modes reach
# 156 Hz, so 12 points x 2 blocks in each of the bands 156 Hz-1 kHz and above
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 40 --residual-vector --out "$tmp/rv" > /dev/null || fail "modes --residual-vector run"
grep -q '^nresidual 48$' "$tmp/rv/body.fbm" || fail "body.fbm nresidual: $(grep -m1 nresidual "$tmp/rv/body.fbm")"
[ "$(grep -c ',residual$' "$tmp/rv/modes.csv")" -eq 48 ] || fail "modes.csv residual rows"
awk -F, 'NR > 1 && $4 == "residual" && !($2 > 156 && ($2 < 1000 ? $3 == 0.1 : $3 == 1)) { exit 1 }' \
  "$tmp/rv/modes.csv" || fail "residual mode frequencies and damping"
for bad in "--blocks 2" "--residual-vector --method cb" "--residual-vector --blocks 0"; do
  "$fr" modes "$src/vehicles/sedan_body.bdf" $bad --out "$tmp/rvb" 2> /dev/null; rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/rvb" ] || fail "modes $bad: exit $rc"
done

# bad deck: exit 2, the location in the message, nothing written
printf 'GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,oops\n' > "$tmp/bad.bdf"
"$fr" modes "$tmp/bad.bdf" --out "$tmp/bad" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] || fail "bad deck exit $rc"
grep -q 'bad.bdf:2:15: GRID field 6 (X): expected a real number' "$tmp/err.txt" || fail "bad deck message: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/bad" ] || fail "output written for a bad deck"
# the deck cut short at a card boundary: truncated (no ENDDATA), nothing written
head -600 "$src/vehicles/sedan_body.bdf" > "$tmp/cut.bdf"
"$fr" modes "$tmp/cut.bdf" --out "$tmp/cutb" 2> "$tmp/err6.txt"; rc=$?
[ $rc -eq 2 ] && grep -q 'cut.bdf:601:1: BEGIN BULK: expected ENDDATA, found the end of the file' "$tmp/err6.txt" && [ ! -e "$tmp/cutb" ] || fail "truncated deck: $rc $(cat "$tmp/err6.txt")"
"$fr" modes "$src/vehicles/sedan_body.bdf" --method wrong --out "$tmp/u" 2> /dev/null; [ $? -eq 2 ] || fail "usage exit"
"$fr" modes "$src/vehicles/sedan_body.bdf" --scale NOPE=2 --out "$tmp/u2" 2> "$tmp/err2.txt"; rc=$?
[ $rc -eq 2 ] && grep -q "no \$GROUP named 'NOPE'" "$tmp/err2.txt" || fail "unknown group: $rc $(cat "$tmp/err2.txt")"

# MSC Nastran's reference deck through the command: its ten frequencies (Hz, 7 digits)
ref=$src/tests/nastran_beam_modes/beam_modes.dat
"$fr" modes "$ref" --constrained --quiet --out "$tmp/nb" || fail "reference deck run"
worst=$(awk -F, 'BEGIN { split("456.6603 456.6603 2674.587 2674.587 3554.923 4507.487 6626.104 6626.104 11111.58 11111.58", f, " ") }
  NR > 1 { d = $2 / f[NR - 1] - 1; d = d < 0 ? -d : d; if (d > w) w = d; n++ }
  END { printf "%d %.1e", n, w }' "$tmp/nb/modes.csv")
[ "${worst%% *}" = 10 ] && awk -v w="${worst#* }" 'BEGIN { exit !(w + 0 < 1e-5) }' || fail "reference deck frequencies: $worst"
echo "reference deck: 10 frequencies, worst difference to MSC Nastran ${worst#* }"

# punch round trip: --write-punch, then --punch of that file gives the same modes
"$fr" modes "$src/vehicles/sedan_body.bdf" --modes 12 --write-punch --quiet --out "$tmp/p" || fail "write-punch run"
[ "$(grep -c '^\$EIGENVALUE' "$tmp/p/modes.pch")" -eq 18 ] || fail "modes.pch: 18 modes"
"$fr" modes "$src/vehicles/sedan_body.bdf" --punch "$tmp/p/modes.pch" --quiet --out "$tmp/pi" || fail "punch import run"
grep -q '^method punch$' "$tmp/pi/body.fbm" || fail "punch modal file"
grep -q '^ortho_mass [0-9]' "$tmp/pi/body.fbm" || fail "punch orthogonality residual"
worst=$(paste -d, "$tmp/p/modes.csv" "$tmp/pi/modes.csv" | awk -F, 'NR > 1 {
  if ($4 != $8) { print "description " NR; exit }
  d = $2 - $6; d = d < 0 ? -d : d; r = $2 > 0 ? d / $2 : d; if (r > w) w = r }
  END { printf "%.1e", w }')
awk -v w="$worst" 'BEGIN { exit !(w + 0 < 1e-9) }' || fail "punch round trip frequencies: $worst"
echo "punch round trip: worst relative frequency difference $worst"
# a bad punch file: exit 2, the location in the message, nothing written
sed '24s/E/x/3' "$tmp/p/modes.pch" > "$tmp/bad.pch"
cmp -s "$tmp/bad.pch" "$tmp/p/modes.pch" && fail "bad.pch not edited"
"$fr" modes "$src/vehicles/sedan_body.bdf" --punch "$tmp/bad.pch" --out "$tmp/pb" 2> "$tmp/err4.txt"; rc=$?
[ $rc -eq 2 ] || fail "bad punch exit $rc"
# the column of the edited T3 value (one further right when it is positive: no sign)
col=$(sed -n 24p "$tmp/bad.pch" | awk '{ print index($0, $5) }')
grep -q "bad.pch:24:$col: grid 9: expected a real number (T3), found '$(sed -n 24p "$tmp/bad.pch" | awk '{ print $5 }')'" "$tmp/err4.txt" || fail "bad punch message (column $col): $(cat "$tmp/err4.txt")"
[ ! -e "$tmp/pb" ] || fail "output written for a bad punch file"
head -c 3000 "$tmp/p/modes.pch" > "$tmp/cut.pch"
"$fr" modes "$src/vehicles/sedan_body.bdf" --punch "$tmp/cut.pch" --out "$tmp/pc" 2> "$tmp/err5.txt"; rc=$?
[ $rc -eq 2 ] && grep -q 'cut.pch:[0-9]*:' "$tmp/err5.txt" && [ ! -e "$tmp/pc" ] || fail "truncated punch: $rc $(cat "$tmp/err5.txt")"

"$fr" frf "$src/vehicles/sedan_body.bdf" --preset ipi --range 1:60 --step 2 --out "$tmp/f" > /dev/null || fail "frf run"
head -1 "$tmp/f/frf.csv" | grep -q '^frequency\[Hz\],in9001z_out9001z_mag\[(m/s^2)/N\],in9001z_out9001z_phase\[deg\]' || fail "frf.csv header"
[ "$(wc -l < "$tmp/f/frf.csv")" -eq 31 ] || fail "frf.csv rows"
# free modes carry residual modes by default; --no-residual drops them; misused options exit 2
"$fr" frf "$src/vehicles/sedan_body.bdf" --input 9001:z --output 9001:z --range 1:20 --out "$tmp/fr1" | grep -q 'and [0-9]* residual modes' || fail "frf default residual modes"
"$fr" frf "$src/vehicles/sedan_body.bdf" --input 9001:z --output 9001:z --range 1:20 --no-residual --out "$tmp/fr2" | grep -q 'residual modes' && fail "frf --no-residual"
for bad in "--no-residual --blocks 2" "--residual --blocks 2" "--method cb --residual-vector" "--method cb --residual" "--blocks 21"; do
  "$fr" frf "$src/vehicles/sedan_body.bdf" --input 9001:z --output 9001:z $bad --out "$tmp/frb" 2> /dev/null; rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/frb" ] || fail "frf $bad: exit $rc"
done
"$fr" frf "$src/vehicles/sedan_body.bdf" --input 9001:w --output 9101:z --out "$tmp/f2" 2> /dev/null; [ $? -eq 2 ] || fail "bad point exit"
"$fr" frf "$src/vehicles/sedan_body.bdf" --input 7777:z --output 9101:z --out "$tmp/f3" 2> "$tmp/err3.txt"; rc=$?
[ $rc -eq 2 ] && grep -q "node 7777" "$tmp/err3.txt" && [ ! -e "$tmp/f3" ] || fail "unknown node: $rc"
# modal against direct FE FRF on the sedan body, 150 free modes (highest 502 Hz): with the
# static correction of the dropped ones within 2 % over 1-200 Hz (the IPI at a strut mount
# converges slowly without it: the mount is a stiff point); with residual modes within 2 % up
# to 0.7 x the highest retained frequency (351 Hz), input point and transfer to the seat
# track, the floor and the steering wheel
check_frf() { # corr range outputs npairs
  "$fr" frf "$src/vehicles/sedan_body.bdf" --input 9001:z --output "$3" --modes 150 \
    $1 --direct --range "$2" --step 10 --out "$tmp/fd" > "$tmp/fd.txt" || fail "frf $1 --direct run"
  awk -v c="$1" -v np="$4" '/^9001z -> 9/ { e = $6; sub("%", "", e); print c, $1 $2 $3, e "%"; if (e + 0 >= 2.0 || e == "") bad = 1; n++ }
       END { exit (n == np && !bad) ? 0 : 1 }' "$tmp/fd.txt" || fail "modal vs direct FRF error: $(cat "$tmp/fd.txt")"
}
check_frf --residual 1:200 9001:z,9101:z 2
check_frf --residual-vector 1:351 9001:z,9101:z,9103:z,9104:z 4
grep -q 'and 16 residual modes' "$tmp/fd.txt" || fail "residual modes count: $(cat "$tmp/fd.txt")"
echo "cli_body: all checks passed"
