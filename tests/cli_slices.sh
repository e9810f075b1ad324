#!/bin/bash
# A tire of 5 slices against one line contact on a level road (the bundled sedan, its static
# camber and toe as they are, 1 s at 40 km/h): the same run within 1e-9 of each quantity's
# physical scale (accelerations g, forces and moments the corner load 4000 N, 4000 N m,
# lengths 1 m, speeds 10 m/s, angles 1 rad): the slices' loads sum to the line contact's and a
# level road moves no load across the tread, whatever the camber. Then the twist cleat
# (scenarios/twist_cleat_45deg.yaml, the body rigid): each right tire meets the 45 deg cleat
# w tan 45 / v after the left one (w = 1.500124 m, the track the road's lines are built at;
# v = 40 km/h: 0.135011 s) within 1 ms (two output samples), the first rise of its load by
# 200 N taken as the meeting; its slice channels (<corner>_slice<k>_fz) sum to its tire_fz;
# output.road_vtk writes the road's surface (road.vtk).
# usage: cli_slices.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_slices_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
cat > "$tmp/flat.yaml" << YAML
vehicle: $src/vehicles/sedan.yaml
speed: 40
duration: 1.0
road:
  - {type: flat}
solver: {dt: 0.00025}
output: {rate: 2000, plots: false}
YAML
s5="--set vehicle.front.tire.slices=5 --set vehicle.rear.tire.slices=5"
"$fr" --quiet run "$tmp/flat.yaml" --out "$tmp/n1" || { echo "FAIL: N = 1 run"; exit 1; }
# shellcheck disable=SC2086
"$fr" --quiet run "$tmp/flat.yaml" $s5 --out "$tmp/n5" || { echo "FAIL: N = 5 run"; exit 1; }
awk -F, -v tol=1e-9 '
  function scale(h) {
    if (h ~ /\[m\/s\^2\]/) return 9.81
    if (h ~ /\[N( m)?\]/) return 4000
    if (h ~ /\[m\/s\]/) return 10
    return 1
  }
  NR == 1 { for (i = 1; i <= NF; i++) one[$i] = i; next }
  NR == FNR { for (i = 1; i <= NF; i++) a[FNR, i] = $i; rows = FNR; next }
  FNR == 1 { for (i = 1; i <= NF; i++) { h[i] = $i; at1[i] = ($i in one) ? one[$i] : 0 }
    n = NF; next } # the N = 5 file: its slice channels besides
  { for (i = 1; i <= n; i++) { if (!at1[i]) continue
      d = ($i - a[FNR, at1[i]]) / scale(h[i]); d = d < 0 ? -d : d
      if (d > worst) { worst = d; at = h[i] " row " FNR } } }
  END { if (FNR != rows || n == 0) { print "FAIL: the runs differ in rows"; exit 1 }
    printf "slices 5 vs 1 on a level road: worst %.3g of scale at %s\n", worst, at
    if (worst > tol) { print "FAIL: beyond " tol; exit 1 } }
' "$tmp/n1/channels.csv" "$tmp/n5/channels.csv" || exit 1
grep -q '"slices": 5' "$tmp/n5/summary.json" || { echo "FAIL: slices not in the summary"; exit 1; }
"$fr" --quiet run scenarios/twist_cleat_45deg.yaml --set body.type=rigid --set output.plots=false \
  --set output.road_vtk=true --out "$tmp/twist" || { echo "FAIL: the twist cleat run"; exit 1; }
grep -q '^POLYGONS [1-9]' "$tmp/twist/road.vtk" || { echo "FAIL: no road surface in road.vtk"; exit 1; }
awk -F, -v want=0.135011 -v tol=0.001 '
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; n = split("FL FR RL RR", w, " ")
    for (k = 1; k <= n; k++) c[w[k]] = col[w[k] "_tire_fz[N]"]; next }
  { for (k in c) { sum = 0 # the slice channels: their loads sum to the tire load
      for (q = 1; q <= 5; q++) sum += $col[k "_slice" q "_fz[N]"]
      e = sum - $c[k]; e = e < 0 ? -e : e; if (e > 1e-9 * 4000) bad = k " at " $1 } }
  NR == 2 { for (k in c) base[k] = $c[k] }
  { for (k in c) if (!(k in hit) && $c[k] > base[k] + 200) hit[k] = $1 }
  END { if (bad != "") { print "FAIL: the slices\047 loads do not sum to the tire load: " bad
      exit 1 }
    for (a = 0; a < 2; a++) {
      l = a ? "RL" : "FL"; r = a ? "RR" : "FR"
      if (!(l in hit) || !(r in hit)) { print "FAIL: a tire never met the cleat"; exit 1 }
      d = hit[r] - hit[l]
      printf "%s at %.4f s, %s at %.4f s: shift %.4f s (w tan 45 / v = %.6f s)\n", l, hit[l], r,
        hit[r], d, want
      if (d - want > tol || want - d > tol) { print "FAIL: beyond " tol " s"; exit 1 } } }
' "$tmp/twist/channels.csv" || exit 1
echo "cli_slices: ok"
