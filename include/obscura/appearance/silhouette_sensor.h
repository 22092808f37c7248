// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_sensor.h
/// @brief The silhouette sensor model of part A of docs/method.md, and the per-pixel evidence map
///        that the volume module consumes.
///
/// Sensor: d_k(S = k) = P_d, d_k(S != k) = (1 - P_d) / (|L| - 1). Mixed pixel term
/// 𝒫_l(I) = Σ_S L_S(I) d_l(S). With one dynamic label (|L| = 2: empty ∅ and object 1) the
/// per-view, per-pixel evidence for a voxel is the log ratio log 𝒫_1(I) - log 𝒫_∅(I); the
/// coarse posterior of eq. (24) is then logit p(G=1|I) = logit p(G=1) + Σ_i logratio_i(x_i).
///
/// Evidence maps are CV_32FC1 images of that log ratio (natural log), one per view and frame.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace obscura {

struct SilhouetteSensorOptions {
  /// P_d: probability that the sensor reports the true label (method: ≈ 0.9). In (0.5, 1).
  double p_detect = 0.9;
  /// Prior p(G = 1) of a voxel being dynamic, before any view (0.5 = uninformative).
  double p_object_prior = 0.5;
  /// Returns false and sets *error if a value is out of range.
  bool Check(std::string* error) const;
};

/// Evidence map from an 8-bit mask (0..255 = probability of foreground m): L_fg = m, L_bg = 1 - m,
/// so 𝒫_1 = P_d m + (1 - P_d)(1 - m) and 𝒫_∅ = (1 - P_d) m + P_d (1 - m).
cv::Mat EvidenceFromMask(const cv::Mat& mask8u, const SilhouetteSensorOptions& options);

/// Evidence map from per-pixel log-likelihoods of the background (log L_∅) and of the object
/// colour model (log L_1, e.g. a GMM or the uniform U model log 1/256^3), both CV_32FC1.
cv::Mat EvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                   const SilhouetteSensorOptions& options);

}  // namespace obscura
