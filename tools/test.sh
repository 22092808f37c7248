#!/usr/bin/env bash
# Set-up + configure + build + run every test. Usage: tools/test.sh [extra ctest args]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tools/setup.sh
export CCACHE_BASEDIR="$root"  # cache hits across clones in different folders
jobs="${OBSCURA_JOBS:-$(nproc)}"
build="${OBSCURA_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=ON -DOBSCURA_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900 "$@"
