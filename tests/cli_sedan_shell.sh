#!/bin/bash
# The bundled shell body (tools/scripts/gen_sedan_shell.py): the coarse deck regenerates byte for byte
# from its generator (vehicles/sedan_shell_coarse.bdf is what the generator writes, and the
# generator's own checks pass: connectivity, no unjoined seams, element quality, mass
# properties); flexride reads it with the sedan's mass and centre of mass; its first torsion
# and first vertical bending modes lie in 25-45 Hz and flexride names them so
# (tests/sedan_shell_check.py).
# usage: cli_sedan_shell.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_sedan_shell_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
python3 "$src/tools/scripts/gen_sedan_shell.py" --coarse --check -o sedan_shell_coarse.bdf 2> gen.txt ||
  fail "generator: $(cat gen.txt)"
cat gen.txt
cmp -s sedan_shell_coarse.bdf "$src/vehicles/sedan_shell_coarse.bdf" ||
  fail "vehicles/sedan_shell_coarse.bdf differs from its generator's output (regenerate it)"
grep -q "0 on another element" gen.txt || fail "generator: an unjoined seam"
# the sparse eigensolver where the build has it (seconds), else the dense one (a minute)
solver=()
"$fr" modes --help 2>&1 | grep -q -- "--solver" && solver=(--solver sparse)
"$fr" modes sedan_shell_coarse.bdf --modes 40 "${solver[@]}" --out out > modes.txt 2>&1 ||
  fail "flexride modes: $(cat modes.txt)"
grep -q "mass 1442.1 kg, centre of mass (-1.3710, 0.00[0-9]*, 0.5100) m" modes.txt ||
  fail "mass properties: $(head -3 modes.txt)"
python3 "$src/tests/sedan_shell_check.py" out --mass 1442.1 --cg=-1.371,0,0.51 --band 25,45 --names ||
  fail "modes out of range"
echo "cli_sedan_shell: ok"
