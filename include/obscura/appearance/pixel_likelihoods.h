// SPDX-License-Identifier: Apache-2.0
/// @file pixel_likelihoods.h
/// @brief Per-frame, per-view colour likelihood maps of every label (docs/method.md, "Inputs"):
///        log L_∅ (background Gaussian), log L_U = log 1/256^3 (uniform) and log L_k (object GMMs).
///
/// All maps are CV_32FC1 natural-log densities per (8-bit level)^3, so they can be mixed and
/// compared directly (the mixed pixel term 𝒫_l of part A, the E(o, g) terms of part B and the
/// f_i(l) walks of part C all sum L_S over labels S). L_U is constant: stored as a scalar, with a
/// map on demand.
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/color_compensation.h"
#include "obscura/appearance/color_gmm.h"
#include "obscura/appearance/pixel_footprint.h"
#include "obscura/appearance/shadow_model.h"

namespace obscura {

struct PixelLikelihoodOptions {
  /// Per-frame colour gain applied to the background mean (color_compensation.h).
  ColorCompensationOptions compensation;
  /// Misregistration tolerance of L_∅ in pixels (BackgroundModel::LogLikelihood): default 1,
  /// a 3x3 window. 0 = strictly per pixel.
  int background_neighborhood_radius_px = 1;
  /// The window search (and the shadow term) is skipped where the pixel's own background density
  /// already exceeds the largest possible foreground density (max of L_U and of every object
  /// GMM's bound) by this margin t, in nats. Both can only raise L_∅, and the evidence there is
  /// already within (P_d/(1-P_d) - (1-P_d)/P_d) e^-t of its negative saturation (0.06 nats at
  /// t = 5, P_d = 0.9, against a saturation of 2.2). +inf: always evaluate (exact).
  double neighborhood_skip_margin = 5.0;
  /// Cast shadows as part of the background label (shadow_model.h; on by default).
  ShadowModelOptions shadow;
  bool Check(std::string* error) const;
};

struct PixelLikelihoods {
  cv::Mat log_background;                       // log L_∅, CV_32FC1
  double log_uniform = kLogUniformColorDensity;  // log L_U, the same at every pixel
  std::vector<cv::Mat> log_objects;             // log L_k, in the order of the models given
  ColorCompensation compensation;               // the gain applied to μ_B for log L_∅
  /// The pixels the maps were evaluated at (the background model's footprint of the volume).
  /// Outside: log L_∅ = the background Gaussian's peak log N(μ; μ, Σ), log L_k = -inf, and
  /// L_U = 0 (-inf in LogUniformMap): no object of the volume projects there, so the evidence is
  /// saturated background (docs/appearance.md, "Footprint of the volume").
  PixelFootprint footprint;

  /// log L_U as a CV_32FC1 map of the frame's size (-inf outside the footprint).
  cv::Mat LogUniformMap() const {
    cv::Mat map(log_background.size(), CV_32FC1, cv::Scalar(log_uniform));
    footprint.FillOutside(&map, -std::numeric_limits<float>::infinity());
    return map;
  }
};

/// log L_∅ of an 8UC3 BGR frame with the gain `gain_bgr` on the mean: the background Gaussian
/// with the misregistration window, mixed with the shadow model if enabled,
///   L_∅ = (1 - p_s) max_window N(I; g ⊙ μ, Σ) + p_s L_sh(I).
/// The window search and the shadow term are skipped where the Gaussian already beats the
/// largest foreground density by neighborhood_skip_margin: that density is
/// `max_log_foreground_map` per pixel (CV_32FC1, e.g. max(log L_U, log L_k)) if given, else the
/// constant `max_log_foreground`.
cv::Mat BackgroundLogLikelihood(const cv::Mat& bgr, const BackgroundModel& background,
                                const cv::Vec3f& gain_bgr, const PixelLikelihoodOptions& options,
                                double max_log_foreground = kLogUniformColorDensity,
                                const cv::Mat& max_log_foreground_map = cv::Mat());

/// Computes the maps of one 8UC3 BGR frame of one view. With `compensation.enabled` the gain is
/// estimated from this frame (EstimateColorCompensation) and applied to the background mean;
/// `objects` are this view's colour models (may be empty; null entries are not allowed).
PixelLikelihoods ComputePixelLikelihoods(const cv::Mat& bgr, const BackgroundModel& background,
                                         const std::vector<const ColorGmm*>& objects,
                                         const PixelLikelihoodOptions& options);

}  // namespace obscura
