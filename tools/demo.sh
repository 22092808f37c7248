#!/usr/bin/env bash
# The demo: set-up, build the `obscura` binary, generate a small synthetic scene, reconstruct it,
# score it against its ground truth, and print where the results are (the contact sheet first).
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
echo "== obscura reconstruct (background subtraction)"
"$obscura" reconstruct "$data/scene.yaml" --out "$out" --no-masks --meshes
echo "== obscura eval"
"$obscura" eval "$data" "$out" --no-occluder | tee "$out/eval.txt"   # no occluder map yet

echo
echo "Results:"
echo "  contact sheet (look here first): $out/report/contact_sheet.png"
echo "  report:                          $out/report/index.html"
echo "  per-frame occupancy (OpenVDB):   $out/frames/NNNNNN/dynamic.vdb"
echo "  meshes (PLY):                    $out/frames/NNNNNN/object_1.ply"
echo "  run summary:                     $out/run.json"
echo "  evaluation:                      $out/eval.txt"
echo "  input dataset:                   $data"
