#!/usr/bin/env bash
# The demo: set-up, build the `obscura` binary, generate a small synthetic scene (it has a static
# occluder), reconstruct it with the occluder map on (the default), score it against its ground
# truth (people and occluder), and print where the results are (the contact sheet first).
# Usage: tools/demo.sh [preset] [frames]     (default: single-pillar, 6 frames)
# Environment: OBSCURA_BUILD_DIR (default build), OBSCURA_DEMO_DIR (default demo-out), OBSCURA_JOBS.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
preset="${1:-single-pillar}"
frames="${2:-6}"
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
echo "== obscura synth $preset ($frames frames)"
"$obscura" synth "$preset" "$data" --frames "$frames"
echo "== obscura reconstruct (background subtraction, occluder map on)"
"$obscura" reconstruct "$data/scene.yaml" --out "$out" --no-masks --meshes
echo "== obscura eval"
"$obscura" eval "$data" "$out" | tee "$out/eval.txt"

echo
echo "Results:"
echo "  contact sheet (look here first): $out/report/contact_sheet.png"
echo "  report:                          $out/report/index.html"
echo "  per-frame occupancy (OpenVDB):   $out/frames/NNNNNN/dynamic.vdb"
echo "  meshes (PLY):                    $out/frames/NNNNNN/object_1.ply"
echo "  occluder map (OctoMap, full):    $out/occluder/occluder.ot"
echo "  occluder map (octovis):          $out/occluder/occluder.bt"
echo "  occluder map (OpenVDB):          $out/occluder/occluder.vdb"
echo "  run summary:                     $out/run.json"
echo "  evaluation:                      $out/eval.txt"
echo "  input dataset:                   $data"
