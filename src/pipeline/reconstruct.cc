// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct.cc
/// @brief The frame loop of `obscura reconstruct` (see reconstruct.h): a TBB pipeline of
///        read -> likelihoods + hull -> write, then the report and run.json.
#include "obscura/pipeline/reconstruct.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <openvdb/tools/Composite.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "obscura/core/atomic_file.h"
#include "obscura/core/coverage.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/progress.h"
#include "checkpoint.h"
#include "pipeline_errors.h"
#include "obscura/multiobject/tracks_csv.h"
#include "obscura/occluder/foreground_share.h"
#include "obscura/pipeline/frame_selection.h"
#include "obscura/pipeline/report.h"
#include "obscura/volume/dynamic_vdb.h"
#include "obscura/volume/label_grid.h"
#include "occluder_stage.h"
#include "occluder_voxel_prior.h"
#include "unoccluded_views.h"
#include "view_evidence.h"

namespace obscura {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pipeline_internal::Checkpoint;
using pipeline_internal::CheckpointMapName;
using pipeline_internal::CheckpointMultiObjectStateName;
using pipeline_internal::DifferingKeys;
using pipeline_internal::GainStats;
using pipeline_internal::OccluderFrameUpdate;
using pipeline_internal::OccluderStage;
using pipeline_internal::OptionsHash;
using pipeline_internal::PipelineErrors;
using pipeline_internal::ReadCheckpoint;
using pipeline_internal::ResumeRelevantParameters;
using pipeline_internal::ViewEvidence;
using pipeline_internal::WriteCheckpoint;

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
  double time_s = 0;
  bool keep_for_report = false;
  bool update_occluder = false;
  std::vector<cv::Mat> inputs;          // masks (masks path) or BGR frames (background path)
  std::vector<cv::Mat> images;          // BGR frames (report frames, background path, multi-object)
  std::vector<cv::Mat> evidence;        // log 𝒫_1 - log 𝒫_∅ per view
  std::vector<cv::Mat> log_background;  // log L_∅ per view (multi-object)
  std::vector<cv::Mat> share;           // foreground share m per view (occluder update frames)
  HullResult hull;
  // With the occluder prior: the frame's hull without it, the occluder update's P_G (eqs. 2-11 take
  // the occlusion-free dynamic probability; the prior-shaped hull would feed its own errors back).
  openvdb::FloatGrid::ConstPtr occlusion_free_p_object;
  openvdb::FloatGrid::ConstPtr p_dynamic;  // p(G) the occluder update reads (3a -> 3b)
  double occlusion_free_hull_s = 0;  // added to the record's hull_s
  bool hull_done = false;
  DynamicFrameGrids grids;  // what dynamic.vdb gets
  std::vector<multiobject::TrackRecord> tracks;
  OccluderUpdateSummary occluder_update;
  std::optional<OccluderVolumeSample> occluder_volume;
  std::string checkpoint_map;  // map file saved after this frame (checkpoint frames)
  std::string checkpoint_multi_object;  // multi-object state folder saved after this frame
  double checkpoint_s = 0;
  FrameRecord record;
};

/// p(G = 1 | I) over every dynamic label, Σ_k p_object_k + p_unknown (the labels are exclusive),
/// with `like`'s transform; the input of the occluder update in multi-object runs.
openvdb::FloatGrid::Ptr SumOfPosteriors(const DynamicFrameGrids& grids, const openvdb::FloatGrid& like) {
  openvdb::FloatGrid::Ptr sum = openvdb::FloatGrid::create(0.0f);
  sum->setTransform(like.transform().copy());
  auto add = [&](const openvdb::FloatGrid::Ptr& g) {
    if (!g) return;
    openvdb::FloatGrid::Ptr copy = g->deepCopy();
    openvdb::tools::compSum(*sum, *copy);
  };
  for (const auto& g : grids.p_object) add(g);
  add(grids.p_unknown);
  return sum;
}

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// run.json "occluder": map info, update timings (this run's updates) and the volume series.
nlohmann::json OccluderJson(const OccluderStage& stage, const std::vector<OccluderUpdateSummary>& updates,
                            const std::vector<OccluderVolumeSample>& volume,
                            const std::vector<fs::path>& files) {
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
  for (const auto& s : volume)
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
  for (const auto& f : files) names.push_back(f.string());
  j["files"] = names;
  return j;
}

}  // namespace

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
  options.multi_object.label_threshold = options.label_threshold;
  std::string error;
  if (!options.Check(&error)) throw UsageError("reconstruct: " + error);
  const FrameRange frames = options.frames.value_or(scene.frame_range);
  ValidateFrameRange(scene, frames);
  CheckEveryCameraSeesTheVolume(scene.cameras, scene.volume,
                                scene.calibration_file.string() + " (volume of " + scene.scene_file.string() + ")");
  CheckResourceBudget(scene, {options.max_frames_in_flight + (options.report ? options.report_frames : 0) + 1,
                              options.hull.dense, options.occluder.enabled, options.occluder.map.resolution_m,
                              options.occluder.map.max_map_mb},
                      options.budget);
  const bool use_masks = options.use_masks && scene.masks.has_value();
  if (!use_masks && !scene.background)
    throw InputError(scene.scene_file.string() + (scene.masks ? ": masks disabled and no 'background' key"
                                                              : ": neither 'masks' nor 'background' given") +
                     ": silhouettes need one of them");
  FrameSource(scene, scene.frames, "frames", FrameSource::Kind::kColor).CheckPresent(frames.first, frames.last);
  if (use_masks) FrameSource(scene, *scene.masks, "masks", FrameSource::Kind::kMask).CheckPresent(frames.first, frames.last);
  const bool multi_object = options.multi_object.enabled;
  if (multi_object && !scene.background)
    throw UsageError("reconstruct: --multi-object needs the scene's 'background' (" + scene.scene_file.string() +
                     " has masks only): the label inference compares every pixel's colour with the "
                     "background model (log L_0 per view) and with each person's colour model, which "
                     "binary masks cannot provide");
  if (options.models_dir.empty()) options.models_dir = options.out_dir / "models";
  const size_t n_views = scene.cameras.size();
  ReconstructSummary summary;
  summary.frames = frames;
  summary.evidence_source = use_masks ? "masks" : "background";
  bool occluder_on = options.occluder.enabled;
  if (occluder_on && n_views > static_cast<size_t>(OccluderMap::kMaxViews)) {
    const std::string w = "occluder inference disabled: " + std::to_string(n_views) +
                          " cameras, the occluder map holds at most " + std::to_string(OccluderMap::kMaxViews);
    spdlog::warn("{}", w);
    summary.warnings.push_back(w);
    occluder_on = false;
  }
  options.occluder.enabled = occluder_on;
  openvdb::initialize();

  // Checkpoints and --resume (checkpoint.h): the options a resumed run must share.
  const fs::path checkpoint_dir = options.out_dir / "checkpoint";
  const nlohmann::json resume_parameters = ResumeRelevantParameters(options, scene, frames);
  const std::string options_hash = OptionsHash(resume_parameters);
  int first_frame = frames.first;
  std::optional<Checkpoint> resumed;
  if (options.resume) {
    resumed = ReadCheckpoint(checkpoint_dir);
    if (!resumed)
      throw UsageError("reconstruct --resume: no checkpoint in " + checkpoint_dir.string() +
                       " (run without --resume to start from the first frame)");
    pipeline_internal::CheckResumable(*resumed, resume_parameters, options_hash, frames, checkpoint_dir);
    first_frame = resumed->last_frame + 1;
    summary.resumed_after_frame = resumed->last_frame;
  }
  const FrameRange run_frames{first_frame, frames.last};  // may be empty (resumed after the last)
  const int run_count = std::max(0, run_frames.last - run_frames.first + 1);

  // The occluder map: new, continued from --occluder-map, or the checkpoint's.
  std::unique_ptr<OccluderStage> occluder;
  if (occluder_on) {
    std::string source = "new occluder map";
    std::optional<OccluderMap> map;
    if (resumed && !resumed->occluder_map.empty()) {
      source = (checkpoint_dir / resumed->occluder_map).string();
      map.emplace(OccluderMap::Load(checkpoint_dir / resumed->occluder_map));
    } else if (!options.occluder.continue_from.empty()) {
      source = options.occluder.continue_from.string();
      map.emplace(OccluderMap::Load(options.occluder.continue_from));
    } else {
      map.emplace(options.occluder.map, static_cast<int>(n_views));
    }
    occluder = std::make_unique<OccluderStage>(scene, options.occluder, std::move(*map), source);
    if (!occluder->budget_warning().empty()) summary.warnings.push_back(occluder->budget_warning());
    if (run_count > 0) occluder->CheckNoOverlap(run_frames);
  }
  fs::create_directories(options.out_dir);
  if (!options.resume) fs::remove_all(checkpoint_dir);  // a stale checkpoint must not be resumed
  if (options.checkpoint_every > 0) fs::create_directories(checkpoint_dir);

  // Background models (once): learned from the background frames or loaded from the cache.
  const auto t_models = Clock::now();
  // Adaptive fusion with the occluder prior: the view-miss estimate counts only the misses that the
  // map the run starts from does not explain (view_miss_estimation.h, `known`). That map is
  // --occluder-map's, or none for a new map; on --resume it is reloaded, not the checkpoint's, so the
  // resumed run estimates the same ε.
  std::vector<ViewOcclusion> known_occlusion;
  if (occluder && options.occluder.use_prior && !use_masks && options.evidence.estimate_view_miss &&
      options.evidence.sensor.fusion == ViewFusion::kRobust) {
    double occlusion_s = 0;
    if (!resumed) known_occlusion = occluder->Occlusion(&occlusion_s);
    else if (!options.occluder.continue_from.empty())
      known_occlusion = BuildViewOcclusion(OccluderMap::Load(options.occluder.continue_from), scene.cameras,
                                           options.occluder.prior);
  }
  ViewEvidence evidence(scene, use_masks, options.models_dir, options.evidence, options.appearance, multi_object,
                        known_occlusion);
  known_occlusion.clear();
  std::unique_ptr<MultiObjectStage> mo_stage;
  if (multi_object) {
    // One appearance store configuration for the evidence and the stage, so both reuse the same
    // cached colour models instead of relearning them under other options.
    MultiObjectStageOptions stage_options = options.multi_object;
    stage_options.store = options.appearance;
    mo_stage = std::make_unique<MultiObjectStage>(scene, scene.cameras, scene.volume, stage_options,
                                                  options.models_dir);
    if (resumed) {  // the tracker after the checkpointed frame (labels, colour models, priors)
      if (resumed->multi_object_state.empty())
        throw InputError((checkpoint_dir / "checkpoint.json").string() +
                         ": the checkpointed run has no multi-object state");
      mo_stage->LoadState(checkpoint_dir / resumed->multi_object_state);
    }
  }
  summary.stages.models = Since(t_models);

  const FrameSource color_frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  std::unique_ptr<FrameSource> mask_frames;
  if (use_masks) mask_frames = std::make_unique<FrameSource>(scene, *scene.masks, "masks", FrameSource::Kind::kMask);
  std::vector<int> report_frames;
  if (options.report && run_count > 0)
    report_frames = ReportFrames(FrameRange{run_frames.first, run_frames.last}, options.report_frames);
  std::vector<std::shared_ptr<FrameWork>> kept;  // report frames
  std::vector<FrameRecord> records;
  std::vector<multiobject::TrackRecord> tracks;
  if (resumed && mo_stage && fs::exists(options.out_dir / "tracks.csv"))  // the rows up to the checkpoint
    for (const multiobject::TrackRecord& row : multiobject::ReadTracksCsv(options.out_dir / "tracks.csv"))
      if (row.frame <= resumed->last_frame) tracks.push_back(row);
  std::vector<OccluderVolumeSample> occluder_volume = resumed ? resumed->occluder_volume : std::vector<OccluderVolumeSample>{};
  std::vector<OccluderUpdateSummary> occluder_updates;
  const bool occlusion_prior = occluder_on && options.occluder.use_prior;
  // The hull depends on the previous frame only through the occluder prior; otherwise it runs in
  // the parallel stage, several frames at once.
  const bool hull_in_parallel = !occlusion_prior;
  auto is_checkpoint = [&](int frame) {
    return options.checkpoint_every > 0 && (frame + 1) % options.checkpoint_every == 0;
  };

  spdlog::info("reconstruct: {} frames {}..{}, {} views, silhouettes from {}, {} hull, {:.3f} m voxels, occluder {}{}{}",
               run_count, run_frames.first, run_frames.last, n_views, summary.evidence_source,
               options.hull.dense ? "dense" : "sparse", scene.volume.voxel_size_m,
               occluder_on ? (occlusion_prior ? "on" : "on (no prior)") : "off",
               multi_object ? ", multi-object" : "",
               resumed ? ", resumed after frame " + std::to_string(resumed->last_frame) : std::string());
  ProgressBar progress("reconstruct", run_count);
  int next_frame = run_frames.first;
  const auto t_loop = Clock::now();
  auto hull_of = [&](FrameWork& w, const std::vector<ViewOcclusion>& occlusion) {
    const auto t0 = Clock::now();
    // Eq. (24): logit p(G=1|I) = logit p(G=1) + Σ_i evidence_i(x_i), coarse-to-fine; with known
    // occluders each view's term is the Sect. 3.1.6 mixture behind them.
    w.hull = occlusion.empty()
                 ? ComputeProbabilisticHull(scene.cameras, w.evidence, scene.volume, options.hull)
                 : ComputeProbabilisticHull(scene.cameras, w.evidence, scene.volume, options.hull, occlusion);
    w.hull_done = true;
    w.record.hull_s = Since(t0);
    if (!w.keep_for_report) w.evidence.clear();
  };
  // Algorithm 1's occluder update of one frame, then the map after it for a checkpoint that is
  // committed once the frame is on disk.
  auto update_occluder = [&](FrameWork& w) {
    if (w.update_occluder) {
      const OccluderFrameUpdate u = occluder->Update(*w.p_dynamic, w.share, w.frame);
      w.record.occluder_s = u.seconds;
      w.record.occluder_updated = true;
      w.record.occluder_voxels_updated = u.summary.voxels_updated;
      w.occluder_update = u.summary;
      w.occluder_volume = u.volume;
      w.share.clear();
    }
    if (occluder && is_checkpoint(w.frame)) {
      const auto t0 = Clock::now();
      w.checkpoint_map = CheckpointMapName(w.frame);
      occluder->map().Save(checkpoint_dir / w.checkpoint_map);
      w.checkpoint_s += Since(t0);
    }
  };
  PipelineErrors errors;  // an exception in a filter must not cancel the frames in flight
  if (run_count > 0)
  tbb::parallel_pipeline(
      static_cast<size_t>(options.max_frames_in_flight),
      // 1. read (serial, in frame order).
      tbb::make_filter<void, std::shared_ptr<FrameWork>>(
          tbb::filter_mode::serial_in_order,
          errors.Source([&](tbb::flow_control& fc) -> std::shared_ptr<FrameWork> {
            if (next_frame > run_frames.last) {
              fc.stop();
              return nullptr;
            }
            auto w = std::make_shared<FrameWork>();
            w->frame = next_frame++;
            w->time_s = scene.TimeOfFrame(w->frame);
            w->record.frame = w->frame;
            w->keep_for_report = std::binary_search(report_frames.begin(), report_frames.end(), w->frame);
            w->update_occluder = occluder && occluder->UpdatesFrame(w->frame);
            const auto t0 = Clock::now();
            w->inputs.resize(n_views);
            if (w->keep_for_report || !use_masks || multi_object) w->images.resize(n_views);
            // Image patterns decode in parallel; a video stream serializes inside FrameSource.
            tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
              const int c = static_cast<int>(v);
              if (!w->images.empty()) w->images[v] = color_frames.Read(c, w->frame);
              w->inputs[v] = use_masks ? mask_frames->Read(c, w->frame) : w->images[v];
            });
            w->record.read_s = Since(t0);
            return w;
          })) &
          // 2. likelihoods (parallel): evidence maps, log L_0 (multi-object), foreground shares
          //    (occluder update); the hull too when it needs no temporal state.
          tbb::make_filter<std::shared_ptr<FrameWork>, std::shared_ptr<FrameWork>>(
              tbb::filter_mode::parallel,
              errors.Stage<std::shared_ptr<FrameWork>>([&](std::shared_ptr<FrameWork> w) {
                const auto t0 = Clock::now();
                w->evidence.resize(n_views);
                if (multi_object) w->log_background.resize(n_views);
                if (w->update_occluder) w->share.resize(n_views);
                tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
                  const int c = static_cast<int>(v);
                  w->evidence[v] = multi_object
                                       ? evidence.ComputeWithBackground(c, w->inputs[v], w->images[v], &w->log_background[v])
                                       : evidence.Compute(c, w->inputs[v]);
                  // m = L_1 / (L_0 + L_1) of the occluder model (foreground_share.h).
                  if (w->update_occluder)
                    w->share[v] = use_masks ? ForegroundShareFromMask(w->inputs[v])
                                            : ForegroundShareFromEvidence(evidence.IndependentEvidence(c, w->evidence[v]),
                                                                          options.evidence.sensor.p_detect);
                });
                if (!w->keep_for_report) w->inputs.clear();
                if (!w->keep_for_report && !multi_object) w->images.clear();
                w->record.likelihoods_s = Since(t0);
                if (hull_in_parallel) hull_of(*w, {});
                else if (w->update_occluder && !multi_object) {
                  const auto th = Clock::now();
                  w->occlusion_free_p_object =
                      ComputeProbabilisticHull(scene.cameras, w->evidence, scene.volume, options.hull).p_object;
                  w->occlusion_free_hull_s = Since(th);
                }
                return w;
              })) &
          // 3a. inference (serial, in frame order): occluder-aware hull with the map after the
          //     previous frame, then the multi-object stage (Algorithm 1); with the prior also the
          //     occluder update, which 3b does otherwise.
          tbb::make_filter<std::shared_ptr<FrameWork>, std::shared_ptr<FrameWork>>(
              tbb::filter_mode::serial_in_order,
              errors.Stage<std::shared_ptr<FrameWork>>([&](std::shared_ptr<FrameWork> w) {
                if (!w->hull_done) {
                  double occlusion_s = 0;
                  const std::vector<ViewOcclusion>& occlusion = occluder->Occlusion(&occlusion_s);
                  w->record.occlusion_s = occlusion_s;
                  for (const ViewOcclusion& v : occlusion) w->record.occluded_views += v.Empty() ? 0 : 1;
                  hull_of(*w, occlusion);
                  // Sect. 3.1.6 beyond the views' terms: X itself may be a reliable occluder voxel
                  // (p(O) p(G | O)), and a view hidden by the occluder does not see X (min_views).
                  const auto t_prior = Clock::now();
                  ApplyOccluderVoxelPrior(occluder->map(), options.occluder.prior, options.hull.p_object_prior,
                                          options.hull.p_min_stored, w->hull.p_object.get());
                  RestrictToUnoccludedViews(scene.cameras, occlusion, options.hull.min_views, w->hull.p_object.get());
                  w->record.hull_s += Since(t_prior) + w->occlusion_free_hull_s;
                }
                w->grids.frame = w->frame;
                w->grids.time_s = w->time_s;
                openvdb::FloatGrid::ConstPtr p_dynamic = w->hull.p_object;
                if (mo_stage) {
                  const auto t0 = Clock::now();
                  MultiObjectStageFrame f =
                      mo_stage->Process(w->frame, w->time_s, w->images, w->log_background, w->hull.p_object);
                  w->grids = std::move(f.grids);
                  w->grids.frame = w->frame;
                  w->grids.time_s = w->time_s;
                  w->tracks = std::move(f.tracks);
                  w->record.multi_object_s = Since(t0);
                  w->log_background.clear();
                  if (!w->keep_for_report) w->images.clear();
                  // The occluder update sees every dynamic label: p(G) = Σ_k p_k + p_U.
                  p_dynamic = SumOfPosteriors(w->grids, *w->hull.p_object);
                } else {
                  w->grids.p_object = {w->hull.p_object};
                }
                // The occluder update sees the occlusion-free hull when the prior shaped this one.
                if (w->update_occluder && w->occlusion_free_p_object) p_dynamic = std::move(w->occlusion_free_p_object);
                w->p_dynamic = std::move(p_dynamic);
                // With the prior, the next frame's hull reads the map after this frame: update here.
                if (occlusion_prior) update_occluder(*w);
                if (mo_stage && is_checkpoint(w->frame)) {
                  const auto t0 = Clock::now();
                  w->checkpoint_multi_object = CheckpointMultiObjectStateName(w->frame);
                  mo_stage->SaveState(checkpoint_dir / w->checkpoint_multi_object);
                  w->checkpoint_s += Since(t0);
                }
                return w;
              })) &
          // 3b. occluder update (serial, in frame order). Without the prior no frame's hull reads
          //     the map, so frame t's update overlaps frame t + 1's inference (3a).
          tbb::make_filter<std::shared_ptr<FrameWork>, std::shared_ptr<FrameWork>>(
              tbb::filter_mode::serial_in_order,
              errors.Stage<std::shared_ptr<FrameWork>>([&](std::shared_ptr<FrameWork> w) {
                if (!occlusion_prior) update_occluder(*w);
                w->p_dynamic.reset();
                return w;
              })) &
          // 4. write (serial, in frame order).
          tbb::make_filter<std::shared_ptr<FrameWork>, void>(
              tbb::filter_mode::serial_in_order, errors.Stage<std::shared_ptr<FrameWork>>([&](std::shared_ptr<FrameWork> w) {
                const auto t0 = Clock::now();
                const fs::path dir = options.out_dir / "frames" / FrameDirName(w->frame);
                DynamicFrameGrids& grids = w->grids;
                // One label (part A): no unidentified label U, so p_unknown is written empty.
                if (!grids.label) {
                  std::vector<openvdb::FloatGrid::ConstPtr> objects(grids.p_object.begin(), grids.p_object.end());
                  grids.label = BuildLabelGrid(objects, grids.p_unknown, options.label_threshold);
                }
                WriteDynamicVdb(dir / "dynamic.vdb", grids, scene.volume.voxel_size_m);
                if (options.meshes)
                  for (size_t k = 0; k < grids.p_object.size(); ++k)
                    if (grids.p_object[k])
                      WriteIsoSurfacePly(dir / ("object_" + std::to_string(k + 1) + ".ply"), *grids.p_object[k],
                                         options.mesh);
                FrameRecord& r = w->record;
                r.write_s = Since(t0);
                r.active_voxels = w->hull.stats.active_voxels;
                r.active_tiles = w->hull.stats.active_tiles;
                r.leaf_nodes = w->hull.stats.leaf_nodes;
                r.grid_memory_bytes = w->hull.stats.memory_bytes;
                r.occupied_voxels = static_cast<long>(grids.label->activeVoxelCount());
                r.labels = static_cast<int>(grids.p_object.size());
                records.push_back(r);
                tracks.insert(tracks.end(), w->tracks.begin(), w->tracks.end());
                if (w->occluder_volume) {
                  occluder_volume.push_back(*w->occluder_volume);
                  occluder_updates.push_back(w->occluder_update);
                }
                if (is_checkpoint(w->frame)) {
                  // Every frame <= w->frame is on disk now: commit the checkpoint.
                  const auto tc = Clock::now();
                  if (mo_stage) multiobject::WriteTracksCsv(options.out_dir / "tracks.csv", tracks);
                  Checkpoint c;
                  c.last_frame = w->frame;
                  c.options_hash = options_hash;
                  c.parameters = resume_parameters;
                  c.occluder_map = w->checkpoint_map;
                  c.multi_object_state = w->checkpoint_multi_object;
                  c.occluder_volume = occluder_volume;
                  WriteCheckpoint(checkpoint_dir, c);
                  summary.stages.checkpoint += w->checkpoint_s + Since(tc);
                }
                if (w->keep_for_report) kept.push_back(w);
                else w->hull = HullResult{};
                progress.Tick();
              })));
  errors.RethrowIfAny();
  const double loop_s = Since(t_loop);
  progress.Finish();

  // occluder/occluder.{ot,bt,vdb}: the map after the last frame (atomically).
  if (occluder) {
    const auto t0 = Clock::now();
    summary.occluder_files = occluder->WriteOutputs(options.out_dir);
    summary.stages.occluder_output = Since(t0);
  }
  if (mo_stage) {
    summary.tracks_csv = options.out_dir / "tracks.csv";
    multiobject::WriteTracksCsv(summary.tracks_csv, tracks);
  }

  summary.per_frame = records;
  std::vector<double> seconds;
  std::vector<long> active, occupied, tiles, leaves;
  std::vector<double> memory_mb;
  for (const auto& r : records) {
    summary.stages.read += r.read_s;
    summary.stages.likelihoods += r.likelihoods_s;
    summary.stages.hull += r.hull_s;
    summary.stages.write += r.write_s;
    summary.stages.occlusion += r.occlusion_s;
    summary.stages.occluder += r.occluder_s;
    summary.stages.multi_object += r.multi_object_s;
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
        // The reference silhouette: the given mask, or the sensor's pixel-wise decision: the
        // independent evidence log 𝒫_1 - log 𝒫_∅ > 0, undoing whatever fusion rule (constant or
        // per-pixel ε) shaped the map.
        f.reference[v] = use_masks ? cv::Mat(w->inputs[v] >= 128)
                                   : cv::Mat(evidence.IndependentEvidence(static_cast<int>(v), w->evidence[v]) > 0.0f);
      }
      f.p_object = w->hull.p_object;
      if (mo_stage) f.label = w->grids.label;
      report.frames.push_back(std::move(f));
    }
    report.volume = scene.volume;
    if (occluder) report.occluder = &occluder->map();
    report.occluder_volume = occluder_volume;
    report.tracks = tracks;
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
                   {"occlusion", summary.stages.occlusion},
                   {"occluder", summary.stages.occluder},
                   {"multi_object", summary.stages.multi_object},
                   {"checkpoint", summary.stages.checkpoint},
                   {"occluder_output", summary.stages.occluder_output},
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
                         {"occlusion_s", r.occlusion_s},
                         {"occluder_s", r.occluder_s},
                         {"multi_object_s", r.multi_object_s},
                         {"occluder_updated", r.occluder_updated},
                         {"occluder_voxels_updated", r.occluder_voxels_updated},
                         {"occluded_views", r.occluded_views},
                         {"labels", r.labels},
                         {"active_voxels", r.active_voxels},
                         {"occupied_voxels", r.occupied_voxels}});
  j["per_frame"] = per_frame;
  if (occluder) j["occluder"] = OccluderJson(*occluder, occluder_updates, occluder_volume, summary.occluder_files);
  if (mo_stage) j["multi_object"] = mo_stage->SummaryJson();
  // Adaptive fusion: what the view-miss estimation found (ε per view, the scale λ kept).
  if (const ViewMissEstimate* vm = evidence.ViewMiss()) {
    nlohmann::json views = nlohmann::json::array();
    for (size_t c = 0; c < scene.cameras.size(); ++c)
      views.push_back({{"camera", scene.cameras[c].name},
                       {"p_view_miss", vm->p_view_miss.at(c)},
                       {"p_view_miss_em", vm->p_view_miss_em.at(c)},
                       {"support", vm->support.at(c)}});
    j["view_miss"] = {{"scale", vm->scale},           {"scale_scores", vm->scale_scores},
                      {"iterations", vm->iterations}, {"sample_voxels", vm->sample_voxels},
                      {"cell_size_px", vm->cell_size_px}, {"known_occluder_views", vm->known_occluder_views},
                      {"views", views}};
  } else {
    j["view_miss"] = nullptr;
  }
  j["resume"] = {{"resumed_after_frame", summary.resumed_after_frame},
                 {"checkpoint_every", options.checkpoint_every},
                 {"options_hash", options_hash},
                 {"checkpoint_dir", options.checkpoint_every > 0 ? checkpoint_dir.string() : std::string()}};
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
  nlohmann::json occluder_files = nlohmann::json::array();
  for (const auto& f : summary.occluder_files) occluder_files.push_back(f.string());
  j["outputs"] = {{"frames_dir", (options.out_dir / "frames").string()},
                  {"occluder", occluder_files},
                  {"tracks_csv", summary.tracks_csv.string()},
                  {"report_index", summary.report_index.string()},
                  {"contact_sheet", summary.contact_sheet.string()}};
  j["warnings"] = summary.warnings;
  summary.run_json = options.out_dir / "run.json";
  WriteTextFileAtomically(summary.run_json, j.dump(2) + "\n");
  summary.json = std::move(j);
  return summary;
}

}  // namespace obscura
