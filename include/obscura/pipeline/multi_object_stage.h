// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_stage.h
/// @brief The multi-object stage of `obscura reconstruct` (method parts C and D, Algorithm 1):
///        wraps multiobject::MultiObjectTracker for the frame loop of reconstruct.cc.
///
/// reconstruct.cc owns the frame loop; per frame, in frame order (the stage keeps temporal state:
/// labels, colour models, priors, tracks), it calls Process() with the frame's images, the
/// per-view background log-likelihood maps and the single-label hull it has already computed. The
/// stage returns the dynamic.vdb grids (p_object_<id> per label, p_unknown, label with -1 for U)
/// and the frame's tracks.csv rows. The occluder update (Algorithm 1 step 6) is wired by the
/// caller with SetOccluderUpdateHook, or done by the caller on the stage's object posterior.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/appearance_store.h"
#include "obscura/core/camera.h"
#include "obscura/core/scene.h"
#include "obscura/core/volume_spec.h"
#include "obscura/multiobject/multi_object_tracker.h"
#include "obscura/volume/dynamic_vdb.h"

namespace obscura {

struct MultiObjectStageOptions {
  /// Run the multi-object stage (`--multi-object`); false: single label, part A only.
  bool enabled = false;
  /// Tracker, discovery, localization and refined-inference options (config/multiobject.yaml).
  multiobject::MultiObjectOptions tracker;
  /// Posterior threshold of the label grid (outputs.md: 0.5).
  double label_threshold = 0.5;
  /// Learning / reuse of the known objects' colour GMMs (appearance store, cached under
  /// models_dir). reconstruct sets it to ReconstructOptions::appearance, so that the evidence maps
  /// and this stage share one cache (different GMM options would relearn it every run).
  AppearanceStoreOptions store;
  bool Check(std::string* error) const;
};

struct MultiObjectStageFrame {
  int frame = 0;
  double time_s = 0;
  DynamicFrameGrids grids;  ///< p_object_<id> (one per known label), p_unknown, label (-1 = U)
  std::vector<multiobject::TrackRecord> tracks;  ///< this frame's tracks.csv rows
  std::vector<int> new_labels, reidentified_labels;
  multiobject::MultiObjectTiming timing;
};

class MultiObjectStage {
 public:
  /// Adds the scene's known objects (Scene::objects with offline appearance data: per-view colour
  /// GMMs, loaded or trained through the appearance store under `models_dir`). Throws InputError
  /// naming the file / camera / object on bad appearance data, OptionsError on invalid options.
  MultiObjectStage(const Scene& scene, const std::vector<Camera>& cameras, const VolumeSpec& volume,
                   const MultiObjectStageOptions& options, const std::filesystem::path& models_dir);
  ~MultiObjectStage();

  /// One frame, called in strictly increasing frame order (std::logic_error otherwise), from one
  /// thread at a time (a serial stage of the frame pipeline). bgr[i]: view i's 8UC3 image; log_background[i]: log L_∅ of
  /// view i (CV_32FC1); hull: the frame's single-label probabilistic hull (may be null: the stage
  /// computes its own from log_background against U); its voxel size must be the volume's
  /// (std::invalid_argument otherwise). The returned grids follow outputs.md: grids.p_object[k - 1]
  /// is label k's posterior (an empty grid for a label number not in use), grids.label holds label
  /// ids and -1 for U, every grid carries `frame` and `time_s` metadata; pass them to
  /// WriteDynamicVdb. tracks: one row per known label (state new | tracked | lost).
  MultiObjectStageFrame Process(int frame, double time_s, const std::vector<cv::Mat>& bgr,
                                const std::vector<cv::Mat>& log_background,
                                openvdb::FloatGrid::ConstPtr hull);

  void SetOccluderUpdateHook(std::function<void(const multiobject::OccluderUpdateContext&)> hook);

  /// Saves the temporal state after the last processed frame under `dir` (created): the tracker's
  /// (MultiObjectTracker::SaveState, in dir/tracker) and this stage's (dir/stage.json: the last
  /// frame, labels, discoveries and re-identifications so far), so that `reconstruct --resume`
  /// continues a multi-object run. stage.json is written last, atomically: the commit point.
  void SaveState(const std::filesystem::path& dir) const;
  /// Restores a state saved by SaveState (same cameras; this stage's options). Throws InputError
  /// naming the file and key.
  void LoadState(const std::filesystem::path& dir);

  /// Labels known so far (offline and discovered), ascending.
  std::vector<int> Labels() const;

  /// Summary for run.json ("multi_object": labels, discoveries, re-identifications, timing).
  nlohmann::json SummaryJson() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace obscura
