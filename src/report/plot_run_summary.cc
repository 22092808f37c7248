// SPDX-License-Identifier: Apache-2.0
/// @file plot_run_summary.cc
/// @brief The summary section of report/index.html (see plot_run_summary.h).
#include "obscura/report/plot_run_summary.h"

#include "obscura/core/atomic_file.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

fs::path WriteScript(const fs::path& report_dir, const std::string& file, const std::string& global,
                     const nlohmann::json& doc) {
  const fs::path path = report_dir / file;
  // Invalid UTF-8 (a path, say) is replaced rather than thrown on: the summary is informative.
  WriteTextFileAtomically(path, "window." + global + " = " +
                                    doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ";\n");
  return path;
}

// The renderer: plain DOM, no library. Every table is built from the documents' keys that exist,
// so a run without an occluder or without tracks simply has fewer rows.
constexpr const char* kRenderer = R"JS(<script>
(function () {
  'use strict';
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const k in (attrs || {})) e.setAttribute(k, attrs[k]);
    for (const c of (children || [])) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
    return e;
  }
  function fmt(v, digits) {
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toFixed(digits === undefined ? 3 : digits);
    if (v === null || v === undefined) return 'n/a';
    if (Array.isArray(v)) return v.map(x => fmt(x, digits)).join(', ');
    return String(v);
  }
  function span(r) {  // [first, last] -> "first to last (n frames)"
    return Array.isArray(r) && r.length === 2 ? r[0] + ' to ' + r[1] + ' (' + (r[1] - r[0] + 1) + ' frames)' : fmt(r);
  }
  function table(rows, head) {
    const t = el('table');
    if (head) t.append(el('tr', {}, head.map(h => el('th', {}, [h]))));
    for (const r of rows) t.append(el('tr', {}, r.map((c, i) => el(i ? 'td' : 'th', {}, [c]))));
    return t;
  }
  function flatten(obj, prefix, out) {
    for (const k in obj) {
      const v = obj[k], key = prefix ? prefix + '.' + k : k;
      if (v && typeof v === 'object' && !Array.isArray(v)) flatten(v, key, out);
      else out.push([key, fmt(v, 4)]);
    }
    return out;
  }
  const box = document.getElementById('run-summary');
  const run = window.OBSCURA_RUN;
  if (!box) return;
  if (!run) { box.append(el('p', {}, ['No run summary (run_summary.js) next to this page.'])); return; }
  const inp = run.inputs || {}, vol = inp.volume || {};
  box.append(el('h2', {}, ['Summary']));
  box.append(table([
    ['scene', fmt(inp.scene) + (inp.name ? ' (' + inp.name + ')' : '')],
    ['cameras', fmt(inp.cameras) + ': ' + fmt(inp.camera_names)],
    ['frames', span(inp.frames) + ' at ' + fmt(inp.fps) + ' fps'],
    ['silhouettes from', inp.evidence_source === 'masks' ? 'the given masks' : 'background subtraction'],
    ['volume', 'from ' + fmt(vol.min_m, 2) + ' to ' + fmt(vol.max_m, 2) + ' m, voxel ' + fmt(vol.voxel_size_m) +
               ' m (' + fmt(vol.dims) + ' = ' + fmt(vol.voxels) + ' voxels)'],
    ['command', fmt(run.command_line)],
  ]));
  const w = run.warnings || [];
  box.append(el('h3', {}, ['Warnings']));
  if (w.length) box.append(el('ul', { class: 'warnings' }, w.map(x => el('li', {}, [x]))));
  else box.append(el('p', {}, ['None.']));
  const tm = run.timing || {}, st = tm.stages || {};
  box.append(el('h3', {}, ['Time']));
  box.append(el('p', {}, ['Total ' + fmt(tm.total_s, 2) + ' s; frame loop ' + fmt(tm.frame_loop_s, 2) + ' s (' +
                          fmt(tm.frames_per_s, 2) + ' frames/s, median frame latency ' + fmt(tm.per_frame_median_s, 3) +
                          ' s); peak memory ' + fmt(run.peak_rss_mb, 0) + ' MiB. Seconds per stage, summed over ' +
                          'frames (stages of different frames overlap in the pipeline):']));
  const max = Math.max(1e-9, ...Object.values(st));
  box.append(table(Object.keys(st).map(k => [k, fmt(st[k], 3),
    el('span', { class: 'bar', style: 'width:' + Math.round(300 * st[k] / max) + 'px' })]), ['stage', 's', '']));
  if (run.occluder && run.occluder.map) {
    const m = run.occluder.map;
    box.append(el('h3', {}, ['Occluder map']));
    box.append(table([
      ['resolution', fmt(m.resolution_m) + ' m'],
      ['frames accumulated', fmt(m.frames_accumulated)],
      ['occupied (p(O) > 0.5)', fmt(m.occupied_volume_m3, 4) + ' m³'],
      ['reliable (also R > 0.8)', fmt(m.reliable_volume_m3, 4) + ' m³'],
      ['inferred free', fmt(m.free_volume_m3, 4) + ' m³'],
    ]));
  }
  const params = el('details', {}, [el('summary', {}, ['Effective parameters (every value this run used)'])]);
  params.append(table(flatten(run.parameters || {}, '', [])));
  box.append(params);
  const ev = window.OBSCURA_EVAL;
  if (ev) {
    box.append(el('h3', {}, ['Against ground truth (obscura eval)']));
    const rows = [['foreground IoU (mean over frames)', fmt(ev.foreground_iou)], ['frames scored', span(ev.frames)]];
    if (ev.objects_true !== undefined) rows.push(['people matched', fmt(ev.objects_matched) + ' of ' + fmt(ev.objects_true)]);
    if (ev.label_precision !== undefined) rows.push(['label precision', fmt(ev.label_precision)]);
    if (ev.ghost_m3_per_frame !== undefined) rows.push(['ghost volume per frame', fmt(ev.ghost_m3_per_frame, 4) + ' m³']);
    const oc = ev.occluder;
    if (oc && oc.reliable) {
      rows.push(['true occluder / revealed by people', fmt(oc.truth_m3, 3) + ' / ' + fmt(oc.revealed_m3, 3) + ' m³']);
      rows.push(['reliable occluder: precision', fmt(oc.reliable.precision)]);
      rows.push(['reliable occluder: recall (revealed part)', fmt(oc.reliable.recall)]);
      if (oc.raw) rows.push(['raw occluder: precision / recall', fmt(oc.raw.precision) + ' / ' + fmt(oc.raw.recall)]);
    }
    box.append(table(rows));
    const ew = ev.warnings || [];
    if (ew.length) box.append(el('ul', { class: 'warnings' }, ew.map(x => el('li', {}, [x]))));
  } else {
    box.append(el('p', {}, ['No ground-truth scores: run `obscura eval DATASET RESULT` to add them to this page.']));
  }
})();
</script>
)JS";

}  // namespace

fs::path WriteRunSummary(const fs::path& report_dir, const nlohmann::json& run_json) {
  // A new run invalidates an earlier run's scores; `obscura eval` writes them again. (Always
  // present, so index.html never asks for a missing file, which a browser logs as an error.)
  WriteScript(report_dir, "eval_summary.js", "OBSCURA_EVAL", nullptr);
  return WriteScript(report_dir, "run_summary.js", "OBSCURA_RUN", run_json);
}

fs::path WriteEvalSummary(const fs::path& report_dir, const nlohmann::json& eval_json) {
  return WriteScript(report_dir, "eval_summary.js", "OBSCURA_EVAL", eval_json);
}

std::string RunSummaryHtml() {
  return std::string(
             "<p class=\"intro\">What this page shows: several calibrated cameras watched a scene. In every "
             "image, pixels that differ from the empty scene (or the given masks) are evidence of a person; a "
             "3D voxel is called occupied when the views agree (a probabilistic visual hull). Static objects "
             "(a pillar, a wall) hide people from some cameras: when a person vanishes in one view while the "
             "others still see them, the space between that camera and the person gains evidence of an "
             "occluder, and the <b>occluder map</b> accumulates this over time (Guan, Franco &amp; Pollefeys, "
             "IJCV 2010). Below: the run's summary, a 3D view you can turn, the camera views with the "
             "reconstruction drawn on them, and the occluder map. docs/report.md explains every figure.</p>\n"
             "<div id=\"run-summary\"></div>\n<script src=\"run_summary.js\"></script>\n"
                     "<script src=\"eval_summary.js\"></script>\n") +
         kRenderer;
}

std::string RunSummaryCss() {
  return "#run-summary table td,#run-summary table th{text-align:left}.bar{display:inline-block;height:10px;"
         "background:#4a90d9}.warnings li{color:#f0b040}details{margin:8px 0}.swatch{display:inline-block;width:12px;"
         "height:12px;margin-right:4px;vertical-align:middle}td.occluded{background:#203040}.intro{max-width:75em}";
}

}  // namespace obscura
