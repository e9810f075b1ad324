#!/usr/bin/env bash
# Sets up a Debian 12 machine (as root: installs the missing packages), configures and builds
# flexride, then runs either the main job or the whole test suite.
#   bash tools/scripts/quickstart.sh main   # build, run the main job (rigid vs flexible body over the
#                                   # bump bar), print its comparison table
#   bash tools/scripts/quickstart.sh test   # build (plain and sanitized), run every test with ctest
set -euo pipefail
cd "$(dirname "$0")/../.."
what=${1:-main}
jobs=${FLEXRIDE_JOBS:-2}

packages=(build-essential cmake pkg-config libode-dev libccd-dev libsundials-dev libslepc-real-dev
          liblapacke-dev libopenblas-dev libfyaml-dev libjansson-dev libcmocka-dev gnuplot-nox
          python3)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "quickstart: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build() { # build DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
  cmake --build "$dir" -j"$jobs"
}

case "$what" in
  main)
    build build
    ./build/tools/flexride compare scenarios/rigid_vs_flex_40kph.yaml --out out/rigid_vs_flex_40kph
    ;;
  test)
    build build
    ctest --test-dir build --output-on-failure -j"$jobs"
    build build-sanitize -DFLEXRIDE_SANITIZE=ON
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-sanitize --output-on-failure -j"$jobs"
    ;;
  *)
    echo "usage: bash tools/scripts/quickstart.sh main|test" >&2
    exit 2
    ;;
esac
