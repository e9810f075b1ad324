#!/bin/bash
# CLI checks of termination signals, full disks and the exit code of an output folder in the
# way: SIGTERM (SIGINT) to a running flexride run exits 143 (130) with its staging folder
# removed; the staging folder of a run killed by SIGKILL is removed by the next run into the
# folder (one of another host stays); SIGTERM to flexride sweep reaches its case processes:
# exit 143, none of them still running, no temporary folder left; a sweep into a 200 KiB tmpfs
# (skipped where mount is not permitted) exits 1 naming the file and "No space left on
# device", with no case folder put in place; a file in the way of --out is exit 2 for every
# command.
# usage: cli_signals.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_signals_tmp
mnt=$tmp/full
cleanup() { mountpoint -q "$mnt" 2> /dev/null && umount "$mnt"; }
trap cleanup EXIT
cleanup
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
# wait (at most 20 s) until the glob $1 matches something
await() {
  for _ in $(seq 400); do
    compgen -G "$1" > /dev/null && return 0
    sleep 0.05
  done
  return 1
}

# SIGTERM while the run steps: exit 143, the staging folder gone
"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=30 --out "$tmp/run" 2> "$tmp/run.txt" &
pid=$!
await "$tmp/run/.flexride.tmp.*/.channels.csv.tmp.*" || fail "run: no staged channels.csv"
sleep 0.3
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 143 ] || fail "run: SIGTERM gave exit $rc, not 143: $(cat "$tmp/run.txt")"
[ -z "$(ls -A "$tmp/run")" ] || fail "run: SIGTERM left $(ls -A "$tmp/run")"
echo "run: SIGTERM -> exit 143, nothing left"

# SIGINT likewise, 130 (job control on: a background job of a script ignores SIGINT otherwise)
set -m
"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=30 --out "$tmp/run" 2> "$tmp/run.txt" &
pid=$!
set +m
await "$tmp/run/.flexride.tmp.*/.channels.csv.tmp.*" || fail "run: no staged channels.csv"
kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 130 ] || fail "run: SIGINT gave exit $rc, not 130: $(cat "$tmp/run.txt")"
[ -z "$(ls -A "$tmp/run")" ] || fail "run: SIGINT left $(ls -A "$tmp/run")"
echo "run: SIGINT -> exit 130, nothing left"

# SIGKILL leaves the staging folder; the next run removes it, not another host's
"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=30 --out "$tmp/run" 2> /dev/null &
pid=$!
await "$tmp/run/.flexride.tmp.*/.owner" || fail "kill: no staging folder with its owner"
kill -KILL $pid
wait $pid 2> /dev/null
stale=$(ls -d "$tmp"/run/.flexride.tmp.*)
[ -d "$stale" ] || fail "kill: SIGKILL left no staging folder (the test needs one)"
mkdir "$tmp/run/.flexride.tmp.OTHERh" && echo "$pid not-$(uname -n)" > "$tmp/run/.flexride.tmp.OTHERh/.owner"
"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=0.2 --out "$tmp/run" 2> "$tmp/rerun.txt" ||
  fail "rerun: exit $?: $(cat "$tmp/rerun.txt")"
[ ! -e "$stale" ] || fail "rerun: the dead run's staging folder $stale stays"
[ -d "$tmp/run/.flexride.tmp.OTHERh" ] || fail "rerun: another host's staging folder removed"
[ "$(ls -d "$tmp"/run/.flexride.tmp.* | wc -l)" -eq 1 ] || fail "rerun: $(ls -a "$tmp/run")"
[ -f "$tmp/run/summary.json" ] || fail "rerun: no summary.json"
echo "run: a dead process's staging folder removed by the next run, another host's kept"

# SIGTERM to a sweep: passed on to the cases, none left running, no temporary folder
sed "s|^scenario:.*|scenario: $src/scenarios/bump_bar_40kph.yaml|; s|duration=1|duration=30|" \
  tests/sweep/small.yaml > "$tmp/long.yaml"
"$fr" -q sweep "$tmp/long.yaml" --jobs 2 --out "$tmp/sw" 2> "$tmp/sw.txt" &
pid=$!
await "$tmp/sw/cases/.00001.tmp.*/.channels.csv.tmp.*" || fail "sweep: no second case started"
kids=$(pgrep -P $pid | tr '\n' ' ')
[ -n "$kids" ] || fail "sweep: no case processes"
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 143 ] || fail "sweep: SIGTERM gave exit $rc, not 143: $(cat "$tmp/sw.txt")"
for k in $kids; do
  ! kill -0 "$k" 2> /dev/null || fail "sweep: case process $k still running after the sweep's exit"
done
[ -z "$(ls -A "$tmp/sw/cases")" ] || fail "sweep: SIGTERM left $(ls -A "$tmp/sw/cases")"
grep -q 'stopped by signal 15' "$tmp/sw.txt" || fail "sweep: message $(cat "$tmp/sw.txt")"
echo "sweep: SIGTERM -> exit 143, cases $kids stopped, nothing left"

# a full file system: every write checked, nothing half-written put in place
mkdir -p "$mnt"
if mount -t tmpfs -o size=200k tmpfs "$mnt" 2> /dev/null; then
  "$fr" -q sweep tests/sweep/small.yaml --out "$mnt/sw" 2> "$tmp/full.txt"; rc=$?
  [ $rc -eq 1 ] || fail "full disk: exit $rc, not 1: $(cat "$tmp/full.txt")"
  grep -q 'cases/.*\.csv: write failed: No space left on device' "$tmp/full.txt" ||
    fail "full disk: the message names no file and reason: $(cat "$tmp/full.txt")"
  for d in "$mnt"/sw/cases/*; do
    [ -e "$d" ] || continue
    [ -f "$d/summary.json" ] || fail "full disk: case folder $d put in place without its summary.json"
  done
  [ -z "$(ls -A "$mnt/sw/cases")" ] || fail "full disk: left $(ls -A "$mnt/sw/cases")"
  umount "$mnt"
  echo "sweep into a full tmpfs: exit 1, the file and the reason named, no case folder"
else
  echo "sweep into a full tmpfs: skipped (mount -t tmpfs not permitted here)"
fi

# a file in the way of --out: exit 2, before any work, for every command
"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=1.5 --set output.plots=false \
  --out "$tmp/m" 2> /dev/null || fail "a run for the metrics input"
touch "$tmp/file"
deck=tests/fuzz/corpus_bdf/crash_tab_overflow_frame.bdf
while read -r name args; do
  for out in "$tmp/file" "$tmp/file/sub"; do
    # shellcheck disable=SC2086
    "$fr" -q $name $args --out "$out" > /dev/null 2> "$tmp/way.txt"; rc=$?
    [ $rc -eq 2 ] || fail "$name --out $out (a file in the way): exit $rc, not 2: $(cat "$tmp/way.txt")"
    grep -q 'a file is in the way\|Not a directory\|File exists' "$tmp/way.txt" ||
      fail "$name --out $out: message $(cat "$tmp/way.txt")"
  done
done << EOF
run scenarios/bump_bar_40kph.yaml
compare scenarios/rigid_vs_flex_40kph.yaml
metrics $tmp/m/channels.csv
beam scenarios/paper_table1.yaml
modes $deck --modes 4
frf $deck --input 1:z --output 1:z --modes 4
kc vehicles/sedan.yaml
sweep tests/sweep/small.yaml
EOF
[ -f "$tmp/file" ] && [ ! -s "$tmp/file" ] || fail "a file in the way: changed"
echo "a file in the way of --out: exit 2 for run, compare, metrics, beam, modes, frf, kc, sweep"
