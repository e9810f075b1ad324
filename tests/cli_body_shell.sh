#!/bin/bash
# Shell decks (CQUAD4, CTRIA3, PSHELL) through flexride modes: NAFEMS FV12 (the free plate,
# 6 rigid modes, then 1.622 2.360 2.922 4.233 4.233 7.416 Hz) on 16 x 16 quads and FV16 (the
# plate clamped along x = 0 by the case control's SPC; 0.421 1.029 2.582 3.306 3.753 6.555 Hz,
# here scaled by 1/10, so ten times those, above the 0.5 Hz under which modes count as rigid)
# on 16 x 16 quads split into CTRIA3, both within 3 % (NAFEMS R0015). Bad input: a warped and a
# degenerate quad, zero thickness, a missing PSHELL and MAT1, ZOFFS and MID4: exit 2, the
# element or field named, nothing written. usage: cli_body_shell.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_body_shell_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a / b - 1; exit !(d <= t && -d <= t) }'; }
freq() { awk -F, -v m="$2" 'NR > 1 && $1 == m { print $2 }' "$1/modes.csv"; }
expect() {
  local rc=$1 re=$2; shift 2
  rm -rf out
  "$fr" "$@" --out out -q > /dev/null 2> err.txt; local got=$?
  [ $got -eq "$rc" ] || fail "$* : exit $got, not $rc: $(cat err.txt)"
  grep -qE -- "$re" err.txt || fail "$* : message '$(cat err.txt)' lacks '$re'"
  [ ! -e out ] || fail "$* : out/ written"
}
# plate N TRI S: the 10 m x 10 m x 0.05 m steel plate, N x N quads (TRI 1: each split in
# two, the diagonals alternating), lengths times S (S 0.1: the frequencies times 10)
plate() {
  awk -v n="$1" -v tri="$2" -v s="$3" 'BEGIN {
    printf "MAT1,1,2.e11,,0.3,8000.\nPSHELL,1,1,%.6f,1,,1\n", 0.05 * s
    for (j = 0; j <= n; j++) for (i = 0; i <= n; i++)
      printf "GRID,%d,,%.6f,%.6f,0.\n", 1 + i + (n + 1) * j, 10 * s * i / n, 10 * s * j / n
    e = 1
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
      g1 = 1 + i + (n + 1) * j; g2 = g1 + 1; g3 = g2 + n + 1; g4 = g1 + n + 1
      if (!tri) printf "CQUAD4,%d,1,%d,%d,%d,%d\n", e++, g1, g2, g3, g4
      else if ((i + j) % 2 == 0) { printf "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", e, g1, g2, g3, e + 1, g1, g3, g4; e += 2 }
      else { printf "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", e, g1, g2, g4, e + 1, g2, g3, g4; e += 2 }
    }
  }'
}

plate 16 0 1 > fv12.bdf
"$fr" modes fv12.bdf --modes 6 --out fv12 > /dev/null 2> fv12_err.txt || fail "fv12 run: $(cat fv12_err.txt)"
[ "$(awk -F, 'NR > 1 && $4 == "rigid body"' fv12/modes.csv | wc -l)" -eq 6 ] || fail "fv12: six rigid modes: $(cat fv12/modes.csv)"
k=7
for ref in 1.622 2.360 2.922 4.233 4.233 7.416; do
  near "$(freq fv12 $k)" "$ref" 0.03 || fail "fv12 mode $k: $(freq fv12 $k) Hz, NAFEMS $ref"
  k=$((k + 1))
done
echo "fv12: $(for k in 7 8 9 10 11 12; do printf '%s ' "$(freq fv12 $k)"; done)Hz"

{
  printf 'SOL 103\nCEND\nSPC = 1\nBEGIN BULK\n'
  plate 16 1 0.1
  printf 'SPC1,1,123456,%d\n' $(seq 1 17 273)
  printf 'ENDDATA\n'
} > fv16.bdf
"$fr" modes fv16.bdf --modes 6 --out fv16 > /dev/null 2> fv16_err.txt || fail "fv16 run: $(cat fv16_err.txt)"
k=1
for ref in 4.21 10.29 25.82 33.06 37.53 65.55; do
  near "$(freq fv16 $k)" "$ref" 0.03 || fail "fv16 mode $k: $(freq fv16 $k) Hz, NAFEMS $ref"
  k=$((k + 1))
done
echo "fv16: $(for k in 1 2 3 4 5 6; do printf '%s ' "$(freq fv16 $k)"; done)Hz"

# bad input: one quad, then each fault
q='MAT1,1,2.e11,,0.3,8000.
PSHELL,1,1,0.05,1,,1
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
GRID,3,,1.,1.,0.
GRID,4,,0.,1.,0.
CQUAD4,9,1,1,2,3,4'
printf '%s\n' "$q" | sed 's/^GRID,3,,1.,1.,0./GRID,3,,1.,1.,0.8/' > warp.bdf
expect 2 "warp.bdf:7: CQUAD4 9: warping coefficient 0.1146 .* above the limit 0.1" modes warp.bdf
printf '%s\n' "$q" | sed 's/^GRID,3,,1.,1.,0./GRID,3,,0.3,0.3,0./' > concave.bdf
expect 2 "concave.bdf:7: CQUAD4 9: interior angle at G3 is 223.6 deg" modes concave.bdf
printf '%s\n' "$q" | sed 's/^GRID,3,,1.,1.,0./GRID,3,,1.,0.,0./' > coincide.bdf
expect 2 "coincide.bdf:7: CQUAD4 9: grids G2 and G3 coincide" modes coincide.bdf
printf '%s\n' "$q" | sed 's/^PSHELL,1,1,0.05/PSHELL,1,1,0./' > zero.bdf
expect 2 "zero.bdf:2:12: PSHELL field 4 \(T\): expected a thickness > 0" modes zero.bdf
printf '%s\n' "$q" | sed 's/^PSHELL,1,1,0.05/PSHELL,2,1,0.05/' > nopshell.bdf
expect 2 "nopshell.bdf:7:10: CQUAD4 9 field 3 \(PID\): expected a PSHELL, found PSHELL 1 not defined" modes nopshell.bdf
printf '%s\n' "$q" | sed 's/^MAT1,1,/MAT1,5,/' > nomat.bdf
expect 2 "nomat.bdf:2:10: PSHELL 1 field 3 \(MID1\): expected a MAT1, found MAT1 1 not defined" modes nomat.bdf
printf '%s\n' "$q" | sed 's/^CQUAD4,9,1,1,2,3,4/CQUAD4,9,1,1,2,3,4,,0.01/' > zoffs.bdf
expect 2 "zoffs.bdf:7:21: CQUAD4 field 9 \(ZOFFS\): expected 0 or blank \(offset shells unsupported\), found '0.01'" modes zoffs.bdf
printf '%s\n' "$q" | sed 's/^PSHELL,1,1,0.05,1,,1/PSHELL,1,1,0.05,1,,1,,,+P\n+P,,,1/' > mid4.bdf
expect 2 "mid4.bdf:3:6: PSHELL field 4 \(MID4\): expected blank \(membrane-bending coupling unsupported\)" modes mid4.bdf
echo "cli_body_shell: ok"
