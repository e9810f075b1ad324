#!/usr/bin/env bash
# golden_numbers against known answers: a copy passes itself; a change of 1e-10 of a quantity's
# scale passes at rtol 1e-9 and one of 1e-8 fails, naming the file, row and column; a near-zero
# value of the same unit is read on its unit's scale; a header, a row count, a text cell or a
# JSON key that differs fails; a long CSV keeps its sampled rows and aggregates over every row.
set -euo pipefail
gn=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
pass() { "$gn" check "$@" > out.txt || { cat out.txt; echo "expected a pass: $*" >&2; exit 1; }; }
fail() { if "$gn" check "$@" > out.txt 2>&1; then cat out.txt; echo "expected a failure: $*" >&2; exit 1; fi; }
printf 'time[s],az[m/s^2],ay[m/s^2],name\n0,1.5,1e-12,a\n0.5,-2,2e-12,b\n' > a.csv
"$gn" make g.csv a.csv
pass g.csv a.csv 1e-9
sed 's/^0.5,-2,/0.5,-2.0000000002,/' a.csv > b.csv   # 1e-10 of the scale 2
pass g.csv b.csv 1e-9
sed 's/^0.5,-2,/0.5,-2.00000002,/' a.csv > b.csv     # 1e-8 of the scale 2
fail g.csv b.csv 1e-9
grep -q 'row 1 column az\[m/s^2\]' out.txt
sed 's/,2e-12,/,-3e-12,/' a.csv > b.csv               # lateral noise on the scale of az
pass g.csv b.csv 1e-9
sed 's/,2e-12,/,3e-8,/' a.csv > b.csv
fail g.csv b.csv 1e-9
sed 's/^time\[s\]/t[s]/' a.csv > b.csv && fail g.csv b.csv 1e-9
sed 's/,b$/,c/' a.csv > b.csv && fail g.csv b.csv 1e-9
head -2 a.csv > b.csv && fail g.csv b.csv 1e-9
# a long CSV: 1000 rows sampled to about 100, every row in the aggregates (a change at a row
# not sampled shows in them once it passes about rows x rtol of the scale: 1e-5 here)
awk 'BEGIN { print "t[s],x[m]"; for (i = 0; i < 1000; i++) printf "%d,%.17g\n", i, sin(i / 10) }' > l.csv
"$gn" make gl.csv l.csv
[ "$(wc -l < gl.csv)" -lt 120 ] && grep -q '^rms,' gl.csv && grep -q '^rows,1000,1000$' gl.csv
pass gl.csv l.csv 1e-9
awk -F, 'NR == 506 { $2 = $2 + 1e-5 } { print }' OFS=, l.csv > m.csv # row 504: not sampled
fail gl.csv m.csv 1e-9
grep -q 'row \(mean\|rms\|drms\)' out.txt
# JSON: numbers by key, the scale of a key over the document, a check value on its limit's scale
printf '{"p":{"x":{"a_w":1.0},"y":{"a_w":1e-13}},"c":1e-14,"c_limit":1e-2,"s":"v","n":[1,2]}' > a.json
"$gn" make g.json a.json
pass g.json a.json 1e-9
sed 's/1e-13/5e-13/; s/"c":1e-14/"c":3e-14/' a.json > b.json && pass g.json b.json 1e-9
sed 's/"a_w":1.0/"a_w":1.00000001/' a.json > b.json && fail g.json b.json 1e-9
grep -q 'p.x.a_w' out.txt
sed 's/"s":"v"/"s":"w"/' a.json > b.json && fail g.json b.json 1e-9
sed 's/\[1,2\]/[1,2,3]/' a.json > b.json && fail g.json b.json 1e-9
sed 's/"c":1e-14,/"d":1e-14,/' a.json > b.json && fail g.json b.json 1e-9
printf '{"r":1e-9,"w":2e4}' > a.json && "$gn" make g.json a.json
printf '{"r":3e-9,"w":2e4}' > b.json
fail g.json b.json 1e-9
pass g.json b.json 1e-9 r=2e4
# a ratio of noises (the crest factor of a channel at rounding level) left out by RATIO/BASE=F
printf '{"z":{"a_w":0.5,"crest_factor":3.0},"y":{"a_w":1e-12,"crest_factor":3.05}}' > a.json
"$gn" make g.json a.json
sed 's/3.05/3.40/' a.json > b.json
fail g.json b.json 1e-9
pass g.json b.json 1e-9 crest_factor/a_w=1e-6
grep -q '1 ratios of noise not' out.txt
sed 's/"crest_factor":3.0}/"crest_factor":3.1}/' a.json > b.json # a real channel's stays compared
fail g.json b.json 1e-9 crest_factor/a_w=1e-6
echo "golden_numbers: every known answer holds"
