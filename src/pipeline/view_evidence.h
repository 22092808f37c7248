// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.h
/// @brief Private to the pipeline: turns one view's input into its evidence map
///        (log 𝒫_1 - log 𝒫_∅ per pixel, appearance/silhouette_sensor.h), from given masks or by
///        background subtraction.
///
/// Masks path: EvidenceFromMask (the mask value is the foreground likelihood). Background path
/// (method, "Inputs and state" and part A): per camera a BackgroundModel, learned once from the
/// background frames or loaded from the models cache (appearance_store.h), the frame's colour gain
/// (color_compensation.h), the uniform model U and, when the scene lists objects with appearance
/// data, their per-view colour GMMs (foreground_evidence.h). The multi-object stage also needs
/// log L_∅ per view (ComputeWithBackground), so background models can be loaded on the masks path.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/appearance/view_miss_estimation.h"
#include "obscura/core/scene.h"
#include "obscura/volume/view_occlusion.h"

namespace obscura::pipeline_internal {

/// Per-camera counters of the colour compensation (background path).
struct GainStats {
  long frames = 0;
  long frames_valid = 0;
  cv::Vec3f gain_min = cv::Vec3f(1e9f, 1e9f, 1e9f);
  cv::Vec3f gain_max = cv::Vec3f(-1e9f, -1e9f, -1e9f);
};

class ViewEvidence {
 public:
  /// use_masks: evidence from the scene's masks; else background (and object) models are loaded
  /// from / learned into models_dir.
  /// need_background: load the background models also on the masks path (for log L_∅).
  /// known_occlusion (empty, or one entry per camera): what the known occluder map hides from each
  /// view (the occluder-aware hull's input). The view-miss estimate then counts only the misses the
  /// map does not explain (EstimateViewMiss, `known`), so that ε and the map do not both forgive the
  /// same miss.
  ViewEvidence(const Scene& scene, bool use_masks, const std::filesystem::path& models_dir,
               const ForegroundEvidenceOptions& evidence, const AppearanceStoreOptions& appearance,
               bool need_background = false, const std::vector<ViewOcclusion>& known_occlusion = {});

  bool UsesMasks() const { return use_masks_; }
  /// `input` is the 8UC1 mask (masks path) or the 8UC3 BGR frame (background path). Thread-safe.
  cv::Mat Compute(int camera_index, const cv::Mat& input);
  /// Same, and *log_background = log L_∅ of the 8UC3 frame `bgr` (CV_32FC1; with the frame's colour
  /// gain when compensation is enabled). Needs background models (background path or
  /// need_background). Thread-safe.
  cv::Mat ComputeWithBackground(int camera_index, const cv::Mat& input, const cv::Mat& bgr,
                                cv::Mat* log_background);
  const std::vector<GainStats>& Gains() const { return gains_; }
  /// The per-view miss estimate (background path with evidence.estimate_view_miss and kRobust
  /// fusion), else nullptr. Evidence maps then use its per-pixel ε instead of sensor.p_view_miss.
  const ViewMissEstimate* ViewMiss() const { return view_miss_ ? &*view_miss_ : nullptr; }
  /// The independent form log 𝒫_1 - log 𝒫_∅ of an evidence map returned by Compute for this camera,
  /// whatever fusion shaped it: inverted with the per-pixel ε of the view-miss estimate when there
  /// is one (IndependentEvidenceWithViewMiss), else with the sensor's constant p_view_miss
  /// (SilhouetteSensorOptions::IndependentEvidence). What the occluder's foreground share needs.
  cv::Mat IndependentEvidence(int camera_index, const cv::Mat& evidence) const;
  int ObjectModelCount() const { return static_cast<int>(objects_.size()); }

 private:
  bool use_masks_;
  ForegroundEvidenceOptions options_;
  std::vector<BackgroundModel> backgrounds_;
  std::vector<std::vector<ColorGmm>> objects_;           // [object][camera]
  std::vector<std::vector<const ColorGmm*>> per_view_;   // [camera][object]
  std::vector<GainStats> gains_;
  std::optional<ViewMissEstimate> view_miss_;
  std::vector<cv::Mat> view_miss_pixels_;  // [camera] per-pixel ε (CV_32FC1)
  void CountGain(int camera_index, const ColorCompensation& compensation);
  void EstimateViewMissFromScene(const Scene& scene, const std::vector<ViewOcclusion>& known_occlusion);
  std::mutex mutex_;
};

}  // namespace obscura::pipeline_internal
