#!/bin/bash
# The plots a reader stumbles on, by their PNG size (gnuplot draws what it is given; the size
# says how many panels): metrics psd.png and weighted.png a panel of 260 px per measurement
# point (its x, y, z together), every channel, not a single panel of 36 curves or 24 of the
# channels; knuckle_spectra.png front and rear in panels of their own (900 px).
# usage: cli_plots.sh SOURCE_DIR BINARY_DIR
set -u
src=$1 bin=$2
fr=$bin/tools/flexride
tmp=$bin/cli_plots_tmp
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
command -v gnuplot > /dev/null || { echo "cli_plots: gnuplot missing, skipped"; exit 0; }
height() { od -An -tu1 -j20 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }'; }

"$fr" -q run scenarios/bump_bar_40kph.yaml --set duration=1.2 --out "$tmp/run" || fail "run"
[ "$(height "$tmp/run/knuckle_spectra.png")" -eq 900 ] ||
  fail "knuckle_spectra.png: $(height "$tmp/run/knuckle_spectra.png") px high, not 900 (two panels)"
"$fr" -q metrics "$tmp/run/channels.csv" --out "$tmp/m" 2> "$tmp/m.err" || fail "metrics"
n=$(head -1 "$tmp/run/channels.csv" | tr ',' '\n' | grep -c '_a[xyz]\[m/s^2\]')
[ "$n" -eq 36 ] || fail "channels.csv: $n acceleration channels, not 36"
for f in psd weighted; do
  h=$(height "$tmp/m/$f.png")
  [ "$h" -eq $((260 * n / 3)) ] || fail "$f.png: $h px high, not $((260 * n / 3)) (a panel per point)"
done
grep -q 'shows the first' "$tmp/m.err" && fail "metrics: a plot left channels out: $(cat "$tmp/m.err")"
rm -rf "$tmp"
echo "cli_plots: ok"
