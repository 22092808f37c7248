#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""--json on every command that reports something (ctest cli_json): on the `tiny` preset, runs
synth, info, reconstruct, eval, gt-masks, occluder info / export / merge with --json and checks that
stdout is exactly one JSON object with the keys a script would read. Usage: cli_json_test.py OBSCURA WORKDIR"""
import json
import shutil
import subprocess
import sys
from pathlib import Path

obscura, work = sys.argv[1], Path(sys.argv[2])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
failures = []


def run(args, keys):
    p = subprocess.run([obscura, "-q", *args, "--json"], capture_output=True, text=True)
    name = " ".join(args[:2])
    if p.returncode != 0:
        failures.append(f"{name}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
        return {}
    try:
        doc = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        failures.append(f"{name}: stdout is not JSON ({e}): {p.stdout[:200]!r}")
        return {}
    missing = [k for k in keys if k not in doc]
    if missing:
        failures.append(f"{name}: keys {missing} missing")
    print(f"ok {name}" if not missing else f"-- {name}")
    return doc


d, r = str(work / "tiny"), str(work / "result")
run(["synth", "tiny", d], ["frames", "cameras", "images_written"])
run(["info", d + "/scene.yaml"], ["cameras"])
run(["reconstruct", d + "/scene.yaml", "--out", r, "--no-masks", "--frames", "0:2"], ["command", "timing", "parameters"])
run(["eval", d, r, "--frames", "0:2"], ["foreground_iou", "occluder"])
run(["gt-masks", d, "--out", str(work / "masks")], ["masks_written", "ceiling_scene"])
ot = r + "/occluder/occluder.ot"
run(["occluder", "info", ot], ["frames_accumulated", "reliable_volume_m3"])
run(["occluder", "export", ot, str(work / "map.bt")], ["output", "voxels"])
# merge needs disjoint frame ranges: a second run over frames 3..5.
subprocess.run([obscura, "-q", "reconstruct", d + "/scene.yaml", "--out", str(work / "result2"), "--no-masks",
                "--frames", "3:5", "--no-report"], check=True, capture_output=True)
run(["occluder", "merge", ot, str(work / "result2/occluder/occluder.ot"), str(work / "merged.ot")],
    ["output", "frames", "voxels"])
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
