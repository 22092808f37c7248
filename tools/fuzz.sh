#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, build-fuzz) and runs each for SECONDS (default 10), one at a
# time (one process each), seeded from fuzz/seeds/<target> and tests/data/bad/. New corpus entries go to
# build-fuzz/corpus/<target>; crashes to build-fuzz/crashes/<target>/. Exit 1 on any crash.
# Usage: tools/fuzz.sh [SECONDS] [target...]   (targets: scene calibration occluder_map vdb checkpoint)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-10}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene calibration occluder_map vdb checkpoint)
build="${OBSCURA_FUZZ_BUILD_DIR:-build-fuzz}"
export CCACHE_BASEDIR="$root"
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSCURA_FUZZ=ON >/dev/null
cmake --build "$build" -j "${OBSCURA_JOBS:-$(nproc)}" --target $(printf 'fuzz_%s ' "${targets[@]}")
declare -A seeds=([scene]="tests/data/bad/scene" [calibration]=""
                  [occluder_map]="tests/data/bad/map" [vdb]="tests/data/bad/vdb" [checkpoint]="tests/data/bad/checkpoint")
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  crashes="$build/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  dirs=("$corpus")
  [ -d "fuzz/seeds/$t" ] && dirs+=("fuzz/seeds/$t")
  [ -n "${seeds[$t]:-}" ] && [ -d "${seeds[$t]}" ] && dirs+=("${seeds[$t]}")
  echo "== fuzz_$t: ${seconds}s"
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=4096 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$crashes/" "${dirs[@]}" 2>"$build/fuzz_$t.log"; then
    status=1
    echo "fuzz_$t: CRASH (see $build/fuzz_$t.log, $crashes/)"
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+ *DONE" "$build/fuzz_$t.log" || true
done
exit $status
