#!/usr/bin/env bash
# The demo: set-up, build the `obscura` binary, generate a small synthetic scene (one person walking
# around a pillar, the `demo` preset), reconstruct it with the occluder map on (the default), score
# it against its ground truth (people and occluder), and print where the results are. The last
# line printed is the report's path: open it in a browser (docs/report.md says how to read it).
# Usage: tools/demo.sh [preset] [frames]     (default: the `demo` preset with its own frame count)
# Environment: OBSCURA_BUILD_DIR (default build), OBSCURA_DEMO_DIR (default demo-out), OBSCURA_JOBS.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
preset="${1:-demo}"
frames="${2:-}"
build="${OBSCURA_BUILD_DIR:-build}"
demo="$(realpath -m "${OBSCURA_DEMO_DIR:-demo-out}")"
jobs="${OBSCURA_JOBS:-$(nproc)}"

tools/setup.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$jobs" --target obscura
obscura="$build/apps/obscura"

data="$demo/$preset"
out="$demo/$preset-result"
rm -rf "$data" "$out"
mkdir -p "$demo"
# Wall and CPU time of the demo proper (synth, reconstruct, eval; not the build): the clock, and
# this shell's waited-for children's user + system ticks (/proc/$$/stat fields 16, 17).
children_cpu_s() { awk -v tck="$(getconf CLK_TCK)" '{printf "%.1f", ($16 + $17) / tck}' "/proc/$$/stat"; }
wall0=$(date +%s.%N)
cpu0=$(children_cpu_s)
echo "== obscura synth $preset${frames:+ ($frames frames)}"
"$obscura" synth "$preset" "$data" ${frames:+--frames "$frames"}
echo "== obscura reconstruct (background subtraction, occluder map on)"
"$obscura" reconstruct "$data/scene.yaml" --out "$out" --no-masks --meshes
echo "== obscura eval"
"$obscura" eval "$data" "$out" | tee "$out/eval.txt"
demo_time=$(awk -v a="$wall0" -v b="$(date +%s.%N)" -v c0="$cpu0" -v c1="$(children_cpu_s)" \
  'BEGIN {printf "%.1f s wall, %.1f s CPU (user + system)", b - a, c1 - c0}')
echo
echo "Results:"
echo "  report (look here first):        $out/report/index.html"
echo "  contact sheet:                   $out/report/contact_sheet.png"
echo "  per-frame occupancy (OpenVDB):   $out/frames/NNNNNN/dynamic.vdb"
echo "  meshes (PLY):                    $out/frames/NNNNNN/object_1.ply"
echo "  occluder map (OctoMap, full):    $out/occluder/occluder.ot"
echo "  occluder map (octovis):          $out/occluder/occluder.bt"
echo "  occluder map (OpenVDB):          $out/occluder/occluder.vdb"
echo "  run summary:                     $out/run.json"
echo "  evaluation:                      $out/eval.txt"
echo "  input dataset:                   $data"
echo "  demo time (after the build):     $demo_time"
echo "$out/report/index.html"
