#!/usr/bin/env bash
# ctest fixture `demo` (tests/demo/CMakeLists.txt): the demo's commands (tools/demo.sh without the
# set-up and build) into OUT: synth demo -> reconstruct --no-masks --meshes -> eval (text and JSON).
# Usage: run_demo.sh OBSCURA_BINARY OUT
set -euo pipefail
obscura="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out"
"$obscura" -q synth demo "$out/demo"
"$obscura" -q reconstruct "$out/demo/scene.yaml" --out "$out/result" --no-masks --meshes
"$obscura" -q eval "$out/demo" "$out/result" --json > "$out/eval.json"
echo "demo run in $out: report $out/result/report/index.html"
