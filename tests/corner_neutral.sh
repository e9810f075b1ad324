#!/usr/bin/env bash
# The shared vehicle code is template-neutral: outside the templates' own files
# (src/vehicle/corner_*) the library's sources name no template's parts (the double
# wishbone's upper arm, the strut's rod fields) but in the registration: the template's line in
# the registry (vehicle_corner.c) and its source in src/vehicle/CMakeLists.txt.
#   corner_neutral.sh SOURCE_DIR   (exit 77: not a git checkout, skipped)
set -euo pipefail
cd "$1"
git rev-parse --is-inside-work-tree > /dev/null 2>&1 || { echo "not a git checkout: skipped"; exit 77; }
hits=$(git grep -n -i 'uca\|wishbone\|strut_rod\|r_top_rod' -- src/ ':!src/vehicle/corner_*' || true)
echo "$hits"
left=$(echo "$hits" | grep -v -E '^src/vehicle/CMakeLists\.txt:[0-9]+:  corner_[a-z_]+\.c$' |
  grep -v -E '^src/vehicle/vehicle_corner\.c:[0-9]+:  X\([a-z_]+\)( +\\)?$' | grep -v '^$' || true)
if [ -n "$left" ]; then
  echo "corner_neutral: template-specific names outside src/vehicle/corner_* (above, not the" \
    "registration):" >&2
  echo "$left" >&2
  exit 1
fi
echo "corner_neutral: only the registration names a template outside its file"
