// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.h
/// @brief Private to the pipeline: turns one view's input into its evidence map
///        (log 𝒫_1 - log 𝒫_∅ per pixel, appearance/silhouette_sensor.h), from given masks or by
///        background subtraction.
///
/// Masks path: EvidenceFromMask (the mask value is the foreground likelihood); with adaptive fusion
/// (the default) the masks' per-view sensor rate and per-region miss probability ε are estimated
/// from sample frames of the masks (EstimateViewMiss), as on the background path, and the evidence
/// is the same robust form: a mask cut by an occluder lowers a voxel's probability, not a veto. Background path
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
  /// The per-view miss estimate (evidence.estimate_view_miss and kRobust fusion, masks or
  /// background path), else nullptr. Evidence maps then use its per-pixel ε instead of sensor.p_view_miss.
  const ViewMissEstimate* ViewMiss() const { return view_miss_ ? &*view_miss_ : nullptr; }
  /// Adaptive fusion with known occluders (the occluder prior): where a reliable occluder covers a
  /// pixel of the view (p(Ô) >= kHiddenViewMinPFront), the misses that raised the region's ε are
  /// the occluder's, which the hull's occlusion term now explains for the points behind it; for the
  /// points in front of it the view is as reliable as elsewhere. So the robust evidence there is
  /// re-made with the view's overall ε (when lower than the region's): the map and ε no longer
  /// both forgive the same miss (docs/occluder.md: ghosts grew in front of and behind the
  /// occluders with the prior). No-op without a view-miss estimate or occlusion.
  void ExplainKnownOcclusion(int camera_index, const ViewOcclusion& occlusion, cv::Mat* evidence) const;
  /// Per camera the per-pixel ε of the view-miss estimate (CV_32FC1), empty without one.
  const std::vector<cv::Mat>& ViewMissPixels() const { return view_miss_pixels_; }
  /// The independent form log 𝒫_1 - log 𝒫_∅ of an evidence map returned by Compute for this camera,
  /// whatever fusion shaped it: inverted with the per-pixel ε of the view-miss estimate when there
  /// is one (IndependentEvidenceWithViewMiss), else with the sensor's constant p_view_miss
  /// (SilhouetteSensorOptions::IndependentEvidence). What the occluder's foreground share needs.
  cv::Mat IndependentEvidence(int camera_index, const cv::Mat& evidence) const;
  int ObjectModelCount() const { return static_cast<int>(objects_.size()); }
  /// Masks path: the per-view sensor d(S = k) of the given masks (P_d, or 1 - P_fa when the
  /// view's masks have more false alarms than 1 - P_d; adaptive fusion estimates it).
  double MaskDetect(int camera_index) const { return mask_p_detect_.at(camera_index); }
  /// Lowest per-view mask sensor rate (a view whose masks are mostly false alarms still counts a little).
  static constexpr double kMinMaskDetect = 0.6;

 private:
  bool use_masks_;
  ForegroundEvidenceOptions options_;
  std::vector<BackgroundModel> backgrounds_;
  std::vector<std::vector<ColorGmm>> objects_;           // [object][camera]
  std::vector<std::vector<const ColorGmm*>> per_view_;   // [camera][object]
  std::vector<GainStats> gains_;
  std::optional<ViewMissEstimate> view_miss_;
  std::vector<cv::Mat> view_miss_pixels_;  // [camera] per-pixel ε (CV_32FC1)
  std::vector<double> mask_p_detect_;      // [camera] the masks' sensor rate (masks path)
  /// Masks path: the evidence of one mask, with the adaptive estimates when there are.
  cv::Mat MaskEvidence(int camera_index, const cv::Mat& mask) const;
  void CountGain(int camera_index, const ColorCompensation& compensation);
  void EstimateViewMissFromScene(const Scene& scene, const std::vector<ViewOcclusion>& known_occlusion);
  std::mutex mutex_;
};

}  // namespace obscura::pipeline_internal
