#!/bin/bash
# Decks as NASTRAN users write them, through flexride modes: executive and case control
# (SOL 103, CEND, SUBCASE, titles, output requests, METHOD, SPC), PARAMs, scalar springs.
# Analytic checks: a CELAS1/CELAS2 two-mass chain, WTMASS scaling the frequencies by
# 1/sqrt(WTMASS), the case control's SPC giving the cantilever and --free the free-free beam
# (Euler-Bernoulli roots), MSC Nastran's eigenvalue of the reference deck without options.
# Bad input: exit 2, file:line:col, nothing written. usage: cli_body_deck.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_body_deck_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
# near A B TOL: |A/B - 1| <= TOL
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a / b - 1; exit !(d <= t && -d <= t) }'; }
# freq DIR MODE: frequency of a mode from modes.csv
freq() { awk -F, -v m="$2" 'NR > 1 && $1 == m { print $2 }' "$1/modes.csv"; }
expect() {
  local rc=$1 re=$2; shift 2
  rm -rf out
  "$fr" "$@" --out out -q > /dev/null 2> err.txt; local got=$?
  [ $got -eq "$rc" ] || fail "$* : exit $got, not $rc: $(cat err.txt)"
  grep -qE -- "$re" err.txt || fail "$* : message '$(cat err.txt)' lacks '$re'"
  [ ! -e out ] || fail "$* : out/ written"
}

# Two unit masses on x: ground -k- 2 -k- 1 (CELAS1 through PELAS to ground, CELAS2 between
# the DOFs): K = k [1 -1; -1 2], f = sqrt(k (3 -+ sqrt 5) / 2) / (2 pi); the other DOFs are
# held by the case control's SPC set (inside a SUBCASE, beside titles and output requests).
cat > chain.bdf <<'DECK'
ID chain,modes
ASSIGN OUTPUT2='chain.op2',UNIT=12,
       FORM=UNFORMATTED
SOL 103
TIME 10
CEND
TITLE = two masses on springs
ECHO = NONE
SET 5 = 1,2,
        3
SUBCASE 1
  LABEL = modes
  METHOD = 4
  SPC = 3
  DISP(PLOT) = ALL
  SPCF = ALL
  ELFORCE = 5
OUTPUT(XYPLOT)
XYPRINT DISP / 1(T1), 2(T1)
BEGIN BULK
PARAM,PRTMAXIM,YES
PARAM,POST,-1
PARAM,PRTMAXIM,YES
PARAM,GRDPNT,0
PARAM,K6ROT,100.
EIGRL,4,,,2
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
CONM2,11,1,,1.
CONM2,12,2,,1.
CELAS2,21,1000.,1,1,2,1
CELAS1,22,7,2,1
PELAS,7,1000.
SPC1,3,23456,1,2
ENDDATA
DECK
"$fr" modes chain.bdf --out chain > /dev/null 2> chain_err.txt || fail "chain run: $(cat chain_err.txt)"
f1=$(awk 'BEGIN { printf "%.12g", sqrt(1000 * (3 - sqrt(5)) / 2) / (8 * atan2(1, 1)) }')
f2=$(awk 'BEGIN { printf "%.12g", sqrt(1000 * (3 + sqrt(5)) / 2) / (8 * atan2(1, 1)) }')
[ "$(awk 'END { print NR }' chain/modes.csv)" -eq 3 ] || fail "chain: 2 modes (EIGRL ND of METHOD 4): $(cat chain/modes.csv)"
near "$(freq chain 1)" "$f1" 1e-9 && near "$(freq chain 2)" "$f2" 1e-9 ||
  fail "chain: $(freq chain 1) $(freq chain 2) Hz, analytic $f1 $f2"
# one warning for the output-only PARAMs (PRTMAXIM twice), one for the output requests
[ "$(grep -c "PARAMs that only steer NASTRAN's output, ignored: PRTMAXIM, POST$" chain_err.txt)" -eq 1 ] &&
  [ "$(grep -c 'PARAMs' chain_err.txt)" -eq 1 ] || fail "chain: PARAM warning once: $(cat chain_err.txt)"
grep -q "ignored (flexride writes its own outputs): DISPLACEMENT, SPCFORCES, ELFORCE, OUTPUT(XYPLOT)$" chain_err.txt ||
  fail "chain: output requests warning: $(cat chain_err.txt)"
[ "$(wc -l < chain_err.txt)" -eq 2 ] || fail "chain: two warnings: $(cat chain_err.txt)"
echo "chain: $(freq chain 1) $(freq chain 2) Hz (analytic $f1 $f2)"

# WTMASS 0.25: every mass times 0.25, the frequencies times 2
sed 's/^PARAM,POST,-1/PARAM,WTMASS,0.25/' chain.bdf > wt.bdf
"$fr" modes wt.bdf -q --out wt 2> /dev/null || fail "wtmass run"
near "$(freq wt 1)" "$(awk -v f="$f1" 'BEGIN { printf "%.12g", 2 * f }')" 1e-9 &&
  near "$(freq wt 2)" "$(awk -v f="$f2" 'BEGIN { printf "%.12g", 2 * f }')" 1e-9 || fail "wtmass: $(freq wt 1) $(freq wt 2)"

# CONM1 with the same unit translational mass: the same two frequencies
sed 's/^CONM2,12,2,,1\./CONM1,12,2,,1.,,1.,,,+\n+,1./' chain.bdf > conm1.bdf
"$fr" modes conm1.bdf -q --out conm1 2> /dev/null || fail "conm1 run"
near "$(freq conm1 1)" "$f1" 1e-9 && near "$(freq conm1 2)" "$f2" 1e-9 || fail "conm1: $(freq conm1 1) $(freq conm1 2)"

# A steel rod cantilever (20 CBAR, consistent mass) selected by SPC = 1: the cantilever roots
# 1.8751^2, 4.6941^2; --free: the free-free roots 4.7300^2, 7.8532^2 after six rigid modes.
{
  printf 'SOL 103\nCEND\nSPC = 1\nMETHOD = 1\nBEGIN BULK\nPARAM,COUPMASS,1\nEIGRL,1,,,4\n'
  for i in $(seq 0 20); do printf 'GRID,%d,,%.4f,0.,0.\n' $((i + 1)) "$(awk -v i=$i 'BEGIN { printf "%.12g", i / 20 }')"; done
  for i in $(seq 1 20); do printf 'CBAR,%d,1,%d,%d,0.,1.,0.\n' $i $i $((i + 1)); done
  printf 'PBAR,1,1,1.e-4,1.e-9,1.e-9,2.e-9\nMAT1,1,2.1e11,,0.3,7850.\nSPC1,1,123456,1\nENDDATA\n'
} > rod.bdf
c=$(awk 'BEGIN { printf "%.12g", sqrt(2.1e11 * 1e-9 / (7850 * 1e-4)) / (8 * atan2(1, 1)) }')
"$fr" modes rod.bdf -q --out rod 2> /dev/null || fail "rod run"
grep -q '^constrained: SPC set 1 of the case control' <("$fr" modes rod.bdf --out rod 2> /dev/null) || fail "rod: constrained line"
near "$(freq rod 1)" "$(awk -v c="$c" 'BEGIN { printf "%.12g", c * 1.87510407^2 }')" 1e-4 &&
  near "$(freq rod 3)" "$(awk -v c="$c" 'BEGIN { printf "%.12g", c * 4.69409113^2 }')" 1e-4 || fail "rod cantilever: $(freq rod 1) $(freq rod 3)"
"$fr" modes rod.bdf --free -q --out rodf 2> /dev/null || fail "rod --free run"
[ "$(awk -F, 'NR > 1 && $4 == "rigid body"' rodf/modes.csv | wc -l)" -eq 6 ] || fail "rod --free: six rigid modes"
near "$(freq rodf 7)" "$(awk -v c="$c" 'BEGIN { printf "%.12g", c * 4.73004074^2 }')" 1e-4 &&
  near "$(freq rodf 9)" "$(awk -v c="$c" 'BEGIN { printf "%.12g", c * 7.85320462^2 }')" 1e-4 || fail "rod free: $(freq rodf 7) $(freq rodf 9)"
echo "rod: cantilever $(freq rod 1) $(freq rod 3) Hz, free-free $(freq rodf 7) $(freq rodf 9) Hz"

# MSC Nastran's reference deck with no option: its case control's SPC = 1 and METHOD = 1
# (EIGRL ND 10): the cantilever's first eigenvalue 8.232776E+06 rad^2/s^2
"$fr" modes "$src/tests/nastran_beam_modes/beam_modes.dat" -q --out nb 2> /dev/null || fail "reference deck run"
[ "$(awk 'END { print NR }' nb/modes.csv)" -eq 11 ] || fail "reference deck: 10 modes"
near "$(freq nb 1)" "$(awk 'BEGIN { printf "%.12g", sqrt(8.232776e6) / (8 * atan2(1, 1)) }')" 1e-6 || fail "reference deck: $(freq nb 1)"

# bad input: exit 2, file:line:col, nothing written
sed 's/^PARAM,POST,-1/PARAM,WTMASS,-1./' chain.bdf > b1.bdf
expect 2 "b1.bdf:22:14: PARAM field 3 \(V1\): expected a factor > 0, found '-1.'" modes b1.bdf
sed 's/^PARAM,POST,-1/PARAM,COUPMASS,X/' chain.bdf > b2.bdf
expect 2 "b2.bdf:22:16: PARAM field 3 \(V1\): expected an integer, found 'X'" modes b2.bdf
sed 's/^PARAM,POST,-1/PARAM,AUTOSPC/' chain.bdf > b3.bdf
expect 2 "b3.bdf:22:.*PARAM field 3 \(V1\): expected YES or NO, found 'blank'" modes b3.bdf
sed 's/^PARAM,POST,-1/PARAM,LGDISP,1/' chain.bdf > b4.bdf
expect 2 "b4.bdf:22:7: PARAM field 2 \(N\): expected a PARAM that changes K or M .*found 'LGDISP'" modes b4.bdf
sed 's/^  SPCF = ALL/  MPC = 2/' chain.bdf > b5.bdf
expect 2 "b5.bdf:16:3: case control: expected a statement flexride reads .*found 'MPC' \(MPC equations unsupported\)" modes b5.bdf
sed 's/^  SPCF = ALL/  K2GG = KAAX/' chain.bdf > b6.bdf
expect 2 "b6.bdf:16:3: case control: .*found 'K2GG'" modes b6.bdf
sed 's/^TIME 10/COMPILE SEMODES/' chain.bdf > b7.bdf
expect 2 "b7.bdf:5:1: executive control: expected a statement without effect on the model .*found 'COMPILE'" modes b7.bdf
sed 's/^SOL 103/SOL 400/' chain.bdf > b8.bdf
expect 2 "b8.bdf:4:5: SOL: expected 103 or SEMODES .*found '400'" modes b8.bdf
sed 's/^  SPC = 3/  SPC = 9/' chain.bdf > b9.bdf
expect 2 "b9.bdf:14: case control SPC = 9: expected an SPC or SPC1 set 9 in the bulk data, found none" modes b9.bdf
sed 's/^  METHOD = 4/  METHOD = x/' chain.bdf > b10.bdf
expect 2 "b10.bdf:13:12: case control METHOD: expected a set id > 0, found 'x'" modes b10.bdf
sed 's/^PELAS,7,1000./PCOMP,7,1,0.001/' chain.bdf > b11.bdf
expect 2 "b11.bdf:33:1: unsupported bulk data card 'PCOMP'" modes b11.bdf
printf 'SUBCASE 2\n  SPC = 3\n  METHOD = 5\nOUTPUT(XYPLOT)\n' > sub.txt
sed -e '/^OUTPUT(XYPLOT)/{r sub.txt' -e 'd}' chain.bdf > b12.bdf
expect 2 "b12.bdf:18:1: SUBCASE 2: expected the SPC and METHOD of the first SUBCASE \(SPC 3, METHOD 4; one set of modes is solved\), found SPC 3, METHOD 5" modes b12.bdf
expect 2 "modes: --free and --constrained exclude each other" modes chain.bdf --free --constrained
echo "cli_body_deck: ok"
