#!/usr/bin/env bash
# libFuzzer campaigns on the input readers, with the libraries instrumented (clang, the
# build folder build-fuzz configured with -DFLEXRIDE_BUILD_FUZZERS=ON, made if needed).
#   tools/scripts/fuzz.sh TARGET SECONDS     one campaign: bdf fbm punch csv road_csv crg tir config study kc
#   tools/scripts/fuzz.sh --smoke [SECONDS]  every target but kc in turn, SECONDS each (default 30)
#   tools/scripts/fuzz.sh --list             the targets
# Seeds: the committed corpus tests/fuzz/corpus_TARGET and the bundled files; new inputs go
# to a scratch corpus build-fuzz/fuzz/corpus_TARGET (the committed one is never written);
# the dictionary is tests/fuzz/TARGET.dict. Prints the cov: at start and end and the
# executions; on a crash, leak, timeout or out-of-memory it keeps the input under
# build-fuzz/fuzz/ and exits 1. A fixed crash input goes into tests/fuzz/corpus_TARGET, which
# ctest replays. Environment: FUZZ_BUILD (build folder), FUZZ_NICE (nice level, default 19),
# FUZZ_JOBS (build jobs, default 2), FUZZ_NO_BUILD=1 (run the targets already in FUZZ_BUILD),
# FUZZ_RUNS (stop after that many executions, within SECONDS).
set -euo pipefail
cd "$(dirname "$0")/../.."
targets=(bdf fbm punch csv road_csv crg tir config study kc)
# the smoke campaign's targets: kc (a K&C run per input loaded, some 200 executions a second) runs
# in campaigns of its own, the smoke campaign's time unchanged
smoke_targets=(bdf fbm punch csv road_csv crg tir config study)
build=${FUZZ_BUILD:-build-fuzz}
nice_level=${FUZZ_NICE:-19}
jobs=${FUZZ_JOBS:-2}

usage() {
  echo "usage: tools/scripts/fuzz.sh TARGET SECONDS | --smoke [SECONDS] | --list" >&2
  echo "targets: ${targets[*]}" >&2
  exit 2
}

# Seed folders besides the committed corpus (libFuzzer reads them, never writes them).
seeds() {
  case $1 in
    bdf) echo "tests/nastran_beam_modes" ;;
    fbm) echo "vehicles" ;;
    config) echo "vehicles scenarios tests/malformed" ;;
    study) echo "tests/sweep" ;;
    tir) echo "vehicles/tires" ;;
    kc) echo "vehicles vehicles/corners tests/kc" ;;
    *) ;;
  esac
}

dict() {
  case $1 in
    road_csv) echo tests/fuzz/csv.dict ;;
    kc) echo tests/fuzz/config.dict ;;
    *) echo "tests/fuzz/$1.dict" ;;
  esac
}

# Configure build-fuzz with clang if it is not, then build the named fuzz targets.
build_targets() {
  [ "${FUZZ_NO_BUILD:-0}" = 1 ] && return 0
  if [ ! -f "$build/CMakeCache.txt" ]; then
    command -v clang > /dev/null || { echo "fuzz.sh: clang not found" >&2; exit 2; }
    CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFLEXRIDE_BUILD_FUZZERS=ON > /dev/null
  fi
  grep -q '^FLEXRIDE_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt" ||
    { echo "fuzz.sh: $build is not a fuzz build (-DFLEXRIDE_BUILD_FUZZERS=ON)" >&2; exit 2; }
  local names=()
  for t in "$@"; do names+=("fuzz_$t"); done
  cmake --build "$build" -j"$jobs" --target "${names[@]}" > "$build/fuzz_build.log" 2>&1 ||
    { tail -30 "$build/fuzz_build.log" >&2; echo "fuzz.sh: build failed" >&2; exit 2; }
}

# One campaign: run TARGET for SECONDS, print its figures; returns 1 on a finding.
campaign() {
  local t=$1 secs=$2 out=$build/fuzz
  local scratch=$out/corpus_$t log=$out/$t.log
  mkdir -p "$scratch"
  local args=(-max_total_time="$secs" -timeout=30 -rss_limit_mb=2560 -malloc_limit_mb=2048
              -print_final_stats=1 -artifact_prefix="$out/$t-" -dict="$(dict "$t")")
  [ -n "${FUZZ_RUNS:-}" ] && args+=(-runs="$FUZZ_RUNS")
  # the seed folders: the committed corpus and the bundled files
  local dirs=("$scratch" "tests/fuzz/corpus_$t")
  for d in $(seeds "$t"); do dirs+=("$d"); done
  local rc=0
  LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n "$nice_level" "$build/tests/fuzz_$t" "${args[@]}" "${dirs[@]}" > "$log" 2>&1 || rc=$?
  local start end execs rate
  start=$(grep -m1 -oE 'INITED cov: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  end=$(grep -oE '#[0-9]+.*cov: [0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+' | grep -oE '[0-9]+' || echo "?")
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  rate=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  local crash
  crash=$(grep -oE "Test unit written to [^ ]+" "$log" | tail -1 | sed 's/Test unit written to //' || true)
  printf 'fuzz_%s: cov %s -> %s, %s executions in at most %s s (%s/s), scratch corpus %s files\n' \
    "$t" "$start" "$end" "$execs" "$secs" "$rate" "$(find "$scratch" -type f | wc -l)"
  # libFuzzer's exit 72 on SIGINT/SIGTERM with no unit written: stopped, not a finding
  if [ $rc -eq 72 ] && [ -z "$crash" ] && grep -q 'libFuzzer: run interrupted' "$log"; then
    echo "fuzz_$t: stopped by a signal before its time, no finding" >&2
    return 1
  fi
  if [ $rc -ne 0 ] || [ -n "$crash" ]; then
    grep -m1 -E '^==[0-9]+==ERROR|runtime error|bad .*error|SUMMARY|ERROR: libFuzzer' "$log" >&2 || true
    echo "fuzz_$t: FOUND a failure (exit $rc), input kept: ${crash:-see $log}; log: $log" >&2
    echo "  replay: $build/tests/fuzz_$t ${crash:-INPUT}" >&2
    return 1
  fi
  return 0
}

[ $# -ge 1 ] || usage
case $1 in
  --list)
    echo "${targets[*]}"
    ;;
  --smoke)
    secs=${2:-30}
    build_targets "${smoke_targets[@]}"
    bad=0
    for t in "${smoke_targets[@]}"; do campaign "$t" "$secs" || bad=1; done
    [ $bad -eq 0 ] || { echo "fuzz.sh --smoke: a target failed" >&2; exit 1; }
    ;;
  *)
    [ $# -eq 2 ] || usage
    t=$1 secs=$2
    printf '%s\n' "${targets[@]}" | grep -qx "$t" || usage
    [[ $secs =~ ^[0-9]+$ ]] && [ "$secs" -gt 0 ] || usage
    build_targets "$t"
    campaign "$t" "$secs"
    ;;
esac
