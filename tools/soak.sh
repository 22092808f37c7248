#!/usr/bin/env bash
# Soak test (docs/robustness.md): `obscura reconstruct` over FRAMES frames of the `tiny` preset
# looped (frame f is tiny's frame f % 6, by symlinks), sampling the process's RSS; writes
# OUT/rss.csv (frame, rss_mb, seconds) and OUT/rss.png (RSS every 1000 frames). Old frame folders
# are deleted while it runs, so the disk use stays small.
# Usage: tools/soak.sh [FRAMES=10000] [OUT=/tmp/obscura_soak] [BUILD=build]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
frames="${1:-10000}"
out="${2:-/tmp/obscura_soak}"
obscura="$root/${3:-build}/apps/obscura/obscura"
rm -rf "$out"
mkdir -p "$out"
"$obscura" -q synth tiny "$out/tiny" >/dev/null
loop="$out/loop"
mkdir -p "$loop"
ln -s "$out/tiny/calib" "$loop/calib"
ln -s "$out/tiny/background" "$loop/background"
n=$(ls "$out/tiny/frames/$(ls "$out/tiny/frames" | head -1)" | wc -l)
for cam in $(ls "$out/tiny/frames"); do
  mkdir -p "$loop/frames/$cam"
  for ((f = 0; f < frames; f++)); do
    ln -s "$out/tiny/frames/$cam/$(printf '%06d' $((f % n))).png" "$loop/frames/$cam/$(printf '%06d' "$f").png"
  done
done
grep -v -E '^(frame_range|masks|name):' "$out/tiny/scene.yaml" >"$loop/scene.yaml"
echo "frame_range: [0, $((frames - 1))]" >>"$loop/scene.yaml"
echo "name: tiny-loop" >>"$loop/scene.yaml"

"$obscura" -q reconstruct "$loop/scene.yaml" --out "$out/run" --no-report --checkpoint-every 0 &
pid=$!
start=$(date +%s)
echo "frame,rss_mb,seconds" >"$out/rss.csv"
while kill -0 "$pid" 2>/dev/null; do
  rss_kb=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
  last=$(ls "$out/run/frames" 2>/dev/null | tail -1)
  if [ -n "$last" ]; then
    echo "$((10#$last)),$((rss_kb / 1024)),$(($(date +%s) - start))" >>"$out/rss.csv"
    ls "$out/run/frames" | head -n -3 | while read -r d; do rm -rf "$out/run/frames/$d"; done
  fi
  sleep 1
done
wait "$pid"
/usr/bin/python3 "$root/tools/plot_rss.py" "$out/rss.csv" "$out/rss.png"
grep peak_rss_mb "$out/run/run.json"
echo "soak: $out/rss.csv, $out/rss.png"
