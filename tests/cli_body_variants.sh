#!/bin/bash
# Body variants of the flexible sedan (body.scale_E, body.scale_section): the variant's modes
# against flexride modes --scale and against the deck edited by hand; stiffer strut towers
# raise the modes; the modes cache (a second load reads them, bit for bit the same run, and
# faster; a truncated or foreign cache file is ignored and rewritten; two processes writing it
# at once); bad input (exit 2, the key's file:line:col, nothing written).
# usage: cli_body_variants.sh SOURCE_DIR BINARY_DIR
set -u
src=$1
fr=$2/tools/flexride
tmp=$2/cli_body_variants_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
export FLEXRIDE_CACHE=$tmp/cache OPENBLAS_NUM_THREADS=1
scn=scenarios/rigid_vs_flex_40kph.yaml
bdf=vehicles/sedan_body.bdf
short=(--set body.modes=8 --set duration=0.3 --set x_start=2 --set output.plots=false -q)
E4=(--set body.scale_E.STRUT_FL=4 --set body.scale_E.STRUT_FR=4 --set body.scale_E.STRUT_RL=4
  --set body.scale_E.STRUT_RR=4)
now() { date +%s.%N; }
# run OUT ARGS...: a short flexible run into $tmp/OUT
run() {
  local out=$1; shift
  "$fr" run "$scn" "${short[@]}" "$@" --out "$tmp/$out" 2> "$tmp/$out.err" ||
    fail "run $out: $(cat "$tmp/$out.err")"
}
cached() { grep -A2 '"variant"' "$tmp/$1/summary.json" | grep -o '"modes_from_cache": [a-z]*' | cut -d' ' -f2; }
variant() { grep -A1 '"variant"' "$tmp/$1/summary.json" | grep -o '"checksum": "[0-9a-f]*"' | cut -d'"' -f4; }
# same A B: the two runs' files bit for bit, summary.json but for modes_from_cache
same() {
  local f
  for f in channels.csv modes.csv spectra.csv; do
    cmp -s "$tmp/$1/$f" "$tmp/$2/$f" || fail "$1/$f differs from $2/$f"
  done
  diff <(grep -v modes_from_cache "$tmp/$1/summary.json") \
    <(grep -v modes_from_cache "$tmp/$2/summary.json") > /dev/null || fail "$1/summary.json differs from $2"
}
# normal-mode frequencies of a run's modes.csv / of flexride modes' modes.csv, one a line
run_freqs() { awk -F, 'NR > 1 && $3 == 0 {print $2}' "$tmp/$1/modes.csv"; }
modes_freqs() { awk -F, 'NR > 1 && $4 != "rigid body" {print $2}' "$tmp/$1/modes.csv"; }
# close A B: equal to 1e-9 relative, line by line
close() {
  paste -d' ' "$1" "$2" | awk '{d = $1 - $2; if (d < 0) d = -d; if (NF != 2 || d > 1e-9 * $2) bad = 1}
    END {exit bad || NR != 8}' || fail "frequencies $1 and $2 differ: $(paste "$1" "$2")"
}

# 1. E of the four strut towers times 4: a miss solves, the second load (the flow mapping, in
# another key order) reads the cache: the same variant, the same run, faster
t0=$(now); run e4 "${E4[@]}"; t1=$(now)
run e4_again --set 'body.scale_E={STRUT_RR: 4, STRUT_RL: 4, STRUT_FR: 4, STRUT_FL: 4}'; t2=$(now)
[ "$(cached e4)" = false ] || fail "first load from the cache"
[ "$(cached e4_again)" = true ] || fail "second load not from the cache"
[ "$(variant e4)" = "$(variant e4_again)" ] || fail "variant checksums differ"
same e4 e4_again
[ "$(ls -A "$FLEXRIDE_CACHE")" = "$(variant e4).fbm" ] || fail "cache folder: $(ls -A "$FLEXRIDE_CACHE")"
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN {printf "solved load %.2f s, cached load %.2f s\n", b - a, c - b
  exit !(c - b < b - a)}' || fail "the cached run is not faster"
# the same variant under another BLAS kernel: another key (its bits would differ), solved again
OPENBLAS_CORETYPE=Prescott run e4_kernel "${E4[@]}"
[ "$(cached e4_kernel)" = false ] || fail "another BLAS kernel read the cache"
[ "$(variant e4_kernel)" != "$(variant e4)" ] || fail "the BLAS kernel is not in the variant key"
rm -f "$FLEXRIDE_CACHE/$(variant e4_kernel).fbm"

# 2. the variant's modes are flexride modes --scale's; stiffer towers: no mode lower, one up > 0.5 %
"$fr" modes "$bdf" --modes 8 -q --out "$tmp/m0" || fail "flexride modes"
"$fr" modes "$bdf" --modes 8 -q --scale STRUT_FL=4 --scale STRUT_FR=4 --scale STRUT_RL=4 \
  --scale STRUT_RR=4 --out "$tmp/m4" || fail "flexride modes --scale"
run_freqs e4 > "$tmp/f_run"; modes_freqs m4 > "$tmp/f_m4"; modes_freqs m0 > "$tmp/f_m0"
close "$tmp/f_run" "$tmp/f_m4"
paste -d' ' "$tmp/f_m0" "$tmp/f_run" | awk '{r = $2 / $1 - 1; if (r < -1e-12) low = 1; if (r > m) m = r}
  END {exit low || m < 0.005}' || fail "stiffer towers: $(paste "$tmp/f_m0" "$tmp/f_run")"

# 3. the towers' BOX walls (PBARL 10) times 2: the modes of the deck with the walls edited
run s2 --set 'body.scale_section={STRUT_FL: 2, STRUT_FR: 2, STRUT_RL: 2, STRUT_RR: 2}'
sed 's/^,0.08,0.08,0.0025,0.0025$/,0.08,0.08,0.005,0.005/' "$bdf" > "$tmp/edited.bdf"
[ "$(diff "$bdf" "$tmp/edited.bdf" | grep -c '^>')" = 1 ] || fail "the PBARL 10 edit"
"$fr" modes "$tmp/edited.bdf" --modes 8 -q --out "$tmp/me" || fail "flexride modes edited"
run_freqs s2 > "$tmp/f_s2"; modes_freqs me > "$tmp/f_me"
close "$tmp/f_s2" "$tmp/f_me"

# 4. a truncated cache file, and another variant's file under this one's name: ignored,
# solved again, rewritten whole
f=$FLEXRIDE_CACHE/$(variant e4).fbm
size=$(stat -c %s "$f")
head -c $((size / 2)) "$f" > "$f.cut" && mv "$f.cut" "$f"
run e4_cut "${E4[@]}"
[ "$(cached e4_cut)" = false ] || fail "a truncated cache file trusted"
[ "$(stat -c %s "$f")" = "$size" ] || fail "the truncated cache file not rewritten"
same e4 e4_cut
cp "$FLEXRIDE_CACHE/$(variant s2).fbm" "$f"
run e4_foreign "${E4[@]}"
[ "$(cached e4_foreign)" = false ] || fail "another variant's cache file trusted"
same e4 e4_foreign
cmp -s "$f" "$FLEXRIDE_CACHE/$(variant s2).fbm" && fail "the foreign cache file not rewritten"

# 5. two processes solving the same variant at once into an empty cache: both runs as e4, one
# whole cache file, no temporary left
export FLEXRIDE_CACHE=$tmp/cache2
run e4_p1 "${E4[@]}" & p1=$!
run e4_p2 "${E4[@]}" & p2=$!
wait $p1 || fail "concurrent run 1"
wait $p2 || fail "concurrent run 2"
same e4 e4_p1
same e4 e4_p2
[ "$(ls -A "$FLEXRIDE_CACHE")" = "$(variant e4).fbm" ] || fail "cache folder: $(ls -A "$FLEXRIDE_CACHE")"
run e4_p3 "${E4[@]}"
[ "$(cached e4_p3)" = true ] || fail "the concurrently written cache file not read"

# 6. bad input in a file: exit 2, the key's file:line:col, nothing written
sed "s|^vehicle: ../vehicles|vehicle: $src/vehicles|; s|^body:|body:\n  scale_E: {STRUT_FL: 2, STRUT_XX: 3}|" \
  "$scn" > "$tmp/bad.yaml"
line=$(grep -n 'scale_E' "$tmp/bad.yaml" | cut -d: -f1)
rm -rf "$tmp/bad"
"$fr" run "$tmp/bad.yaml" -q --out "$tmp/bad" 2> "$tmp/bad.err"; rc=$?
[ $rc -eq 2 ] || fail "unknown group in a file: exit $rc"
grep -q "bad.yaml:$line:36: body.scale_E.STRUT_XX: expected an element group of the body model" \
  "$tmp/bad.err" || fail "unknown group message: $(cat "$tmp/bad.err")"
[ ! -e "$tmp/bad" ] || fail "output written on bad input"
echo "cli_body_variants: ok"
