#!/bin/bash
# Benchmark of flexride sweep: the 27-case, 3-factor study tests/sweep/bench27.yaml with one
# job and with two, RUNS times each (default 3), into fresh folders; prints each wall time, the
# medians, the throughput ratio and the largest resident memory of one case process (GNU time).
# usage: tools/bench/bench_sweep.sh [FLEXRIDE] [RUNS]
set -eu
fr=${1:-build/tools/flexride} runs=${2:-3}
study=tests/sweep/bench27.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
for j in 1 2; do
  : > "$tmp/t$j"
  for r in $(seq "$runs"); do
    rm -rf "$tmp/o"
    /usr/bin/time -f "%e %M" -o "$tmp/time" "$fr" -q sweep "$study" --jobs "$j" --out "$tmp/o" 2> /dev/null
    read -r t m < "$tmp/time"
    echo "$t" >> "$tmp/t$j"
    echo "jobs $j run $r: $t s (27 cases; the sweep process's own peak $m KB)"
  done
done
m1=$(median < "$tmp/t1") m2=$(median < "$tmp/t2")
echo "median: jobs 1 $m1 s, jobs 2 $m2 s, throughput ratio $(awk -v a="$m1" -v b="$m2" 'BEGIN { printf "%.2f", a / b }')"
# one case's peak memory, each case a process of its own: the first and the last case
for c in 0 26; do
  set -- $(sed -n "/\"name\": \"$(printf %05d $c)\"/,/]/p" "$tmp/o/study.json" | grep '=' | tr -d ' ",')
  args=""
  for s in "$@"; do args="$args --set $s"; done
  /usr/bin/time -f "%M" -o "$tmp/mem" "$fr" -q run tests/sweep/../../scenarios/bump_bar_40kph.yaml $args \
    --set output.plots=false --out "$tmp/case" 2> /dev/null
  echo "case $(printf %05d $c): peak resident memory $(cat "$tmp/mem") KB"
done
