// SPDX-License-Identifier: Apache-2.0
/// @file run_context.h
/// @brief Private to the pipeline: the state of one `obscura reconstruct` run (RunContext) and of
///        one frame in flight (FrameWork), shared by the named stages of stages.h.
///
/// RunContext is filled by the prepare stage (effective options, resume, occluder map, models,
/// inputs); the frame stages read it, and only the serial write stage appends to its per-run
/// accumulators (records, tracks, occluder volume series), in frame order.
#pragma once

#include <openvdb/openvdb.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/scene.h"
#include "obscura/multiobject/tracks_csv.h"
#include "obscura/occluder/occluder_volume_sample.h"
#include "obscura/pipeline/multi_object_stage.h"
#include "obscura/pipeline/reconstruct.h"
#include "obscura/report/report.h"  // Scene3dRecorder
#include "obscura/volume/dynamic_vdb.h"
#include "occluder_stage.h"
#include "view_evidence.h"

namespace obscura::pipeline_internal {

using Clock = std::chrono::steady_clock;

inline double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <typename T>
double Median(std::vector<T> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? static_cast<double>(v[n / 2]) : 0.5 * (static_cast<double>(v[n / 2 - 1]) + v[n / 2]);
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
  // With the occluder prior: the occlusion-free hull, computed in the parallel stage; it is the
  // frame's hull while the map hides nothing from any view (the occluder-aware hull is then the same).
  std::optional<HullResult> free_hull;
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

/// One run of RunReconstruction.
struct RunContext {
  explicit RunContext(const Scene& s) : scene(s) {}
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  const Scene& scene;
  /// The effective options: derived values set (hull.logit_offset, multi_object.label_threshold),
  /// models_dir filled in, occluder.enabled false when the rig is too large for the map.
  ReconstructOptions options;
  std::string command_line;
  Clock::time_point t_start;

  FrameRange frames;      // the requested range
  FrameRange run_frames;  // what this run processes: frames after a resumed checkpoint (may be empty)
  int run_count = 0;
  size_t n_views = 0;
  bool use_masks = false;
  bool multi_object = false;
  bool occluder_on = false;
  /// The hull reads the map after the previous frame (Sect. 3.1.6).
  bool occlusion_prior = false;
  /// The hull depends on the previous frame only through the occluder prior; otherwise it runs in
  /// the parallel likelihood stage, several frames at once.
  bool hull_in_parallel = true;

  // Checkpoints and --resume (checkpoint.h).
  std::filesystem::path checkpoint_dir;
  nlohmann::json resume_parameters;
  std::string options_hash;
  std::optional<Checkpoint> resumed;

  std::unique_ptr<OccluderStage> occluder;   // null without the occluder
  std::unique_ptr<ViewEvidence> evidence;
  std::unique_ptr<MultiObjectStage> mo_stage;  // null without --multi-object
  std::unique_ptr<FrameSource> color_frames;
  std::unique_ptr<FrameSource> mask_frames;  // null unless masks are used
  std::vector<int> report_frames;             // sorted
  std::unique_ptr<Scene3dRecorder> scene3d;   // the report's 3D view: every frame's people (null without report)

  // Appended by the write stage, in frame order.
  std::vector<std::shared_ptr<FrameWork>> kept;  // report frames
  std::vector<FrameRecord> records;
  std::vector<multiobject::TrackRecord> tracks;
  std::vector<OccluderVolumeSample> occluder_volume;
  std::vector<OccluderUpdateSummary> occluder_updates;

  double loop_s = 0;  // wall time of the frame loop
  nlohmann::json reprojection_json = nlohmann::json::object();  // run.json "reprojection"
  ReconstructSummary summary;

  /// Frames t with (t + 1) % checkpoint_every == 0 commit a checkpoint.
  bool IsCheckpoint(int frame) const {
    return options.checkpoint_every > 0 && (frame + 1) % options.checkpoint_every == 0;
  }
};

}  // namespace obscura::pipeline_internal
