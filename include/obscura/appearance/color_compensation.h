// SPDX-License-Identifier: Apache-2.0
/// @file color_compensation.h
/// @brief Per-frame, per-camera colour gain that follows slow illumination / exposure drift.
///
/// Model: a frame of the empty scene is I_c ≈ g_c μ_c (one gain per channel c, B G R order),
/// i.e. a diagonal (von Kries) colour transform, the usual model of a global change of light
/// intensity / colour temperature and of camera gain drift. Foreground objects, shadows and
/// saturated pixels are outliers.
///
/// Estimator (robust, two stages):
///  1. Initial gain: per channel the median of I_c / μ_c over all usable pixels (μ_c and I_c in
///     [min_level, max_level]: ratios of dark pixels are noise, saturated pixels are clipped).
///     The median is unaffected by any foreground that covers < 50 % of the usable pixels.
///  2. `iterations` times: keep only pixels whose colour is close to the compensated model,
///     Σ_c (I_c - g_c μ_c)² / σ_c² <= inlier_mahalanobis² (σ_c² floored like the model), and
///     re-take the per-channel median of I_c / μ_c over them.
/// A gain outside [min_gain, max_gain], or fewer than min_inlier_fraction of usable pixels,
/// means the estimate is not trusted: the result is the identity gain with `valid = false`.
/// Pixels are sampled every `sample_stride` rows and columns (medians need not see every pixel).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace obscura {

class BackgroundModel;

struct ColorCompensationOptions {
  /// Turn compensation on (the estimate is then applied to the model mean before the likelihood).
  bool enabled = true;
  /// Refinement passes after the initial all-pixel median (the brief: "iterated once" = 1).
  int iterations = 2;
  /// Inlier gate of the refinement passes, as a Mahalanobis distance over the 3 channels
  /// (χ²_3 99 % quantile = 11.34 -> 3.37; default 3.5).
  double inlier_mahalanobis = 3.5;
  /// Usable pixels: model mean and frame value both within [min_level, max_level] (8-bit).
  double min_level = 10.0;
  double max_level = 245.0;
  /// Accepted gain range per channel; anything outside is a failed estimate.
  double min_gain = 0.33;
  double max_gain = 3.0;
  /// Fewest inliers (fraction of the usable sampled pixels) for a trusted estimate.
  double min_inlier_fraction = 0.05;
  /// Sample every n-th row and column.
  int sample_stride = 4;
  bool Check(std::string* error) const;
};

/// One frame's gain: I ≈ gain ⊙ μ_B.
struct ColorCompensation {
  cv::Vec3f gain_bgr = cv::Vec3f(1, 1, 1);
  bool valid = false;     // false: identity (disabled, or the estimate was not trusted)
  long pixels_used = 0;   // inliers of the last pass
  long pixels_usable = 0; // sampled pixels with usable levels
};

/// Estimates the gain of an 8UC3 BGR frame against `background` (see the file comment).
ColorCompensation EstimateColorCompensation(const cv::Mat& bgr, const BackgroundModel& background,
                                            const ColorCompensationOptions& options);

}  // namespace obscura
