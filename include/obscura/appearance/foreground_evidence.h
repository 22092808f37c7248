// SPDX-License-Identifier: Apache-2.0
/// @file foreground_evidence.h
/// @brief Single-label silhouette evidence from background subtraction: the per-pixel
///        log 𝒫_1 - log 𝒫_∅ map that the probabilistic hull consumes (method part A, eq. 24).
///
/// The foreground colour likelihood L_1 is the uniform model U (1/256^3) when no object colour
/// model exists. When per-view object GMMs exist (Scene::objects), L_1 is the mixture
///   L_1(I) = w_U L_U + (1 - w_U) (1/m) Σ_k L_k(I),       w_U = `uniform_weight` (default 0.5),
/// i.e. "some dynamic object": a known one (equal priors over the m known objects) or an unknown
/// one (U, so objects that were never modelled, and colours a GMM missed, are still foreground).
/// With w_U = 0.5 the evidence is never lower than with U alone by more than log 2 in L_1, while
/// colours that a known object explains gain up to log(L_k / L_U).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/color_compensation.h"
#include "obscura/appearance/color_gmm.h"
#include "obscura/appearance/pixel_likelihoods.h"
#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/appearance/view_miss_estimation.h"

namespace obscura {

struct ForegroundEvidenceOptions {
  SilhouetteSensorOptions sensor;
  /// Per-frame colour gain applied to the background mean (color_compensation.h).
  ColorCompensationOptions compensation;
  /// Misregistration tolerance of L_∅ in pixels (see PixelLikelihoodOptions; default 1).
  int background_neighborhood_radius_px = 1;
  /// See PixelLikelihoodOptions::neighborhood_skip_margin (nats, default 5).
  double neighborhood_skip_margin = 5.0;
  /// Cast shadows as part of the background label (shadow_model.h; on by default).
  ShadowModelOptions shadow;
  /// w_U: weight of the uniform model in the foreground mixture when object models are given.
  /// In (0, 1]; 1 ignores the object models.
  double uniform_weight = 0.5;
  /// With sensor.fusion == kRobust: estimate ε per view and image region from the sequence
  /// (view_miss_estimation.h) instead of the constant sensor.p_view_miss. Used by the
  /// reconstruction pipeline (`--fusion adaptive`, what `auto` picks for background subtraction).
  bool estimate_view_miss = false;
  /// Frames of the scene's frame_range (evenly spaced) the estimate is made from.
  int view_miss_sample_frames = 12;
  ViewMissEstimationOptions view_miss;
  bool Check(std::string* error) const;
  /// The likelihood part of these options.
  PixelLikelihoodOptions Likelihood() const {
    return {compensation, background_neighborhood_radius_px, neighborhood_skip_margin, shadow};
  }
};

/// EvidenceFromLogLikelihoods(log L_∅, log L_U) for an 8UC3 BGR frame: the background model with
/// `compensation`'s gain applied to its mean (nullptr or an invalid estimate: no gain) and the
/// misregistration window and shadow model of `likelihood` (its compensation options are not
/// used: the gain is the one given).
cv::Mat ForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                           const SilhouetteSensorOptions& sensor,
                           const ColorCompensation* compensation = nullptr,
                           const PixelLikelihoodOptions& likelihood = {});

/// Evidence from already computed likelihood maps; uses the object maps (mixture above) if any.
cv::Mat ForegroundEvidence(const PixelLikelihoods& likelihoods, const SilhouetteSensorOptions& sensor,
                           double uniform_weight = 0.5);

/// Robust evidence with a per-pixel miss probability map ε (CV_32FC1, the image size) from the same
/// likelihoods: RobustEvidenceFromLogLikelihoods of log L_∅ and the mixture above, i.e. the
/// independent-form ForegroundEvidence followed by RobustEvidenceWithViewMiss, in one pass.
cv::Mat ForegroundEvidence(const PixelLikelihoods& likelihoods, double p_detect, double uniform_weight,
                           const cv::Mat& p_view_miss_pixels);

struct ForegroundEvidenceResult {
  cv::Mat evidence;                // CV_32FC1, log 𝒫_1 - log 𝒫_∅
  ColorCompensation compensation;  // what was estimated and applied
};

/// The whole per-view step of the single-label reconstruction: estimates the gain (if enabled),
/// computes log L_∅ (and log L_k for `objects`, this view's models, may be empty) and the evidence.
ForegroundEvidenceResult ComputeForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                                                   const ForegroundEvidenceOptions& options,
                                                   const std::vector<const ColorGmm*>& objects = {});

/// The same step with robust fusion under a per-pixel miss probability map ε (adaptive fusion):
/// equal (within 2e-6 nats) to the kIndependent evidence of this step followed by
/// RobustEvidenceWithViewMiss(evidence, p_view_miss_pixels, sensor.p_detect), one pass cheaper.
/// options.sensor.fusion is not used.
ForegroundEvidenceResult ComputeForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                                                   const ForegroundEvidenceOptions& options,
                                                   const std::vector<const ColorGmm*>& objects,
                                                   const cv::Mat& p_view_miss_pixels);

}  // namespace obscura
