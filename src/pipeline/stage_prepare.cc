// SPDX-License-Identifier: Apache-2.0
/// @file stage_prepare.cc
/// @brief Prepare / resume stage of RunReconstruction (stages.h): effective options, --resume,
///        the occluder map, background models and the multi-object stage, the input streams.
#include <spdlog/spdlog.h>

#include <cmath>

#include "obscura/core/coverage.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/pipeline/frame_selection.h"
#include "stages.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;
namespace {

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

/// Effective options and the checks on options and data that need no output yet.
void EffectiveOptions(RunContext& ctx, const ReconstructOptions& options_in) {
  const Scene& scene = ctx.scene;
  ReconstructOptions& options = ctx.options;
  options = options_in;
  // The fusion rule of the sensor fixes the hull's prior term (silhouette_sensor.h ViewFusion).
  options.hull.logit_offset = options.evidence.sensor.PriorLogitOffset();
  options.multi_object.label_threshold = options.label_threshold;
  CheckOptions(options, "reconstruct");
  ctx.frames = options.frames.value_or(scene.frame_range);
  ValidateFrameRange(scene, ctx.frames);
  CheckEveryCameraSeesTheVolume(scene.cameras, scene.volume,
                                scene.calibration_file.string() + " (volume of " + scene.scene_file.string() + ")");
  // The job's worst case against --memory-budget / --max-voxels, before anything is allocated.
  CheckResourceBudget(scene, {options.max_frames_in_flight + (options.report ? options.report_frames : 0) + 1,
                              options.hull.dense, options.occluder.enabled, options.occluder.map.resolution_m,
                              options.occluder.map.max_map_mb},
                      options.budget);
  ctx.use_masks = options.use_masks && scene.masks.has_value();
  if (!ctx.use_masks && !scene.background)
    throw InputError(scene.scene_file.string() + (scene.masks ? ": masks disabled and no 'background' key"
                                                              : ": neither 'masks' nor 'background' given") +
                     ": silhouettes need one of them");
  // Every frame of the range exists, checked before the first output is written.
  FrameSource(scene, scene.frames, "frames", FrameSource::Kind::kColor).CheckPresent(ctx.frames.first, ctx.frames.last);
  if (ctx.use_masks)
    FrameSource(scene, *scene.masks, "masks", FrameSource::Kind::kMask).CheckPresent(ctx.frames.first, ctx.frames.last);
  ctx.multi_object = options.multi_object.enabled;
  if (ctx.multi_object && !scene.background)
    throw UsageError("reconstruct: --multi-object needs the scene's 'background' (" + scene.scene_file.string() +
                     " has masks only): the label inference compares every pixel's colour with the "
                     "background model (log L_0 per view) and with each person's colour model, which "
                     "binary masks cannot provide");
  if (options.models_dir.empty()) options.models_dir = options.out_dir / "models";
  ctx.n_views = scene.cameras.size();
  ctx.summary.frames = ctx.frames;
  ctx.summary.evidence_source = ctx.use_masks ? "masks" : "background";
  ctx.occluder_on = options.occluder.enabled;
  if (ctx.occluder_on && ctx.n_views > static_cast<size_t>(OccluderMap::kMaxViews)) {
    const std::string w = "occluder inference disabled: " + std::to_string(ctx.n_views) +
                          " cameras, the occluder map holds at most " + std::to_string(OccluderMap::kMaxViews);
    spdlog::warn("{}", w);
    ctx.summary.warnings.push_back(w);
    ctx.occluder_on = false;
  }
  options.occluder.enabled = ctx.occluder_on;
}

/// --resume: the checkpoint to continue after, and the frames this run processes.
void Resume(RunContext& ctx) {
  ctx.checkpoint_dir = ctx.options.out_dir / "checkpoint";
  ctx.resume_parameters = ResumeRelevantParameters(ctx.options, ctx.scene, ctx.frames);
  ctx.options_hash = OptionsHash(ctx.resume_parameters);
  int first_frame = ctx.frames.first;
  if (ctx.options.resume) {
    ctx.resumed = ReadCheckpoint(ctx.checkpoint_dir);
    if (!ctx.resumed)
      throw UsageError("reconstruct --resume: no checkpoint in " + ctx.checkpoint_dir.string() +
                       " (run without --resume to start from the first frame)");
    CheckResumable(*ctx.resumed, ctx.resume_parameters, ctx.options_hash, ctx.frames, ctx.checkpoint_dir);
    first_frame = ctx.resumed->last_frame + 1;
    ctx.summary.resumed_after_frame = ctx.resumed->last_frame;
  }
  ctx.run_frames = FrameRange{first_frame, ctx.frames.last};  // may be empty (resumed after the last)
  ctx.run_count = std::max(0, ctx.run_frames.last - ctx.run_frames.first + 1);
}

/// The occluder map: new, continued from --occluder-map, or the checkpoint's.
void OpenOccluderMap(RunContext& ctx) {
  if (!ctx.occluder_on) return;
  const ReconstructOptions& options = ctx.options;
  std::string source = "new occluder map";
  std::optional<OccluderMap> map;
  if (ctx.resumed && !ctx.resumed->occluder_map.empty()) {
    source = (ctx.checkpoint_dir / ctx.resumed->occluder_map).string();
    map.emplace(OccluderMap::Load(ctx.checkpoint_dir / ctx.resumed->occluder_map));
  } else if (!options.occluder.continue_from.empty()) {
    source = options.occluder.continue_from.string();
    map.emplace(OccluderMap::Load(options.occluder.continue_from));
  } else {
    map.emplace(options.occluder.map, static_cast<int>(ctx.n_views));
  }
  ctx.occluder = std::make_unique<OccluderStage>(ctx.scene, options.occluder, std::move(*map), source);
  if (!ctx.occluder->budget_warning().empty()) ctx.summary.warnings.push_back(ctx.occluder->budget_warning());
  if (ctx.run_count > 0) ctx.occluder->CheckNoOverlap(ctx.run_frames);
}

}  // namespace

void PrepareRun(RunContext& ctx, const ReconstructOptions& options_in) {
  EffectiveOptions(ctx, options_in);
  openvdb::initialize();
  Resume(ctx);
  OpenOccluderMap(ctx);
  const ReconstructOptions& options = ctx.options;
  fs::create_directories(options.out_dir);
  if (!options.resume) fs::remove_all(ctx.checkpoint_dir);  // a stale checkpoint must not be resumed
  if (options.checkpoint_every > 0) fs::create_directories(ctx.checkpoint_dir);
}

void LoadModels(RunContext& ctx) {
  const Scene& scene = ctx.scene;
  const ReconstructOptions& options = ctx.options;
  const auto t_models = Clock::now();
  // Adaptive fusion with the occluder prior: the view-miss estimate counts only the misses that the
  // map the run starts from does not explain (view_miss_estimation.h, `known`). That map is
  // --occluder-map's, or none for a new map; on --resume it is reloaded, not the checkpoint's, so the
  // resumed run estimates the same ε.
  std::vector<ViewOcclusion> known_occlusion;
  if (ctx.occluder && options.occluder.use_prior && options.evidence.estimate_view_miss &&
      options.evidence.sensor.fusion == ViewFusion::kRobust) {
    double occlusion_s = 0;
    if (!ctx.resumed) known_occlusion = ctx.occluder->Occlusion(&occlusion_s);
    else if (!options.occluder.continue_from.empty())
      known_occlusion = BuildViewOcclusion(OccluderMap::Load(options.occluder.continue_from), scene.cameras,
                                           options.occluder.prior);
  }
  ctx.evidence = std::make_unique<ViewEvidence>(scene, ctx.use_masks, options.models_dir, options.evidence,
                                                options.appearance, ctx.multi_object, known_occlusion);
  known_occlusion.clear();
  if (ctx.occluder) ctx.occluder->SetViewMiss(ctx.evidence->ViewMissPixels());
  if (ctx.multi_object) {
    // One appearance store configuration for the evidence and the stage, so both reuse the same
    // cached colour models instead of relearning them under other options.
    MultiObjectStageOptions stage_options = options.multi_object;
    stage_options.store = options.appearance;
    ctx.mo_stage = std::make_unique<MultiObjectStage>(scene, scene.cameras, scene.volume, stage_options,
                                                      options.models_dir);
    if (ctx.resumed) {  // the tracker after the checkpointed frame (labels, colour models, priors)
      if (ctx.resumed->multi_object_state.empty())
        throw InputError((ctx.checkpoint_dir / "checkpoint.json").string() +
                         ": the checkpointed run has no multi-object state");
      ctx.mo_stage->LoadState(ctx.checkpoint_dir / ctx.resumed->multi_object_state);
    }
  }
  ctx.summary.stages.models = Since(t_models);
}

void OpenInputs(RunContext& ctx) {
  const Scene& scene = ctx.scene;
  const ReconstructOptions& options = ctx.options;
  ctx.color_frames = std::make_unique<FrameSource>(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  if (ctx.use_masks)
    ctx.mask_frames = std::make_unique<FrameSource>(scene, *scene.masks, "masks", FrameSource::Kind::kMask);
  if (options.report && ctx.run_count > 0)
    ctx.report_frames = ReportFrames(FrameRange{ctx.run_frames.first, ctx.run_frames.last}, options.report_frames);
  if (options.report) ctx.scene3d = std::make_unique<Scene3dRecorder>();
  const fs::path tracks_csv = options.out_dir / "tracks.csv";
  if (ctx.resumed && ctx.mo_stage && fs::exists(tracks_csv))  // the rows up to the checkpoint
    for (const multiobject::TrackRecord& row : multiobject::ReadTracksCsv(tracks_csv))
      if (row.frame <= ctx.resumed->last_frame) ctx.tracks.push_back(row);
  if (ctx.resumed) ctx.occluder_volume = ctx.resumed->occluder_volume;
  ctx.occlusion_prior = ctx.occluder_on && options.occluder.use_prior;
  ctx.hull_in_parallel = !ctx.occlusion_prior;
}

}  // namespace obscura::pipeline_internal
