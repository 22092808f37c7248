// SPDX-License-Identifier: Apache-2.0
/// @file stage_report.cc
/// @brief Report stage of RunReconstruction (stages.h): report/ (report/report.h) from the kept
///        report frames, and run.json's "reprojection" object from its IoU records.
#include "obscura/report/report.h"
#include "stages.h"

namespace obscura::pipeline_internal {
namespace {

/// Report: reprojection of the report frames on the camera images.
ReportInput BuildReportInput(const RunContext& ctx) {
  const Scene& scene = ctx.scene;
  ReportInput report;
  report.title = scene.name.empty() ? scene.scene_file.string() : scene.name;
  report.reference = ctx.use_masks ? "masks" : "evidence";
  for (const auto& c : scene.cameras) report.camera_names.push_back(c.name);
  for (const auto& w : ctx.kept) {
    ReportFrame f;
    f.frame = w->frame;
    f.images = w->images;
    f.reference.resize(ctx.n_views);
    for (size_t v = 0; v < ctx.n_views; ++v) {
      // The reference silhouette: the given mask, or the sensor's pixel-wise decision: the
      // independent evidence log 𝒫_1 - log 𝒫_∅ > 0, undoing whatever fusion rule (constant or
      // per-pixel ε) shaped the map.
      f.reference[v] = ctx.use_masks
                           ? cv::Mat(w->inputs[v] >= 128)
                           : cv::Mat(ctx.evidence->IndependentEvidence(static_cast<int>(v), w->evidence[v]) > 0.0f);
    }
    f.p_object = w->hull.p_object;
    if (ctx.mo_stage) f.label = w->grids.label;
    report.frames.push_back(std::move(f));
  }
  report.volume = scene.volume;
  if (ctx.occluder) report.occluder = &ctx.occluder->map();
  report.occluder_volume = ctx.occluder_volume;
  report.tracks = ctx.tracks;
  report.scene3d = ctx.scene3d.get();
  if (ctx.mo_stage) report.unknown_volume = ctx.scene3d->UnknownVolume();  // U's curve of Fig. 14
  return report;
}

/// run.json "reprojection": per frame and view IoU and coverage, and the mean IoU per view.
nlohmann::json ReprojectionJson(const RunContext& ctx, const std::string& reference,
                                const std::vector<ReprojectionRecord>& records) {
  const std::vector<Camera>& cameras = ctx.scene.cameras;
  nlohmann::json j = nlohmann::json::object();
  j["reference"] = reference;
  j["threshold"] = ctx.options.label_threshold;
  nlohmann::json per_frame = nlohmann::json::array();
  std::vector<std::vector<double>> by_view(ctx.n_views);
  for (const auto& rec : records) {
    nlohmann::json iou, coverage, iou_visible, occluded;
    for (size_t v = 0; v < ctx.n_views; ++v) {
      iou[cameras[v].name] = rec.iou_per_view[v];
      iou_visible[cameras[v].name] = rec.iou_visible_per_view[v];
      occluded[cameras[v].name] = rec.occluded_fraction_per_view[v];
      coverage[cameras[v].name] = rec.coverage_per_view[v];
      by_view[v].push_back(rec.iou_per_view[v]);
    }
    per_frame.push_back({{"frame", rec.frame}, {"iou", iou}, {"coverage", coverage}, {"iou_visible", iou_visible},
                         {"occluded_fraction", occluded}});
  }
  j["frames"] = per_frame;
  nlohmann::json mean = nlohmann::json::object();
  for (size_t v = 0; v < ctx.n_views; ++v) {
    double s = 0;
    for (double x : by_view[v]) s += x;
    mean[cameras[v].name] = by_view[v].empty() ? 0.0 : s / by_view[v].size();
  }
  j["iou_mean_per_view"] = mean;
  return j;
}

}  // namespace

void WriteRunReport(RunContext& ctx) {
  if (ctx.options.report) {
    const auto t0 = Clock::now();
    const ReportInput report = BuildReportInput(ctx);
    ReportOptions report_options;
    report_options.sheet.thumbnail_width = ctx.options.report_thumbnail_width;
    report_options.threshold = static_cast<float>(ctx.options.label_threshold);
    const ReportResult rr = WriteReport(ctx.options.out_dir / "report", ctx.scene.cameras, report, report_options);
    ReconstructSummary& summary = ctx.summary;
    summary.contact_sheet = rr.contact_sheet;
    summary.report_index = rr.index_html;
    summary.reprojection_reference = report.reference;
    summary.reprojection = rr.reprojection;
    summary.stages.report = Since(t0);
    ctx.reprojection_json = ReprojectionJson(ctx, report.reference, rr.reprojection);
  }
  ctx.kept.clear();
}

}  // namespace obscura::pipeline_internal
