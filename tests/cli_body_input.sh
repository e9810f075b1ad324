#!/bin/bash
# Bad input to flexride modes and flexride frf refused before any work: exit 2, the message
# naming the file and field or the option, nothing written. A tiny free frame (24 DOF) keeps it
# fast. usage: cli_body_input.sh SOURCE_DIR BINARY_DIR
set -u
bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_body_input_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
cat > frame.bdf <<'DECK'
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
GRID,3,,1.,1.,0.
GRID,4,,0.,1.,0.5
CBAR,1,1,1,2,0.,0.,1.
CBAR,2,1,2,3,0.,0.,1.
CBAR,3,1,3,4,0.,0.,1.
PBAR,1,1,1.e-3,1.e-6,2.e-6,1.e-6
MAT1,1,2.1e11,,0.3,7850.
CONM2,11,1,,1.,,,,,+
+,0.1,,0.1,,,0.1
DECK
# expect RC REGEX CMD...: exit code RC, stderr matching REGEX, no folder out/
expect() {
  local rc=$1 re=$2; shift 2
  rm -rf out
  "$fr" "$@" --out out -q > /dev/null 2> err.txt; local got=$?
  [ $got -eq "$rc" ] || fail "$* : exit $got, not $rc: $(cat err.txt)"
  grep -qE -- "$re" err.txt || fail "$* : message '$(cat err.txt)' lacks '$re'"
  [ ! -e out ] || fail "$* : out/ written"
}
"$fr" modes frame.bdf --modes 4 --write-punch -q --out p || fail "frame modes run"

# a card field out of its physical range, at its file:line:col
sed 's/^MAT1,1,2.1e11,,/MAT1,1,-2.1e11,8.e10,/' frame.bdf > negE.bdf
expect 2 "negE.bdf:9:8: MAT1 field 3 \(E\): expected a Young's modulus > 0, found '-2.1e11'" modes negE.bdf --modes 4
# RBE3: a weight <= 0 at its field, an undefined independent grid at the card
{ cat frame.bdf; echo 'GRID,5,,0.5,0.5,0.'; echo 'RBE3,7,,5,123456,0.,123,1,2,+'; echo '+,3,4'; } > rbe3w.bdf
expect 2 "rbe3w.bdf:13:18: RBE3 field 6 \(WT\): expected a weight > 0, found '0.'" modes rbe3w.bdf --modes 4
sed 's/^RBE3,7,,5,123456,0\.,/RBE3,7,,5,123456,1.,/; s/^+,3,4/+,3,9/' rbe3w.bdf > rbe3g.bdf
expect 2 "rbe3g.bdf:14:5: RBE3 7 field 3 \(G\): expected a defined GRID, found 9" modes rbe3g.bdf --modes 4
sed 's/^+,0.1,,0.1,,,0.1/+,0.1,,0.1,,,0.3/' frame.bdf > conm2.bdf
expect 2 "conm2.bdf:11:3: CONM2 fields I11..I33: expected principal moments of inertia that satisfy the triangle inequality" modes conm2.bdf --modes 4

# options checked against the deck before the solve, the option named
expect 2 "modes: --nodes: expected grids of frame.bdf, found node 777777 \(not a grid\)" modes frame.bdf --modes 4 --nodes 1,2,777777
expect 2 "modes: --nodes: expected distinct node ids, found 2 twice" modes frame.bdf --modes 4 --nodes 2,1,2
expect 2 "modes: --interface: expected grids of frame.bdf, found node 77" modes frame.bdf --method cb --modes 4 --interface 1,77
expect 2 "modes: --modes \(default 20\): expected at most 9 modes \(frame.bdf has 24 DOF, 15 with mass, 6 rigid-body modes\), found 20" modes frame.bdf
# Craig-Bampton: 6 DOFs with mass off the interface, but the reduced model of the 12 interface
# DOFs and N fixed-interface modes has at most the 15 DOFs with mass (N = 6 passed this check and
# failed in the solve: "only 17 modes with mass (asked for 18)", exit 1)
expect 2 "modes: --modes: expected at most 3 modes \(frame.bdf has 24 DOF, 15 with mass, 6 off the interface; the reduced model holds the 12 interface DOFs, 0 rigid-body modes\), found 4" modes frame.bdf --method cb --interface 1,2 --modes 4
"$fr" modes frame.bdf --method cb --interface 1,2 --modes 3 -q --out cb3 || fail "cb with 3 fixed-interface modes"
# 15 DOF with mass: --modes 12 gave three modes at 0.5-0.7 GHz with max |Phi'M Phi - I| = 1, exit 0
expect 2 "modes: --modes: expected at most 9 modes" modes frame.bdf --modes 10
expect 2 "modes: --residual-vector needs --interface or --vehicle \(the strut mounts: frame.bdf has no nodes 9001-9004\)" modes frame.bdf --modes 4 --residual-vector
expect 2 "--scale: stiffness scaling: no \\\$GROUP named 'NOPE' in frame.bdf" modes frame.bdf --modes 4 --scale NOPE=2
expect 2 "frf: --preset needs --vehicle \(the strut mounts: frame.bdf has 0 of the nodes 9001-9004\)" frf frame.bdf --modes 4 --preset ipi
expect 2 "frf: --output: expected grids of frame.bdf, found node 777" frf frame.bdf --modes 4 --input 1:z --output 3:z,777:x
expect 2 "frf: --input: expected grids of frame.bdf, found node 5" frf frame.bdf --modes 4 --input 5:z --output 3:z
expect 2 "frf: --modes \(default 40\): expected at most 9 modes" frf frame.bdf --input 1:z --output 3:z
expect 2 "frf: --method cb needs --vehicle \(the strut mounts: frame.bdf has 0 of the nodes 9001-9004\)" frf frame.bdf --modes 4 --input 1:z --output 3:z --method cb
expect 2 "frf: --range, --step: expected at most 100000 frequencies" frf frame.bdf --modes 4 --input 1:z --output 3:z --range 1:1000 --step 0.001

# files that cannot be read are bad input (exit 2), named
expect 2 "nope.bdf: cannot open: No such file or directory" modes nope.bdf
expect 2 "p: cannot read: Is a directory" modes p
echo "INCLUDE 'gone.blk'" > inc.bdf
expect 2 "inc.bdf:1:1: INCLUDE: gone.blk: cannot open: No such file" frf inc.bdf --input 1:z --output 3:z
expect 2 "nope.pch: cannot open" modes frame.bdf --punch nope.pch
# an output folder that cannot be made: refused before the solve
touch afile
rm -rf out; "$fr" modes frame.bdf --modes 4 -q --out afile/sub 2> err.txt; rc=$?
[ $rc -eq 2 ] && grep -q "afile/sub: output folder: afile: cannot create folder: a file is in the way" err.txt || fail "modes --out afile/sub: $rc $(cat err.txt)"
"$fr" frf frame.bdf --modes 4 --input 1:z --output 3:z -q --out afile 2> err.txt; rc=$?
[ $rc -eq 2 ] && grep -q "afile: output folder: afile: cannot create folder: a file is in the way" err.txt || fail "frf --out afile: $rc $(cat err.txt)"

# outputs all or nothing: a rerun removes the command's own files it does not write again
# (modes.pch without --write-punch; frf.png when the plot cannot be made) and no other file
rm -rf st; mkdir st; touch st/mine.txt
"$fr" modes frame.bdf --modes 4 --write-punch -q --out st && [ -f st/modes.pch ] || fail "modes --write-punch"
"$fr" modes frame.bdf --modes 4 -q --out st || fail "modes rerun"
[ ! -e st/modes.pch ] && [ -f st/modes.csv ] && [ -f st/body.fbm ] && [ ! -e st/modes.vtk ] && [ -f st/mine.txt ] || fail "modes rerun: $(ls -A st)"
"$fr" frf frame.bdf --modes 4 --input 1:z --output 3:z -q --out st && touch st/frf.png || fail "frf"
PATH=/nonexistent "$fr" frf frame.bdf --modes 4 --input 1:z --output 3:z -q --out st 2> err.txt || fail "frf without gnuplot: $(cat err.txt)"
[ ! -e st/frf.png ] && [ -f st/frf.csv ] || fail "frf rerun without a plot: $(ls -A st)"
# the warning names the plot where it would have been, not the staging folder
grep -q "warning: frf: no plot: st/frf.png: plot skipped: gnuplot could not be run" err.txt && ! grep -q "flexride.tmp" err.txt || fail "frf plot warning: $(cat err.txt)"
[ "$(LC_ALL=C ls -A st | tr '\n' ' ')" = "body.fbm frf.csv mine.txt modes.csv " ] || fail "st/: $(ls -A st)"
# a file that cannot be renamed into place (a folder of its name in the way): exit 1, none of
# the new files stay, no staging folder left
rm -rf pub; mkdir -p pub/modes.csv
"$fr" modes frame.bdf --modes 4 -q --out pub 2> err.txt; rc=$?
[ $rc -eq 1 ] && grep -q "pub/modes.csv: cannot rename into place" err.txt || fail "modes publish blocked: $rc $(cat err.txt)"
[ "$(ls -A pub)" = "modes.csv" ] || fail "modes publish blocked: pub/ holds $(ls -A pub)"
rm -rf pub; mkdir -p pub/frf.csv
"$fr" frf frame.bdf --modes 4 --input 1:z --output 3:z -q --out pub 2> err.txt; rc=$?
[ $rc -eq 1 ] && grep -q "pub/frf.csv: cannot rename into place" err.txt || fail "frf publish blocked: $rc $(cat err.txt)"
[ "$(ls -A pub)" = "frf.csv" ] || fail "frf publish blocked: pub/ holds $(ls -A pub)"

# punched modes: a negative eigenvalue, a seventh rigid mode, an absurd shape value, shapes that
# are not the deck's modes
l7=$(grep -n 'MODE =     7' p/modes.pch | cut -d: -f1)
lam=$(sed -n "${l7}p" p/modes.pch | awk '{print $3}')
sed "${l7}s/ $lam/-$lam/" p/modes.pch > neg.pch
expect 2 "neg.pch:$l7:15: mode 7: expected an eigenvalue >= -9.87 \(a rigid-body mode's round-off" modes frame.bdf --punch neg.pch
sed "${l7}s/ $lam/ 1.0000000000E+00/" p/modes.pch > seven.pch
expect 2 "seven.pch: expected 6 rigid-body modes \(below 0.5 Hz\) for the free-free body, found 7" modes frame.bdf --punch seven.pch
g=$((l7 + 1)); t1=$(sed -n "${g}p" p/modes.pch | awk '{print $3}')
sed "${g}s/$t1/ 9.99E+99        /" p/modes.pch > big.pch
expect 2 "big.pch:$g:21: grid 1: expected a shape value \(T1\) within \+-1e\+12, found '9.99E\+99'" modes frame.bdf --punch big.pch
sed "${g}s/$t1/-5.0000000000E-01/" p/modes.pch > orth.pch
expect 2 "orth.pch: expected the modes of frame.bdf \(orthogonality residuals at most 1e-03\), found max \|Phi'M Phi - I\| = [0-9.e+-]+, max \|Phi'K Phi - W\^2\|/max W\^2 = " modes frame.bdf --punch orth.pch
expect 2 "modes: --nodes: expected grids of frame.bdf, found node 9" modes frame.bdf --punch p/modes.pch --nodes 1,9
"$fr" modes frame.bdf --punch p/modes.pch -q --out pi || fail "the punch as written reads back"
# bad input found after the folder was made (punched modes with a seventh rigid mode): the
# folders made are removed again
"$fr" modes frame.bdf --punch seven.pch -q --out new/a/b 2> /dev/null; rc=$?
[ $rc -eq 2 ] && [ ! -e new ] || fail "modes bad punch into new/a/b: exit $rc, new/ left"
# coordinate systems: the frame in a CORD2R (GRID CP and CD, CONM2 CID; turned 90 deg about z,
# moved to (1, 2, 3)) has the basic frame's frequencies and mass, and basic-frame shapes
cat > cord.bdf <<'DECK'
CORD2R,5,,1.,2.,3.,1.,2.,4.,+
+,1.,3.,3.
GRID,1,5,-2.,1.,-3.,5
GRID,2,5,-2.,0.,-3.,5
GRID,3,5,-1.,0.,-3.,5
GRID,4,5,-1.,1.,-2.5,5
CBAR,1,1,1,2,0.,0.,1.
CBAR,2,1,2,3,0.,0.,1.
CBAR,3,1,3,4,0.,0.,1.
PBAR,1,1,1.e-3,1.e-6,2.e-6,1.e-6
MAT1,1,2.1e11,,0.3,7850.
CONM2,11,1,5,1.,,,,,+
+,0.1,,0.1,,,0.1
DECK
"$fr" modes cord.bdf --modes 4 -q --out pc || fail "cord modes run"
paste -d, p/modes.csv pc/modes.csv | awk -F, 'NR > 1 { d = $2 - $6; if (d < 0) d = -d;
  if (d > 1e-10 * $2 + 1e-9) { print "mode " $1 ": " $2 " vs " $6; bad = 1 } } END { exit bad }' ||
  fail "cord.bdf frequencies differ from frame.bdf's"
for key in mass cg inertia; do
  paste -d' ' <(grep "^$key " p/body.fbm) <(grep "^$key " pc/body.fbm) | awk '{ n = (NF - 2) / 2;
    for (i = 2; i <= n + 1; i++) { d = $i - $(i + n + 1); if (d < 0) d = -d; if (d > 1e-9) bad = 1 } }
    END { exit bad }' || fail "cord.bdf $key differs: $(grep "^$key " p/body.fbm pc/body.fbm)"
done
# the shapes at the grids, basic frame, to their sign
paste -d' ' <(sed -n '/^shapes/,$p' p/body.fbm) <(sed -n '/^shapes/,$p' pc/body.fbm) |
  awk '$1 != "shapes" && $1 > 6 { n = NF / 2; for (i = 1; i <= n; i++) { a = $i; b = $(i + n);
    if (a < 0) a = -a; if (b < 0) b = -b; d = a - b; if (d < 0) d = -d; if (d > 1e-6 * (a + 1e-3)) bad = 1 } }
    END { exit bad }' || fail "cord.bdf shapes differ from frame.bdf's"
# the punch is in the grids' CD frames, as NASTRAN punches: x' = basic y, y' = -basic x; read
# back, the shapes are the basic ones again
"$fr" modes cord.bdf --modes 4 --write-punch -q --out pcp || fail "cord punch run"
l7=$(grep -n 'MODE =     7' p/modes.pch | cut -d: -f1)
b1=$(sed -n "$((l7 + 1))p" p/modes.pch | awk '{print $3, $4}')
c1=$(sed -n "$((l7 + 1))p" pcp/modes.pch | awk '{print $3, $4}')
echo "$b1 $c1" | awk '{ d1 = $3 - $2; d2 = $4 + $1; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2;
  exit !(d1 < 1e-9 && d2 < 1e-9 && ($1 > 1e-6 || $1 < -1e-6)) }' ||
  fail "cord.bdf punch not in the CD frame: basic T1 T2 $b1, punched $c1"
"$fr" modes cord.bdf --punch pcp/modes.pch -q --out pcr || fail "cord punch read back"
paste -d' ' <(sed -n '/^shapes/,$p' pc/body.fbm) <(sed -n '/^shapes/,$p' pcr/body.fbm) |
  awk '$1 != "shapes" && $1 > 6 { n = NF / 2; for (i = 3; i <= n; i++) { d = $i - $(i + n);
    if (d < 0) d = -d; if (d > 1e-8) bad = 1 } } END { exit bad }' ||
  fail "cord.bdf punch read back: shapes differ"
# bad systems: exit 2 at the card, nothing written
{ echo "CORD2R,5,5,0.,0.,0.,0.,0.,1.,+"; echo "+,1.,0.,0."; cat frame.bdf; } > self.bdf
expect 2 "self.bdf:1:10: CORD2R field 3 \(RID\): expected a system other than the card's own CID, found '5'" modes self.bdf --modes 4
{ cat frame.bdf; echo "CORD2R,5,6,0.,0.,0.,0.,0.,1.,+"; echo "+,1.,0.,0.";
  echo "CORD2C,6,5,0.,0.,0.,0.,0.,1.,+"; echo "+,1.,0.,0."; } > cycle.bdf
expect 2 "cycle.bdf:12:10: CORD2R 5 RID: expected references that end in the basic system, found a cycle 5 -> 6 -> 5" modes cycle.bdf --modes 4
sed 's/^GRID,3,,1.,1.,0./GRID,3,,1.,1.,0.,9/' frame.bdf > nocd.bdf
expect 2 "nocd.bdf:3:18: GRID 3 field 7 \(CD\): expected a defined coordinate system, found 9" modes nocd.bdf --modes 4
{ cat frame.bdf; echo "CORD2R,5,,0.,0.,0.,0.,0.,1.,+"; echo "+,0.,0.,2."; } > line.bdf
expect 2 "line.bdf:12:1: CORD2R 5: expected A, B, C not on one line \(origin, z axis, xz plane\), found collinear points" modes line.bdf --modes 4
{ cat frame.bdf; echo "GRID,5,,1.,0.,0."; echo "CORD1R,7,1,2,5"; } > same.bdf
expect 2 "same.bdf:13:1: CORD1R 7: expected G1, G2, G3 not on one line \(distinct grids\), found coincident points" modes same.bdf --modes 4
echo "cli_body_input: all checks passed"
