#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then builds and runs a consumer program
# with find_package(flexride) and another with pkg-config. $3: extra compile/link flags
# (the sanitizer flags when the tree under test is a sanitized build).
set -euo pipefail
src=$1 bin=$2 extra=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$bin" --prefix "$work/prefix" >/dev/null
# libccd is linked (the road obstacles): both package files must ask for it
for d in "$work/prefix/lib"*/cmake/flexride "$work/prefix/lib"*/pkgconfig; do
  if ! grep -rqlw -i ccd "$d"; then
    echo "install check: $d does not require libccd" >&2
    exit 1
  fi
done
cmake -S "$src/tests/install_consumer" -B "$work/cmake" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_C_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra" >/dev/null
cmake --build "$work/cmake" >/dev/null
"$work/cmake/consumer"
pcdir=$(dirname "$(find "$work/prefix" -name flexride.pc | head -1)")
export PKG_CONFIG_PATH="$pcdir"
flags=$(pkg-config --cflags --libs --static flexride)
cc -std=c11 $extra "$src/tests/install_consumer/consumer.c" -o "$work/pc_consumer" $flags \
  -Wl,-rpath,"$work/prefix/lib" -Wl,-rpath,"$pcdir/.."
"$work/pc_consumer"
echo "install check: find_package and pkg-config consumers ran"
