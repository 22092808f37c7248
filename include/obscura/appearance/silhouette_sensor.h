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

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace obscura {

/// How the views' silhouette terms are fused into one voxel posterior.
enum class ViewFusion {
  /// Eq. (24) literally: views are independent sensors, logit p = logit p(G) + Σ_i E_i. Robust to
  /// a view that misses the object, but a voxel inside most silhouettes and outside one is still
  /// occupied ("majority vote"): with few views the posterior set is much larger than the hull.
  kIndependent,
  /// Every view that sees a voxel must explain it (the visual hull's rule, made probabilistic):
  /// each view contributes E_i - c with c = log(P_d / (1 - P_d)) (the largest evidence one view
  /// can give, so E_i - c <= 0), and c is added once to the prior. A voxel inside every
  /// silhouette gets logit p(G) + c (p = P_d for an uninformative prior); one confident
  /// "background" view removes it. With binary masks the p >= 0.5 set is the visual hull.
  kConsistent,
  /// kConsistent with a per-view outlier model: with probability ε = `p_view_miss` a view says
  /// nothing about the voxel (an unmodelled occluder hides it, or its segmentation misses the
  /// object there), otherwise it is the consistent sensor. The view term is the mixture
  ///   E'_i = log(ε + (1 - ε) exp(E_i - c))       (the Sect. 3.1.6 form with p(Ô) = ε),
  /// so one view can lower logit p by at most log(1/ε): a voxel that the other views explain
  /// survives up to k confidently contradicting views, k the largest integer with
  /// c + k log(ε + (1 - ε) e^{-2c}) > 0 (k = 1 for ε = 0.2, k = 2 for ε = 0.4 at P_d = 0.9).
  kRobust,
};

struct SilhouetteSensorOptions {
  /// P_d: probability that the sensor reports the true label (method: ≈ 0.9). In (0.5, 1).
  double p_detect = 0.9;
  /// Prior p(G = 1) of a voxel being dynamic, before any view (0.5 = uninformative).
  double p_object_prior = 0.5;
  /// View fusion rule (see ViewFusion). The evidence maps carry it: with kConsistent they are
  /// shifted by -ViewEvidenceOffset(), and the hull adds PriorLogitOffset() to logit p(G).
  /// kRobust also applies the outlier mixture to every pixel (see ViewFusion::kRobust).
  ViewFusion fusion = ViewFusion::kIndependent;
  /// ε of kRobust: probability that a view is uninformative about a voxel of an object (hidden by
  /// an unknown occluder or missed by its segmentation), i.e. one minus the per-view silhouette
  /// recall. In (0, 1). ε <= 1 - P_d behaves like kConsistent; with P_d = 0.9, ε = 0.4 lets a voxel
  /// that the other views explain survive two confidently contradicting views and not three
  /// (docs/volume.md, "Robust view fusion", with the measured sensitivity).
  double p_view_miss = 0.4;
  /// c = log(P_d / (1 - P_d)) for kConsistent and kRobust, else 0.
  double ViewEvidenceOffset() const;
  double PriorLogitOffset() const { return ViewEvidenceOffset(); }
  /// The evidence-map value of a pixel the sensor cannot decide (log 𝒫_1 = log 𝒫_∅): a pixel is
  /// foreground in the per-pixel decision iff its evidence is above this, whatever the fusion rule
  /// (0 for kIndependent, -c for kConsistent, log(ε + (1 - ε) e^-c) for kRobust).
  double PixelDecisionLevel() const;
  /// Inverse of the fusion transform: the independent-form term log 𝒫_1 - log 𝒫_∅ (in [-c, c]) of
  /// an evidence-map value made under `fusion` (identity for kIndependent). Consumers that need
  /// the per-pixel sensor itself (the occluder's foreground share) use it.
  double IndependentEvidence(double fused) const;
  /// Returns false and sets *error if a value is out of range.
  bool Check(std::string* error) const;
};

/// t = log L_∅ - log L_1 beyond which EvidenceFromLogLikelihoods saturates (|t| > this: ±c exactly).
constexpr float kEvidenceSaturationMargin = 20.0f;

/// Evidence map from an 8-bit mask (0..255 = probability of foreground m): L_fg = m, L_bg = 1 - m,
/// so 𝒫_1 = P_d m + (1 - P_d)(1 - m) and 𝒫_∅ = (1 - P_d) m + P_d (1 - m). Both evidence
/// functions return log 𝒫_1 - log 𝒫_∅ - options.ViewEvidenceOffset().
cv::Mat EvidenceFromMask(const cv::Mat& mask8u, const SilhouetteSensorOptions& options);

/// Evidence map from per-pixel log-likelihoods of the background (log L_∅) and of the object
/// colour model (log L_1, e.g. a GMM or the uniform U model log 1/256^3), both CV_32FC1.
cv::Mat EvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                   const SilhouetteSensorOptions& options);

/// Robust evidence with a per-pixel miss probability ε (CV_32FC1 map of the image size):
/// log(ε + (1 - ε) e^{E - c}), E the independent evidence of (log L_∅, log L_1), c = log(P_d/(1-P_d)).
/// The same as EvidenceFromLogLikelihoods with fusion kIndependent followed by
/// RobustEvidenceWithViewMiss (view_miss_estimation.h), in one pass with one exp and one log per
/// pixel instead of two of each (within 2e-6 nats; tested).
cv::Mat RobustEvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                         const cv::Mat& p_view_miss_pixels, double p_detect);

/// The kRobust outlier mixture applied to one consistent-form term e (<= ~0): log(ε + (1 - ε) e^e).
inline double RobustViewTerm(double e, double p_view_miss) {
  return std::log(p_view_miss + (1.0 - p_view_miss) * std::exp(e));
}

/// "independent" / "consistent" / "robust".
const char* ToString(ViewFusion fusion);
/// Parses "independent", "consistent" or "robust"; returns false otherwise.
bool ParseViewFusion(std::string_view name, ViewFusion* fusion);

}  // namespace obscura
