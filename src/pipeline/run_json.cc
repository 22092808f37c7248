// SPDX-License-Identifier: Apache-2.0
/// @file run_json.cc
/// @brief run.json of `obscura reconstruct` (shared/spec/outputs.md), assembled from the run's
///        context after every other output is written (stages.h BuildRunJson).
#include "obscura/appearance/appearance_store.h"
#include "stages.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;
namespace {

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// "parameters": every effective option, the frame range and the evidence source.
nlohmann::json ParametersJson(const RunContext& ctx) {
  nlohmann::json params = ToJson(ctx.options);
  params["frames"] = {ctx.frames.first, ctx.frames.last};
  params["evidence_source"] = ctx.summary.evidence_source;
  return params;
}

nlohmann::json InputsJson(const RunContext& ctx) {
  const Scene& scene = ctx.scene;
  nlohmann::json camera_names = nlohmann::json::array();
  for (const auto& c : scene.cameras) camera_names.push_back(c.name);
  return {{"scene", scene.scene_file.string()},
          {"name", scene.name},
          {"cameras", ctx.n_views},
          {"camera_names", camera_names},
          {"frames", {ctx.frames.first, ctx.frames.last}},
          {"fps", scene.fps},
          {"evidence_source", ctx.summary.evidence_source},
          {"volume",
           {{"min_m", Vec3Json(scene.volume.min_m)},
            {"max_m", Vec3Json(scene.volume.max_m)},
            {"voxel_size_m", scene.volume.voxel_size_m},
            {"dims", {scene.volume.Dims().x(), scene.volume.Dims().y(), scene.volume.Dims().z()}},
            {"voxels", scene.volume.VoxelCount()}}}};
}

nlohmann::json TimingJson(const RunContext& ctx) {
  const ReconstructSummary& summary = ctx.summary;
  return {{"total_s", summary.total_s},
          {"per_frame_median_s", summary.per_frame_median_s},
          {"frames_per_s", summary.frames_per_s},
          {"frame_loop_s", ctx.loop_s},
          {"stages",
           {{"models", summary.stages.models},
            {"read", summary.stages.read},
            {"likelihoods", summary.stages.likelihoods},
            {"hull", summary.stages.hull},
            {"write", summary.stages.write},
            {"occlusion", summary.stages.occlusion},
            {"occluder", summary.stages.occluder},
            {"multi_object", summary.stages.multi_object},
            {"checkpoint", summary.stages.checkpoint},
            {"occluder_output", summary.stages.occluder_output},
            {"report", summary.stages.report}}}};
}

/// "voxels": medians over frames of the hull's storage figures.
nlohmann::json VoxelsJson(const RunContext& ctx) {
  std::vector<long> active, occupied, tiles, leaves;
  std::vector<double> memory_mb;
  for (const auto& r : ctx.records) {
    active.push_back(r.active_voxels);
    occupied.push_back(r.occupied_voxels);
    tiles.push_back(r.active_tiles);
    leaves.push_back(r.leaf_nodes);
    memory_mb.push_back(r.grid_memory_bytes / (1024.0 * 1024.0));
  }
  return {{"active_median", Median(active)},
          {"active_max", active.empty() ? 0 : *std::max_element(active.begin(), active.end())},
          {"occupied_median", Median(occupied)},
          {"tiles_median", Median(tiles)},
          {"leaf_nodes_median", Median(leaves)},
          {"grid_memory_median_mb", Median(memory_mb)},
          {"lattice", ctx.scene.volume.VoxelCount()}};
}

nlohmann::json PerFrameJson(const RunContext& ctx) {
  nlohmann::json per_frame = nlohmann::json::array();
  for (const auto& r : ctx.records)
    per_frame.push_back({{"frame", r.frame},
                         {"seconds", r.seconds()},
                         {"read_s", r.read_s},
                         {"likelihoods_s", r.likelihoods_s},
                         {"hull_s", r.hull_s},
                         {"write_s", r.write_s},
                         {"occlusion_s", r.occlusion_s},
                         {"occluder_s", r.occluder_s},
                         {"multi_object_s", r.multi_object_s},
                         {"occluder_updated", r.occluder_updated},
                         {"occluder_voxels_updated", r.occluder_voxels_updated},
                         {"occluded_views", r.occluded_views},
                         {"labels", r.labels},
                         {"active_voxels", r.active_voxels},
                         {"occupied_voxels", r.occupied_voxels}});
  return per_frame;
}

/// "occluder": map info, update timings (this run's updates) and the volume series.
nlohmann::json OccluderJson(const RunContext& ctx) {
  const OccluderStage& stage = *ctx.occluder;
  const std::vector<OccluderUpdateSummary>& updates = ctx.occluder_updates;
  std::vector<double> total, pool, buffers, evidence, tree;
  std::vector<long> updated;
  long updated_sum = 0;
  for (const auto& u : updates) {
    total.push_back(u.seconds_total);
    pool.push_back(u.seconds_pool);
    buffers.push_back(u.seconds_buffers);
    evidence.push_back(u.seconds_evidence);
    tree.push_back(u.seconds_tree);
    updated.push_back(u.voxels_updated);
    updated_sum += u.voxels_updated;
  }
  nlohmann::json series = nlohmann::json::array();
  for (const auto& s : ctx.occluder_volume)
    series.push_back({{"frame", s.frame}, {"volume_m3", s.volume_m3}, {"reliable_volume_m3", s.reliable_volume_m3}});
  const ReconstructOccluderOptions& o = stage.options();
  nlohmann::json j = {{"use_prior", o.use_prior},
                      {"every", o.every},
                      {"continued_from", o.continue_from.string()},
                      {"updates", updates.size()},
                      {"update_s_median", Median(total)},
                      {"update_s_max", total.empty() ? 0.0 : *std::max_element(total.begin(), total.end())},
                      {"update_stages_s_median",
                       {{"pool", Median(pool)}, {"buffers", Median(buffers)}, {"evidence", Median(evidence)},
                        {"tree", Median(tree)}}},
                      {"voxels_updated_median", Median(updated)},
                      {"voxels_updated_total", updated_sum},
                      {"lattice_voxels", updates.empty() ? 0L : updates.back().lattice_voxels},
                      {"inferable_voxels", updates.empty() ? 0L : updates.back().inferable_voxels},
                      {"volume", series},
                      {"map", ToJson(stage.map().Info(o.thresholds))}};
  nlohmann::json names = nlohmann::json::array();
  for (const auto& f : ctx.summary.occluder_files) names.push_back(f.string());
  j["files"] = names;
  return j;
}

/// "view_miss": what the view-miss estimation of adaptive fusion found (ε per view, the scale λ
/// kept); null without it.
nlohmann::json ViewMissJson(const RunContext& ctx) {
  const ViewMissEstimate* vm = ctx.evidence->ViewMiss();
  if (!vm) return nullptr;
  nlohmann::json views = nlohmann::json::array();
  for (size_t c = 0; c < ctx.scene.cameras.size(); ++c)
    views.push_back({{"camera", ctx.scene.cameras[c].name},
                     {"p_view_miss", vm->p_view_miss.at(c)},
                     {"p_view_miss_em", vm->p_view_miss_em.at(c)},
                     {"support", vm->support.at(c)},
                     {"p_detect", vm->agreement.at(c).DetectionRate()},
                     {"p_false_alarm", vm->agreement.at(c).FalseAlarmRate()},
                     {"mask_sensor_p_detect", ctx.use_masks ? nlohmann::json(ctx.evidence->MaskDetect(static_cast<int>(c)))
                                                            : nlohmann::json(nullptr)}});
  return {{"scale", vm->scale},           {"scale_scores", vm->scale_scores},
          {"iterations", vm->iterations}, {"sample_voxels", vm->sample_voxels},
          {"cell_size_px", vm->cell_size_px}, {"known_occluder_views", vm->known_occluder_views},
          {"views", views}};
}

nlohmann::json ResumeJson(const RunContext& ctx) {
  return {{"resumed_after_frame", ctx.summary.resumed_after_frame},
          {"checkpoint_every", ctx.options.checkpoint_every},
          {"options_hash", ctx.options_hash},
          {"checkpoint_dir", ctx.options.checkpoint_every > 0 ? ctx.checkpoint_dir.string() : std::string()}};
}

/// "background_models" (background path): model file and colour gain figures per camera.
nlohmann::json BackgroundModelsJson(const RunContext& ctx) {
  const ReconstructOptions& options = ctx.options;
  nlohmann::json models = nlohmann::json::object();
  for (size_t c = 0; c < ctx.n_views; ++c) {
    const GainStats& g = ctx.evidence->Gains()[c];
    nlohmann::json m = {{"file", BackgroundModelPath(options.models_dir, ctx.scene.cameras[c].name).string()}};
    if (options.evidence.compensation.enabled)
      m["gain"] = {{"frames", g.frames},
                   {"frames_valid", g.frames_valid},
                   {"min_bgr", g.frames_valid ? nlohmann::json{g.gain_min[0], g.gain_min[1], g.gain_min[2]} : nlohmann::json(nullptr)},
                   {"max_bgr", g.frames_valid ? nlohmann::json{g.gain_max[0], g.gain_max[1], g.gain_max[2]} : nlohmann::json(nullptr)}};
    models[ctx.scene.cameras[c].name] = m;
  }
  return models;
}

nlohmann::json OutputsJson(const RunContext& ctx) {
  const ReconstructSummary& summary = ctx.summary;
  nlohmann::json occluder_files = nlohmann::json::array();
  for (const auto& f : summary.occluder_files) occluder_files.push_back(f.string());
  return {{"frames_dir", (ctx.options.out_dir / "frames").string()},
          {"occluder", occluder_files},
          {"tracks_csv", summary.tracks_csv.string()},
          {"report_index", summary.report_index.string()},
          {"contact_sheet", summary.contact_sheet.string()}};
}

}  // namespace

nlohmann::json BuildRunJson(const RunContext& ctx) {
  nlohmann::json j;
  j["version"] = kOutputContractVersion;
  j["command"] = "reconstruct";
  j["command_line"] = ctx.command_line;
  j["parameters"] = ParametersJson(ctx);
  j["inputs"] = InputsJson(ctx);
  j["timing"] = TimingJson(ctx);
  j["peak_rss_mb"] = ctx.summary.peak_rss_mb;
  j["voxels"] = VoxelsJson(ctx);
  j["per_frame"] = PerFrameJson(ctx);
  if (ctx.occluder) j["occluder"] = OccluderJson(ctx);
  if (ctx.mo_stage) j["multi_object"] = ctx.mo_stage->SummaryJson();
  j["view_miss"] = ViewMissJson(ctx);
  j["resume"] = ResumeJson(ctx);
  if (!ctx.use_masks) j["background_models"] = BackgroundModelsJson(ctx);
  if (ctx.options.report) j["reprojection"] = ctx.reprojection_json;
  j["outputs"] = OutputsJson(ctx);
  j["warnings"] = ctx.summary.warnings;
  return j;
}

}  // namespace obscura::pipeline_internal
