// SPDX-License-Identifier: Apache-2.0
/// @file refine_calibration.h
/// @brief Camera refinement from silhouette consistency with Ceres (docs/calibration.md).
///
/// Alternation (docs/calibration.md, "Refinement"): the frontier terms (frontier.h) are found with
/// the current cameras (tangent-plane test, rim point eq. C5, depth of the minimum of d_j), then
/// Ceres minimises
///   sum_terms rho_k(r_frontier^2) + r_scale^2                                          (eq. C6)
/// over the free cameras, rho_k = Cauchy with the round's robust scale (eq. C8); repeated for
/// `rounds` rounds.
/// Gauge: the `fixed` cameras do not move (default: the first); with one fixed camera the scale is
/// kept by r_scale (mean distance of the free camera centres from the fixed one, eq. C7).
#pragma once

#include <string>
#include <vector>

#include "obscura/calibration/camera_parameters.h"
#include "obscura/calibration/contour_samples.h"
#include "obscura/calibration/frontier.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::calibration {

enum class RefineMode { kPose, kPoseFocal, kPoseFocalDistortion };
/// "pose", "pose+focal", "pose+focal+distortion"; UsageError otherwise.
RefineMode ParseRefineMode(const std::string& text);
const char* ToString(RefineMode mode);

struct RefineOptions {
  RefineMode mode = RefineMode::kPose;
  std::vector<int> fixed_cameras = {0};  // camera indices that do not move (the gauge)
  int rounds = 6;                         // frontier search + Ceres solve
  int max_iterations = 50;                // Ceres iterations per round
  double sigma_px = 1.0;                  // eq. C4's sigma
  double initial_cauchy_scale = 8.0;      // rho's scale (eq. C8) is 1.4826 MAD of the terms, at most this
  double cauchy_scale = 1.0;              // ... and at least this (units of sigma_px)
  double min_gate_px = 3.0;               // terms beyond max(this, 3 rho scales) are left out of a round
  double gate_px = 20.0;                  // rays whose gap (eq. C5) exceeds this are left out
  int measure_stride = 16;                // every this-many-th sample is used for the gap metric
  double scale_sigma_m = 1e-4;            // eq. C7's sigma
  int threads = 2;
  SampleOptions samples;
  RaySearchOptions search;
  FrontierOptions frontier;
  bool Check(std::string* error) const;
};

/// Per-view silhouette consistency: the gaps (eq. C5) of the view's contour samples.
struct ViewConsistency {
  int samples = 0;            // samples whose ray search found a point
  double mean_gap_px = 0.0;
  double rms_gap_px = 0.0;    // over gaps <= gate_px
  double inconsistent = 0.0;  // fraction of samples with gap > 1 px
  int frontier_terms = 0;     // frontier terms in which the view takes part (as i or j)
  double frontier_median_abs_px = 0.0;  // median |r| of eq. C4 (occlusions make a tail of outliers)
};

struct RoundSummary {
  int samples_used = 0;
  int residual_blocks = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;
  double solve_s = 0.0, search_s = 0.0;
  std::string termination;
};

struct RefineResult {
  std::vector<Camera> cameras;                // refined, scene order
  std::vector<PoseBlock> pose;                // corrections of each camera (camera_parameters.h)
  std::vector<IntrinsicBlock> intrinsics;
  std::vector<ViewConsistency> before, after;
  std::vector<double> gaps_before, gaps_after;  // per sample, eq. C5 (-1: not measured or no point found)
  std::vector<RoundSummary> rounds;
  std::string ceres_report;                   // Ceres' BriefReport of the last round
  int samples = 0;
  double total_s = 0.0;
};

/// Per-view consistency of `cameras`: gaps (eq. C5) of every measure_stride-th sample, and the
/// frontier residuals (eq. C4).
std::vector<ViewConsistency> MeasureConsistency(const std::vector<Camera>& cameras,
                                                const std::vector<FrameSilhouettes>& frames,
                                                const std::vector<ContourSample>& samples,
                                                const VolumeSpec& volume, const RefineOptions& options,
                                                std::vector<double>* gaps = nullptr);

/// Refines `cameras` so that the contour samples' rays meet the other views' silhouettes.
/// `frames[k].fields` has one field per camera; samples refer to frames by slot.
RefineResult RefineCalibration(const std::vector<Camera>& cameras, const std::vector<FrameSilhouettes>& frames,
                               const std::vector<ContourSample>& samples, const VolumeSpec& volume,
                               const RefineOptions& options);

}  // namespace obscura::calibration
