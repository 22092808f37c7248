#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Randomized benchmark of issue #21 (docs/synth.md "Randomized benchmark").

For every scene of a seed list (default bench/frozen_seeds.yaml): synthesize it with
`obscura synth <preset> --randomize SEED`, reconstruct the true-silhouette ceiling
(`obscura gt-masks`, masks, --no-occluder) and the default background-subtraction run (and with
`multi_object: true` a --multi-object run), evaluate each, and print per scene and per family
(plaza-like, cluster-like, courtyard-like) the mean and the worst of:
  iou       foreground IoU of the default run
  ceil      foreground IoU of the ceiling
  ratio     iou / ceil (issue #21 acceptance: >= 0.8 plaza/cluster, >= 0.7 courtyard, worst >= 0.6)
  ghost     ghost m^3 per person-frame (ghost_m3_per_frame / mean people in the volume per frame)
  s/frame   per_frame_median_s of the default run; rss_gb its peak RSS
  mo_acc    --multi-object label accuracy on true-object voxels; mo_ghost the ghost ratio
            (multi-object ghost / single-label ghost)
Results also go to <work>/results-<tag>.json (and --json FILE). Extra reconstruct options (the thing
being tested) go after `--`:  tools/bench_randomized.py --work /tmp/rb -- --no-relit
"""
import argparse
import json
import os
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, log):
    t = time.time()
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError("failed (%d): %s (see %s)" % (r.returncode, " ".join(cmd), log))
    return time.time() - t


def eval_json(obscura, data, result, log):
    out = subprocess.run([obscura, "-q", "eval", data, result, "--json", "--no-occluder"], capture_output=True, text=True)
    with open(log, "a") as f:
        f.write(out.stderr)
    if out.returncode != 0:
        raise RuntimeError("eval failed: %s %s: %s" % (data, result, out.stderr[-500:]))
    return json.loads(out.stdout)


def people_per_frame(data):
    gt = json.load(open(os.path.join(data, "gt", "objects.json")))
    counts = [sum(1 for o in f["objects"] if o.get("partly_in_volume")) for f in gt["frames"]]
    return max(1e-9, sum(counts) / max(1, len(counts)))


def scene_dir_name(s):
    return "%s-%d-f%d-x%g-v%g" % (s["preset"], s["seed"], s["frames"], s.get("image_scale", 1), s.get("voxel_size", 0))


def bench_scene(obscura, s, work, extra, resynth, tag, reuse=False):
    data = os.path.join(work, "data", scene_dir_name(s))
    log = os.path.join(work, "logs", scene_dir_name(s) + ".log")
    os.makedirs(os.path.dirname(log), exist_ok=True)
    if resynth or not os.path.exists(os.path.join(data, "scene.yaml")):
        cmd = [obscura, "-q", "synth", s["preset"], data, "--randomize", str(s["seed"]), "--frames", str(s["frames"]),
               "--background-frames", str(s["background_frames"]), "--no-contact-sheet"]
        if "image_scale" in s:
            cmd += ["--image-scale", str(s["image_scale"])]
        if "voxel_size" in s:
            cmd += ["--voxel-size", str(s["voxel_size"])]
        run(cmd, log)
    ceiling = os.path.join(data, "ceiling")
    if not os.path.exists(os.path.join(ceiling, "run.json")):
        run([obscura, "-q", "gt-masks", data], log)
        run([obscura, "-q", "reconstruct", os.path.join(data, "scene_ceiling.yaml"), "--out", ceiling, "--no-report",
             "--no-occluder"], log)
    ceil = eval_json(obscura, data, ceiling, log)
    res = os.path.join(work, "runs", tag, scene_dir_name(s))
    wall = None
    if not (reuse and os.path.exists(os.path.join(res, "run.json"))):
        wall = run([obscura, "-q", "reconstruct", os.path.join(data, "scene.yaml"), "--out", res, "--no-report"] + extra,
                   log)
    ev = eval_json(obscura, data, res, log)
    rj = json.load(open(os.path.join(res, "run.json")))
    ppf = people_per_frame(data)
    row = {
        "preset": s["preset"], "seed": s["seed"],
        "iou": ev["foreground_iou"], "ceil": ceil["foreground_iou"],
        "ratio": ev["foreground_iou"] / ceil["foreground_iou"] if ceil["foreground_iou"] else 0.0,
        "ghost": ev["ghost_m3_per_frame"] / ppf,
        "s_per_frame": rj["timing"]["per_frame_median_s"], "rss_gb": rj["peak_rss_mb"] / 1024.0,
        "total_s": rj["timing"].get("total_s"),
        "wall_s": wall, "people_per_frame": ppf,
        "occluder_voxels_updated_median": (rj.get("occluder") or {}).get("voxels_updated_median"),
    }
    mres = res + "-mo"
    if s.get("multi_object") and not (reuse and not os.path.exists(os.path.join(mres, "run.json"))):
        if not reuse:
            run([obscura, "-q", "reconstruct", os.path.join(data, "scene.yaml"), "--out", mres, "--no-report",
                 "--multi-object"] + extra, log)
        mev = eval_json(obscura, data, mres, log)
        row["mo_acc"] = mev["label_accuracy_on_objects"]
        row["mo_iou"] = mev["foreground_iou"]
        row["mo_ghost"] = mev["ghost_m3_per_frame"] / ev["ghost_m3_per_frame"] if ev["ghost_m3_per_frame"] > 0 else 0.0
        row["mo_id_switches"] = mev["id_switches"]
    return row


# For each figure: is larger better (the worst is then the minimum)?
FIGURES = [("iou", True), ("ceil", True), ("ratio", True), ("ghost", False), ("s_per_frame", False),
           ("rss_gb", False), ("mo_acc", True), ("mo_ghost", False)]


def fmt(v):
    return "   -  " if v is None else ("%6.3f" % v if abs(v) < 100 else "%6.0f" % v)


def summarize(rows):
    lines = ["%-10s %5s " % ("scene", "seed") + " ".join("%8s" % f for f, _ in FIGURES)]
    for r in rows:
        lines.append("%-10s %5d " % (r["preset"], r["seed"]) + " ".join("%8s" % fmt(r.get(f)) for f, _ in FIGURES))
    summary = {}
    for preset in sorted(set(r["preset"] for r in rows), key=lambda p: [r["preset"] for r in rows].index(p)):
        sub = [r for r in rows if r["preset"] == preset]
        summary[preset] = {}
        for tag in ("mean", "worst"):
            vals = []
            for f, larger_better in FIGURES:
                v = [r[f] for r in sub if r.get(f) is not None]
                if not v:
                    vals.append(None)
                    continue
                x = sum(v) / len(v) if tag == "mean" else (min(v) if larger_better else max(v))
                summary[preset].setdefault(f, {})[tag] = x
                vals.append(x)
            lines.append("%-10s %5s " % (preset + "-like", tag) + " ".join("%8s" % fmt(x) for x in vals))
    return "\n".join(lines), summary


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default=os.path.join(ROOT, "bench", "frozen_seeds.yaml"))
    ap.add_argument("--work", default="/tmp/obscura_bench_randomized")
    ap.add_argument("--obscura", default=os.path.join(ROOT, "build", "apps", "obscura"))
    ap.add_argument("--only", default="", help="comma-separated presets to run (default: all)")
    ap.add_argument("--resynth", action="store_true", help="re-render datasets that exist")
    ap.add_argument("--json", default="", help="also write the rows and the summary here")
    ap.add_argument("--reuse", action="store_true",
                    help="only tabulate: evaluate the runs that have a run.json, skip scenes without one")
    ap.add_argument("--tag", default="default", help="names the runs folder <work>/runs/<tag> (datasets are shared)")
    ap.add_argument("extra", nargs="*", help="extra reconstruct options (after --)")
    a = ap.parse_args()
    spec = yaml.safe_load(open(a.seeds))
    defaults = spec.get("defaults", {})
    scenes = [dict(defaults, **s) for s in spec["scenes"]]
    if a.only:
        scenes = [s for s in scenes if s["preset"] in a.only.split(",")]
    os.makedirs(a.work, exist_ok=True)
    rows, t0 = [], time.time()
    for s in scenes:
        t = time.time()
        if a.reuse and not os.path.exists(os.path.join(a.work, "runs", a.tag, scene_dir_name(s), "run.json")):
            print("%s %d: no run in %s, skipped (--reuse)" % (s["preset"], s["seed"], a.tag), flush=True)
            continue
        row = bench_scene(a.obscura, s, a.work, a.extra, a.resynth, a.tag, a.reuse)
        rows.append(row)
        print("%s %d: iou %.3f ceil %.3f ratio %.3f ghost %.4f m3/person-frame, %.2f s/frame, %.2f GB (%.0f s)" %
              (s["preset"], s["seed"], row["iou"], row["ceil"], row["ratio"], row["ghost"], row["s_per_frame"],
               row["rss_gb"], time.time() - t), flush=True)
    table, summary = summarize(rows)
    print(table)
    print("total %.0f s, reconstruct options: %s" % (time.time() - t0, " ".join(a.extra) or "(defaults)"))
    out = {"seeds": a.seeds, "options": a.extra, "rows": rows, "summary": summary}
    with open(os.path.join(a.work, "results-%s.json" % a.tag), "w") as f:
        json.dump(out, f, indent=1)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
