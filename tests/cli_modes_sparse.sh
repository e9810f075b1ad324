#!/bin/bash
# flexride modes --solver and --export-mtx on the sedan body: the sparse solver's frequencies
# equal the dense one's to 1e-9; under mpirun on 1 and 2 ranks the same frequencies and shapes
# to 1e-8, rank 0 alone writing (skipped, exit 77, where mpirun is absent); the Matrix Market
# files; a bad --solver refused with exit 2 and nothing written.
# usage: cli_modes_sparse.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
deck=$src/vehicles/sedan_body.bdf
tmp=$bin/cli_modes_sparse_tmp
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }

# the frequency columns of two modes.csv files, elastic modes, within rel
same_freq() { # A B rel
  paste -d, "$1" "$2" | awk -F, -v tol="$3" 'NR > 7 { d = ($2 - $6) / $6; if (d < 0) d = -d;
    if (d > w) w = d } END { printf "%.3g\n", w; exit !(w <= tol) }'
}
# the elastic shapes (mode > 6) of two body.fbm files, within rel of the largest entry
same_shapes() { # A B rel
  paste -d' ' <(sed -n '/^shapes$/,/^end$/p' "$1") <(sed -n '/^shapes$/,/^end$/p' "$2") |
    awk -v tol="$3" 'NF == 16 && $1 > 6 { for (k = 3; k <= 8; k++) { a = $k; b = $(k + 8);
      d = a - b; if (d < 0) d = -d; if (d > w) w = d; if (a < 0) a = -a; if (a > big) big = a } }
      END { printf "%.3g\n", w / big; exit !(w <= tol * big) }'
}

"$fr" modes "$deck" --modes 20 --solver dense --out "$tmp/d" -q || fail "dense run"
"$fr" modes "$deck" --modes 20 --solver sparse --out "$tmp/s" --export-mtx "$tmp/mtx" -q ||
  fail "sparse run"
w=$(same_freq "$tmp/d/modes.csv" "$tmp/s/modes.csv" 1e-9) || fail "sparse vs dense frequencies: $w"
echo "sparse vs dense: frequencies within $w"
[ "$(wc -l < "$tmp/s/modes.csv")" -eq 27 ] || fail "sparse modes.csv rows"
grep -q '^nnode 8$' "$tmp/s/body.fbm" || fail "sparse body.fbm nodes"

# Matrix Market: symmetric, the analysis DOFs of the body (1542), lower triangle 1-based
for m in K M; do
  head -1 "$tmp/mtx/$m.mtx" | grep -qx '%%MatrixMarket matrix coordinate real symmetric' ||
    fail "$m.mtx header"
  grep -v '^%' "$tmp/mtx/$m.mtx" | head -1 | grep -q '^1542 1542 [0-9]*$' || fail "$m.mtx size"
  grep -v '^%' "$tmp/mtx/$m.mtx" | awk 'NR > 1 && !($2 <= $1 && $2 >= 1) { exit 1 }' ||
    fail "$m.mtx not the lower triangle"
done

# bad --solver, or --solver with --method cb: exit 2, nothing written
for bad in "--solver lanczos" "--solver sparse --method cb"; do
  "$fr" modes "$deck" $bad --out "$tmp/bad" 2> "$tmp/err.txt"; rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/bad" ] || fail "modes $bad: exit $rc"
done
grep -q "expected auto, dense or sparse, found 'lanczos'" "$tmp/err.txt" ||
  grep -q -- "--solver" "$tmp/err.txt" || fail "bad --solver message: $(cat "$tmp/err.txt")"

# MPI: 1 and 2 ranks
mpirun=$(command -v mpirun || command -v mpiexec) || { echo "SKIP: no mpirun"; exit 77; }
opts=()
[ "$(id -u)" -eq 0 ] && opts+=(--allow-run-as-root)
opts+=(--oversubscribe)
for np in 1 2; do
  "$mpirun" "${opts[@]}" -n $np "$fr" modes "$deck" --modes 20 --solver sparse \
    --out "$tmp/mpi$np" > "$tmp/mpi$np.txt" 2>&1 || fail "mpirun -n $np: $(tail -3 "$tmp/mpi$np.txt")"
done
[ "$(grep -c '^orthogonality' "$tmp/mpi2.txt")" -eq 1 ] || fail "mpirun -n 2: rank 0 alone prints"
w=$(same_freq "$tmp/mpi1/modes.csv" "$tmp/mpi2/modes.csv" 1e-8) || fail "1 vs 2 ranks frequencies: $w"
echo "1 vs 2 ranks: frequencies within $w"
w=$(same_shapes "$tmp/mpi1/body.fbm" "$tmp/mpi2/body.fbm" 1e-8) || fail "1 vs 2 ranks shapes: $w"
echo "1 vs 2 ranks: shapes within $w of the largest entry"
echo "cli_modes_sparse: ok"
