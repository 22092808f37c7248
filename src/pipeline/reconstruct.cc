// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct.cc
/// @brief The frame loop of `obscura reconstruct` (see reconstruct.h): a TBB pipeline of
///        read -> likelihoods + hull -> write, then the report and run.json.
#include "obscura/pipeline/reconstruct.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/progress.h"
#include "obscura/pipeline/frame_selection.h"
#include "obscura/pipeline/report.h"
#include "obscura/volume/dynamic_vdb.h"
#include "obscura/volume/label_grid.h"
#include "view_evidence.h"

namespace obscura {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pipeline_internal::GainStats;
using pipeline_internal::ViewEvidence;

namespace {

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <typename T>
double Median(std::vector<T> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? static_cast<double>(v[n / 2]) : 0.5 * (static_cast<double>(v[n / 2 - 1]) + v[n / 2]);
}

std::string FrameDirName(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", frame);
  return buf;
}

/// Frames shown in the report: `count` evenly spaced over the range, first and last included.
std::vector<int> ReportFrames(const FrameRange& r, int count) {
  std::vector<int> out;
  const int n = std::min(count, r.Count());
  for (int i = 0; i < n; ++i) {
    const int f = n == 1 ? r.first + r.Count() / 2
                         : r.first + static_cast<int>(std::lround(double(i) * (r.Count() - 1) / (n - 1)));
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

/// One frame in flight through the pipeline.
struct FrameWork {
  int frame = 0;
  bool keep_for_report = false;
  std::vector<cv::Mat> inputs;   // masks (masks path) or BGR frames (background path)
  std::vector<cv::Mat> images;   // BGR frames for the report (report frames only)
  std::vector<cv::Mat> evidence;
  HullResult hull;
  FrameRecord record;
};

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

bool ReconstructOptions::Check(std::string* error) const {
  if (out_dir.empty()) {
    *error = "out_dir is required";
    return false;
  }
  if (!(label_threshold > 0 && label_threshold < 1)) {
    *error = "label_threshold must be in (0, 1), got " + std::to_string(label_threshold);
    return false;
  }
  if (max_frames_in_flight < 1) {
    *error = "max_frames_in_flight must be >= 1, got " + std::to_string(max_frames_in_flight);
    return false;
  }
  if (report_frames < 1) {
    *error = "report_frames must be >= 1, got " + std::to_string(report_frames);
    return false;
  }
  if (report_thumbnail_width < 32) {
    *error = "report_thumbnail_width must be >= 32, got " + std::to_string(report_thumbnail_width);
    return false;
  }
  if (std::abs(hull.p_object_prior - evidence.sensor.p_object_prior) > 1e-12) {
    *error = "hull.p_object_prior (" + std::to_string(hull.p_object_prior) +
             ") and evidence.sensor.p_object_prior (" + std::to_string(evidence.sensor.p_object_prior) +
             ") must be equal: they are the same prior p(G = 1) of eq. (24)";
    return false;
  }
  std::string sub;
  if (!mesh.Check(&sub)) {
    *error = "mesh: " + sub;
    return false;
  }
  if (!evidence.Check(&sub)) {
    *error = "evidence: " + sub;
    return false;
  }
  if (!appearance.Check(&sub)) {
    *error = "appearance: " + sub;
    return false;
  }
  if (!hull.Check(&sub)) {
    *error = "hull: " + sub;
    return false;
  }
  return true;
}

nlohmann::json ToJson(const ReconstructOptions& o) {
  nlohmann::json j;
  j["out_dir"] = o.out_dir.string();
  j["frames"] = o.frames ? nlohmann::json{o.frames->first, o.frames->last} : nlohmann::json(nullptr);
  j["use_masks"] = o.use_masks;
  j["models_dir"] = o.models_dir.string();
  j["meshes"] = o.meshes;
  j["mesh"] = {{"isovalue", o.mesh.isovalue}, {"adaptivity", o.mesh.adaptivity}, {"binary", o.mesh.binary}};
  j["label_threshold"] = o.label_threshold;
  j["max_frames_in_flight"] = o.max_frames_in_flight;
  j["report"] = o.report;
  j["report_frames"] = o.report_frames;
  j["report_thumbnail_width"] = o.report_thumbnail_width;
  const SilhouetteSensorOptions& sensor = o.evidence.sensor;
  const ColorCompensationOptions& color = o.evidence.compensation;
  j["evidence"] = {{"sensor",
                    {{"p_detect", sensor.p_detect},
                     {"p_object_prior", sensor.p_object_prior},
                     {"fusion", ToString(sensor.fusion)}}},
                   {"uniform_weight", o.evidence.uniform_weight},
                   {"compensation",
                    {{"enabled", color.enabled},
                     {"iterations", color.iterations},
                     {"inlier_mahalanobis", color.inlier_mahalanobis},
                     {"min_level", color.min_level},
                     {"max_level", color.max_level},
                     {"min_gain", color.min_gain},
                     {"max_gain", color.max_gain},
                     {"min_inlier_fraction", color.min_inlier_fraction},
                     {"sample_stride", color.sample_stride}}}};
  const ColorGmmOptions& gmm = o.appearance.gmm;
  j["appearance"] = {{"reuse", o.appearance.reuse},
                     {"background",
                      {{"variance_floor", o.appearance.background.variance_floor},
                       {"min_frames", o.appearance.background.min_frames},
                       {"frame_stride", o.appearance.background.frame_stride}}},
                     {"gmm",
                      {{"components", gmm.components},
                       {"covariance_floor", gmm.covariance_floor},
                       {"max_iterations", gmm.max_iterations},
                       {"epsilon", gmm.epsilon},
                       {"max_training_samples", gmm.max_training_samples},
                       {"min_samples_per_component", gmm.min_samples_per_component},
                       {"lut_bins", gmm.lut_bins},
                       {"seed", gmm.seed}}}};
  j["hull"] = {{"dense", o.hull.dense},
               {"coarsest_voxel_size_m", o.hull.coarsest_voxel_size_m},
               {"p_object_prior", o.hull.p_object_prior},
               {"logit_offset", o.hull.logit_offset},
               {"min_views", o.hull.min_views},
               {"p_min_stored", o.hull.p_min_stored},
               {"p_uncertain_low", o.hull.p_uncertain_low},
               {"p_uncertain_high", o.hull.p_uncertain_high},
               {"max_tile_error_p", o.hull.max_tile_error_p},
               {"threaded", o.hull.threaded}};
  return j;
}

double PeakRssMb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: KiB
}

ReconstructSummary RunReconstruction(const Scene& scene, const ReconstructOptions& options_in,
                                     const std::string& command_line) {
  const auto t_start = Clock::now();
  ReconstructOptions options = options_in;
  // The fusion rule of the sensor fixes the hull's prior term (silhouette_sensor.h ViewFusion).
  options.hull.logit_offset = options.evidence.sensor.PriorLogitOffset();
  std::string error;
  if (!options.Check(&error)) throw UsageError("reconstruct: " + error);
  const FrameRange frames = options.frames.value_or(scene.frame_range);
  ValidateFrameRange(scene, frames);
  const bool use_masks = options.use_masks && scene.masks.has_value();
  if (!use_masks && !scene.background)
    throw InputError(scene.scene_file.string() + (scene.masks ? ": masks disabled and no 'background' key"
                                                              : ": neither 'masks' nor 'background' given") +
                     ": silhouettes need one of them");
  if (options.models_dir.empty()) options.models_dir = options.out_dir / "models";
  openvdb::initialize();

  ReconstructSummary summary;
  summary.frames = frames;
  summary.evidence_source = use_masks ? "masks" : "background";
  fs::create_directories(options.out_dir);

  // Background models (once): learned from the background frames or loaded from the cache.
  const auto t_models = Clock::now();
  ViewEvidence evidence(scene, use_masks, options.models_dir, options.evidence, options.appearance);
  summary.stages.models = Since(t_models);

  const size_t n_views = scene.cameras.size();
  const FrameSource color_frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  std::unique_ptr<FrameSource> mask_frames;
  if (use_masks) mask_frames = std::make_unique<FrameSource>(scene, *scene.masks, "masks", FrameSource::Kind::kMask);
  const std::vector<int> report_frames = options.report ? ReportFrames(frames, options.report_frames) : std::vector<int>{};
  std::vector<std::shared_ptr<FrameWork>> kept;  // report frames
  std::vector<FrameRecord> records;

  spdlog::info("reconstruct: {} frames {}..{}, {} views, silhouettes from {}, {} hull, {:.3f} m voxels",
               frames.Count(), frames.first, frames.last, n_views, summary.evidence_source,
               options.hull.dense ? "dense" : "sparse", scene.volume.voxel_size_m);
  ProgressBar progress("reconstruct", frames.Count());
  int next_frame = frames.first;
  const auto t_loop = Clock::now();
  tbb::parallel_pipeline(
      static_cast<size_t>(options.max_frames_in_flight),
      tbb::make_filter<void, std::shared_ptr<FrameWork>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<FrameWork> {
            if (next_frame > frames.last) {
              fc.stop();
              return nullptr;
            }
            auto w = std::make_shared<FrameWork>();
            w->frame = next_frame++;
            w->record.frame = w->frame;
            w->keep_for_report = std::binary_search(report_frames.begin(), report_frames.end(), w->frame);
            const auto t0 = Clock::now();
            w->inputs.resize(n_views);
            if (w->keep_for_report || !use_masks) w->images.resize(n_views);
            // Image patterns decode in parallel; a video stream serializes inside FrameSource.
            tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
              const int c = static_cast<int>(v);
              if (!w->images.empty()) w->images[v] = color_frames.Read(c, w->frame);
              w->inputs[v] = use_masks ? mask_frames->Read(c, w->frame) : w->images[v];
            });
            if (!w->keep_for_report && !use_masks) w->images.clear();
            w->record.read_s = Since(t0);
            return w;
          }) &
          tbb::make_filter<std::shared_ptr<FrameWork>, std::shared_ptr<FrameWork>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<FrameWork> w) {
                auto t0 = Clock::now();
                w->evidence.resize(n_views);
                tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
                  w->evidence[v] = evidence.Compute(static_cast<int>(v), w->inputs[v]);
                });
                if (!w->keep_for_report) w->inputs.clear();
                w->record.likelihoods_s = Since(t0);
                t0 = Clock::now();
                // Eq. (24): logit p(G=1|I) = logit p(G=1) + Σ_i evidence_i(x_i), coarse-to-fine.
                w->hull = ComputeProbabilisticHull(scene.cameras, w->evidence, scene.volume, options.hull);
                if (!w->keep_for_report) w->evidence.clear();
                w->record.hull_s = Since(t0);
                return w;
              }) &
          tbb::make_filter<std::shared_ptr<FrameWork>, void>(
              tbb::filter_mode::serial_in_order, [&](std::shared_ptr<FrameWork> w) {
                const auto t0 = Clock::now();
                const fs::path dir = options.out_dir / "frames" / FrameDirName(w->frame);
                DynamicFrameGrids grids;
                grids.frame = w->frame;
                grids.time_s = scene.TimeOfFrame(w->frame);
                grids.p_object = {w->hull.p_object};
                // One label (part A): no unidentified label U, so p_unknown is written empty.
                grids.label = BuildLabelGrid({w->hull.p_object}, nullptr, options.label_threshold);
                WriteDynamicVdb(dir / "dynamic.vdb", grids, scene.volume.voxel_size_m);
                if (options.meshes) WriteIsoSurfacePly(dir / "object_1.ply", *w->hull.p_object, options.mesh);
                FrameRecord& r = w->record;
                r.write_s = Since(t0);
                r.active_voxels = w->hull.stats.active_voxels;
                r.active_tiles = w->hull.stats.active_tiles;
                r.leaf_nodes = w->hull.stats.leaf_nodes;
                r.grid_memory_bytes = w->hull.stats.memory_bytes;
                r.occupied_voxels = static_cast<long>(grids.label->activeVoxelCount());
                records.push_back(r);
                if (w->keep_for_report) kept.push_back(w);
                progress.Tick();
              }));
  const double loop_s = Since(t_loop);
  progress.Finish();

  summary.per_frame = records;
  std::vector<double> seconds;
  std::vector<long> active, occupied, tiles, leaves;
  std::vector<double> memory_mb;
  for (const auto& r : records) {
    summary.stages.read += r.read_s;
    summary.stages.likelihoods += r.likelihoods_s;
    summary.stages.hull += r.hull_s;
    summary.stages.write += r.write_s;
    seconds.push_back(r.seconds());
    active.push_back(r.active_voxels);
    occupied.push_back(r.occupied_voxels);
    tiles.push_back(r.active_tiles);
    leaves.push_back(r.leaf_nodes);
    memory_mb.push_back(r.grid_memory_bytes / (1024.0 * 1024.0));
  }
  summary.per_frame_median_s = Median(seconds);
  summary.frames_per_s = loop_s > 0 ? records.size() / loop_s : 0;
  for (size_t c = 0; c < evidence.Gains().size() && !use_masks && options.evidence.compensation.enabled; ++c) {
    const GainStats& g = evidence.Gains()[c];
    if (g.frames > 0 && g.frames_valid < g.frames) {
      const std::string w = "camera '" + scene.cameras[c].name + "': colour gain not trusted in " +
                            std::to_string(g.frames - g.frames_valid) + " of " + std::to_string(g.frames) +
                            " frames (identity gain used)";
      spdlog::warn("{}", w);
      summary.warnings.push_back(w);
    }
  }

  // Report: reprojection of the report frames on the camera images.
  nlohmann::json reprojection_json = nlohmann::json::object();
  if (options.report) {
    const auto t0 = Clock::now();
    ReportInput report;
    report.title = scene.name.empty() ? scene.scene_file.string() : scene.name;
    report.reference = use_masks ? "masks" : "evidence";
    for (const auto& c : scene.cameras) report.camera_names.push_back(c.name);
    for (const auto& w : kept) {
      ReportFrame f;
      f.frame = w->frame;
      f.images = w->images;
      f.reference.resize(n_views);
      for (size_t v = 0; v < n_views; ++v) {
        // The reference silhouette: the given mask, or the sensor's pixel-wise decision evidence > 0.
        f.reference[v] = use_masks ? cv::Mat(w->inputs[v] >= 128) : cv::Mat(w->evidence[v] > 0.0f);
      }
      f.p_object = w->hull.p_object;
      report.frames.push_back(std::move(f));
    }
    ReportOptions report_options;
    report_options.sheet.thumbnail_width = options.report_thumbnail_width;
    report_options.threshold = static_cast<float>(options.label_threshold);
    const ReportResult rr = WriteReport(options.out_dir / "report", scene.cameras, report, report_options);
    summary.contact_sheet = rr.contact_sheet;
    summary.report_index = rr.index_html;
    summary.reprojection_reference = report.reference;
    summary.reprojection = rr.reprojection;
    summary.stages.report = Since(t0);
    reprojection_json["reference"] = report.reference;
    reprojection_json["threshold"] = options.label_threshold;
    nlohmann::json per_frame = nlohmann::json::array();
    std::vector<std::vector<double>> by_view(n_views);
    for (const auto& rec : rr.reprojection) {
      nlohmann::json iou, coverage;
      for (size_t v = 0; v < n_views; ++v) {
        iou[scene.cameras[v].name] = rec.iou_per_view[v];
        coverage[scene.cameras[v].name] = rec.coverage_per_view[v];
        by_view[v].push_back(rec.iou_per_view[v]);
      }
      per_frame.push_back({{"frame", rec.frame}, {"iou", iou}, {"coverage", coverage}});
    }
    reprojection_json["frames"] = per_frame;
    nlohmann::json mean = nlohmann::json::object();
    for (size_t v = 0; v < n_views; ++v) {
      double s = 0;
      for (double x : by_view[v]) s += x;
      mean[scene.cameras[v].name] = by_view[v].empty() ? 0.0 : s / by_view[v].size();
    }
    reprojection_json["iou_mean_per_view"] = mean;
  }
  kept.clear();

  summary.total_s = Since(t_start);
  summary.peak_rss_mb = PeakRssMb();

  // run.json, written last and atomically (outputs.md).
  nlohmann::json j;
  j["version"] = kOutputContractVersion;
  j["command"] = "reconstruct";
  j["command_line"] = command_line;
  nlohmann::json params = ToJson(options);
  params["frames"] = {frames.first, frames.last};
  params["evidence_source"] = summary.evidence_source;
  j["parameters"] = params;
  nlohmann::json camera_names = nlohmann::json::array();
  for (const auto& c : scene.cameras) camera_names.push_back(c.name);
  j["inputs"] = {{"scene", scene.scene_file.string()},
                 {"name", scene.name},
                 {"cameras", n_views},
                 {"camera_names", camera_names},
                 {"frames", {frames.first, frames.last}},
                 {"fps", scene.fps},
                 {"evidence_source", summary.evidence_source},
                 {"volume",
                  {{"min_m", Vec3Json(scene.volume.min_m)},
                   {"max_m", Vec3Json(scene.volume.max_m)},
                   {"voxel_size_m", scene.volume.voxel_size_m},
                   {"dims", {scene.volume.Dims().x(), scene.volume.Dims().y(), scene.volume.Dims().z()}},
                   {"voxels", scene.volume.VoxelCount()}}}};
  j["timing"] = {{"total_s", summary.total_s},
                 {"per_frame_median_s", summary.per_frame_median_s},
                 {"frames_per_s", summary.frames_per_s},
                 {"frame_loop_s", loop_s},
                 {"stages",
                  {{"models", summary.stages.models},
                   {"read", summary.stages.read},
                   {"likelihoods", summary.stages.likelihoods},
                   {"hull", summary.stages.hull},
                   {"write", summary.stages.write},
                   {"report", summary.stages.report}}}};
  j["peak_rss_mb"] = summary.peak_rss_mb;
  j["voxels"] = {{"active_median", Median(active)},
                 {"active_max", active.empty() ? 0 : *std::max_element(active.begin(), active.end())},
                 {"occupied_median", Median(occupied)},
                 {"tiles_median", Median(tiles)},
                 {"leaf_nodes_median", Median(leaves)},
                 {"grid_memory_median_mb", Median(memory_mb)},
                 {"lattice", scene.volume.VoxelCount()}};
  nlohmann::json per_frame = nlohmann::json::array();
  for (const auto& r : records)
    per_frame.push_back({{"frame", r.frame},
                         {"seconds", r.seconds()},
                         {"read_s", r.read_s},
                         {"likelihoods_s", r.likelihoods_s},
                         {"hull_s", r.hull_s},
                         {"write_s", r.write_s},
                         {"active_voxels", r.active_voxels},
                         {"occupied_voxels", r.occupied_voxels}});
  j["per_frame"] = per_frame;
  if (!use_masks) {
    nlohmann::json models = nlohmann::json::object();
    for (size_t c = 0; c < n_views; ++c) {
      const GainStats& g = evidence.Gains()[c];
      nlohmann::json m = {{"file", BackgroundModelPath(options.models_dir, scene.cameras[c].name).string()}};
      if (options.evidence.compensation.enabled)
        m["gain"] = {{"frames", g.frames},
                     {"frames_valid", g.frames_valid},
                     {"min_bgr", g.frames_valid ? nlohmann::json{g.gain_min[0], g.gain_min[1], g.gain_min[2]} : nlohmann::json(nullptr)},
                     {"max_bgr", g.frames_valid ? nlohmann::json{g.gain_max[0], g.gain_max[1], g.gain_max[2]} : nlohmann::json(nullptr)}};
      models[scene.cameras[c].name] = m;
    }
    j["background_models"] = models;
  }
  if (options.report) j["reprojection"] = reprojection_json;
  j["outputs"] = {{"frames_dir", (options.out_dir / "frames").string()},
                  {"report_index", summary.report_index.string()},
                  {"contact_sheet", summary.contact_sheet.string()}};
  j["warnings"] = summary.warnings;
  summary.run_json = options.out_dir / "run.json";
  WriteTextFileAtomically(summary.run_json, j.dump(2) + "\n");
  summary.json = std::move(j);
  return summary;
}

}  // namespace obscura
