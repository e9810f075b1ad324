#!/usr/bin/env bash
# clang-format (the committed .clang-format) over every C source and header of the project.
#   tools/scripts/format.sh          format in place
#   tools/scripts/format.sh --check  list the files that are not formatted; exit 1 if any
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v clang-format > /dev/null || { echo "format.sh: clang-format not found" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.c' '*.h' | grep -E '^(src|flexbody|tools|tests)/')
if [ "${1:-}" = --check ]; then
  bad=0
  for f in "${files[@]}"; do
    clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || { echo "not formatted: $f" >&2; bad=1; }
  done
  [ $bad -eq 0 ] && echo "format.sh: ${#files[@]} files formatted"
  exit $bad
fi
clang-format -i "${files[@]}"
