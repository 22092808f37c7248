// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_sensor.cc
/// @brief Evidence maps log 𝒫_1 - log 𝒫_∅ from masks and from colour log-likelihoods.
#include "obscura/appearance/silhouette_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <vector>

#include "appearance/evidence_kernels.h"

namespace obscura {

bool SilhouetteSensorOptions::Check(std::string* error) const {
  if (!(p_detect > 0.5 && p_detect < 1.0)) {
    *error = "p_detect must be in (0.5, 1), got " + std::to_string(p_detect);
    return false;
  }
  if (!(p_object_prior > 0.0 && p_object_prior < 1.0)) {
    *error = "p_object_prior must be in (0, 1), got " + std::to_string(p_object_prior);
    return false;
  }
  if (!(p_view_miss > 0.0 && p_view_miss < 1.0)) {
    *error = "p_view_miss must be in (0, 1), got " + std::to_string(p_view_miss);
    return false;
  }
  return true;
}

double SilhouetteSensorOptions::ViewEvidenceOffset() const {
  return fusion == ViewFusion::kIndependent ? 0.0 : std::log(p_detect / (1.0 - p_detect));
}

double SilhouetteSensorOptions::PixelDecisionLevel() const {
  const double shifted = -ViewEvidenceOffset();  // the undecided term log 𝒫_1 - log 𝒫_∅ = 0, shifted
  return fusion == ViewFusion::kRobust ? RobustViewTerm(shifted, p_view_miss) : shifted;
}

double SilhouetteSensorOptions::IndependentEvidence(double fused) const {
  if (fusion == ViewFusion::kIndependent) return fused;
  const double c = std::log(p_detect / (1.0 - p_detect));
  double consistent_term = fused;  // E - c
  if (fusion == ViewFusion::kRobust) {
    const double x = (std::exp(fused) - p_view_miss) / (1.0 - p_view_miss);
    consistent_term = x > 0 ? std::log(x) : -2.0 * c;
  }
  return std::clamp(consistent_term + c, -c, c);
}

const char* ToString(ViewFusion fusion) {
  switch (fusion) {
    case ViewFusion::kConsistent: return "consistent";
    case ViewFusion::kRobust: return "robust";
    default: return "independent";
  }
}

bool ParseViewFusion(std::string_view name, ViewFusion* fusion) {
  if (name == "consistent") *fusion = ViewFusion::kConsistent;
  else if (name == "robust") *fusion = ViewFusion::kRobust;
  else if (name == "independent") *fusion = ViewFusion::kIndependent;
  else return false;
  return true;
}

cv::Mat EvidenceFromMask(const cv::Mat& mask8u, const SilhouetteSensorOptions& options) {
  CV_Assert(mask8u.type() == CV_8UC1);
  // A lookup table over the 256 mask values: 𝒫_1 / 𝒫_∅ with the mixed pixel term (method part A).
  cv::Mat lut(1, 256, CV_32FC1);
  const double pd = options.p_detect;
  const double offset = options.ViewEvidenceOffset();  // ViewFusion::kConsistent
  for (int v = 0; v < 256; ++v) {
    const double m = v / 255.0;
    const double p1 = pd * m + (1.0 - pd) * (1.0 - m);  // 𝒫_1 = Σ_S L_S d_1(S)
    const double p0 = (1.0 - pd) * m + pd * (1.0 - m);  // 𝒫_∅ = Σ_S L_S d_∅(S)
    double e = std::log(p1) - std::log(p0) - offset;
    if (options.fusion == ViewFusion::kRobust) e = RobustViewTerm(e, options.p_view_miss);
    lut.at<float>(v) = static_cast<float>(e);
  }
  cv::Mat out;
  cv::LUT(mask8u, lut, out);
  return out;
}

cv::Mat EvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                   const SilhouetteSensorOptions& options) {
  CV_Assert(log_l_background.type() == CV_32FC1 && log_l_object.type() == CV_32FC1 &&
            log_l_background.size() == log_l_object.size());
  // 𝒫_1 = P_d L_1 + (1-P_d) L_∅ and 𝒫_∅ = (1-P_d) L_1 + P_d L_∅ (two labels, method part A).
  // Dividing both by L_1, the log ratio depends on t = log L_∅ - log L_1 only:
  //   log 𝒫_1 - log 𝒫_∅ = log(P_d + (1-P_d) e^t) - log((1-P_d) + P_d e^t),
  // which tends to ±log(P_d / (1-P_d)) for t -> ∓∞ (reached within 1e-6 beyond |t| = 20).
  // Row kernels: appearance/evidence_kernels.h (vectorized, < 2e-6 nats from the std:: formulas).
  const float pd = static_cast<float>(options.p_detect);
  const float offset = static_cast<float>(options.ViewEvidenceOffset());  // ViewFusion::kConsistent
  cv::Mat out(log_l_background.size(), CV_32FC1);
  const bool robust = options.fusion == ViewFusion::kRobust;
  const float eps = static_cast<float>(options.p_view_miss);
  cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
    // E' = log(ε + (1-ε) exp(E - c)) (robust) with one exp and one log per pixel; constant ε here.
    std::vector<float> eps_row(robust ? out.cols : 0, eps);
    for (int y = rows.start; y < rows.end; ++y) {
      if (robust)
        appearance_internal::RobustEvidenceRow(log_l_background.ptr<float>(y), log_l_object.ptr<float>(y),
                                               eps_row.data(), pd, kEvidenceSaturationMargin, out.ptr<float>(y),
                                               out.cols);
      else
        appearance_internal::EvidenceRow(log_l_background.ptr<float>(y), log_l_object.ptr<float>(y), pd,
                                         kEvidenceSaturationMargin, offset, out.ptr<float>(y), out.cols);
    }
  });
  return out;
}

cv::Mat RobustEvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                         const cv::Mat& p_view_miss_pixels, double p_detect) {
  CV_Assert(log_l_background.type() == CV_32FC1 && log_l_object.type() == CV_32FC1 &&
            p_view_miss_pixels.type() == CV_32FC1 && log_l_background.size() == log_l_object.size() &&
            p_view_miss_pixels.size() == log_l_background.size());
  cv::Mat out(log_l_background.size(), CV_32FC1);
  const float pd = static_cast<float>(p_detect);
  cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y)
      appearance_internal::RobustEvidenceRow(log_l_background.ptr<float>(y), log_l_object.ptr<float>(y),
                                             p_view_miss_pixels.ptr<float>(y), pd, kEvidenceSaturationMargin,
                                             out.ptr<float>(y), out.cols);
  });
  return out;
}

}  // namespace obscura
