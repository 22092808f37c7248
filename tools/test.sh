#!/usr/bin/env bash
# Set-up + configure + build + run every test. Usage: tools/test.sh [extra ctest args]
# OBSCURA_ASAN=1: afterwards also build the sanitizer subset (ASan + UBSan, build-asan) and run it
# (docs/robustness.md); OBSCURA_FUZZ_SECONDS=N: afterwards run every fuzz target for N seconds
# (tools/fuzz.sh; needs clang; OBSCURA_FUZZ_TARGETS picks some).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tools/setup.sh
export CCACHE_BASEDIR="$root"  # cache hits across clones in different folders
jobs="${OBSCURA_JOBS:-$(nproc)}"
build="${OBSCURA_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=ON -DOBSCURA_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$jobs"
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 900 "$@")

if [ "${OBSCURA_ASAN:-0}" = 1 ]; then
  # The fast subset: the unit tests of core (scene, calibration, frames, atomic writes and the
  # SIGKILL / file-size-limit tests, the fuzz regressions); they need the core library only.
  # OBSCURA_ASAN_TARGETS widens it (e.g. test_occluder_occluder_map_test, which builds 4 libraries).
  asan_targets="${OBSCURA_ASAN_TARGETS:-test_core_atomic_file test_core_calibration_formats test_core_camera
    test_core_coverage test_core_frame_source test_core_scene test_core_volume_spec test_core_fuzz_regression}"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSCURA_SANITIZE=ON -DOBSCURA_BUILD_TESTS=ON \
    -DOBSCURA_BUILD_BENCHMARKS=OFF >/dev/null
  # shellcheck disable=SC2086
  cmake --build build-asan -j "$jobs" --target $asan_targets
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j "$jobs" --timeout 900 -R "${OBSCURA_ASAN_TESTS:-^core/}")
fi
if [ -n "${OBSCURA_FUZZ_SECONDS:-}" ]; then
  # shellcheck disable=SC2086
  tools/fuzz.sh "$OBSCURA_FUZZ_SECONDS" ${OBSCURA_FUZZ_TARGETS:-}
fi
