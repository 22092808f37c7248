#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The demo's acceptance (issue 18): eval's reliable occluder on the pillar has precision >= 0.9 and
recall >= 0.5 (of the part the person revealed), and the person is reconstructed (foreground IoU
> 0.4). Reads the fixture's eval.json (`obscura eval --json`). Usage: check_demo_occluder.py EVAL_JSON"""
import json
import sys

ev = json.load(open(sys.argv[1]))
rel = ev["occluder"]["reliable"]
checks = [
    ("reliable occluder precision", rel["precision"], 0.9),
    ("reliable occluder recall (revealed)", rel["recall"], 0.5),
    ("foreground IoU", ev["foreground_iou"], 0.4),
]
failed = False
for name, value, minimum in checks:
    ok = value is not None and value >= minimum
    failed |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {name} = {value} (>= {minimum})")
sys.exit(1 if failed else 0)
