// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_sensor.cc
/// @brief Evidence maps log 𝒫_1 - log 𝒫_∅ from masks and from colour log-likelihoods.
#include "obscura/appearance/silhouette_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>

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
  const float pd = static_cast<float>(options.p_detect), pm = static_cast<float>(1.0 - options.p_detect);
  const float saturation = static_cast<float>(std::log(options.p_detect / (1.0 - options.p_detect)));
  const float offset = static_cast<float>(options.ViewEvidenceOffset());  // ViewFusion::kConsistent
  constexpr float kTMax = kEvidenceSaturationMargin;
  if (options.fusion == ViewFusion::kRobust) {
    // E' = log(ε + (1-ε) exp(E - c)) with exp(E - c) = (𝒫_1/𝒫_∅) (1-P_d)/P_d: one exp, one log.
    const float eps = static_cast<float>(options.p_view_miss);
    const float lo = static_cast<float>(RobustViewTerm(-2.0 * saturation, eps));
    const float scale = (1.0f - eps) * pm / pd;
    cv::Mat out(log_l_background.size(), CV_32FC1);
    cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
      for (int y = rows.start; y < rows.end; ++y) {
        const float* lb = log_l_background.ptr<float>(y);
        const float* lo_obj = log_l_object.ptr<float>(y);
        float* dst = out.ptr<float>(y);
        for (int x = 0; x < out.cols; ++x) {
          const bool b_finite = lb[x] > -std::numeric_limits<float>::max();
          const bool o_finite = lo_obj[x] > -std::numeric_limits<float>::max();
          if (!b_finite || !o_finite) {
            const float e = (b_finite == o_finite ? 0.0f : (o_finite ? saturation : -saturation)) - offset;
            dst[x] = static_cast<float>(RobustViewTerm(e, eps));
            continue;
          }
          const float t = lb[x] - lo_obj[x];
          if (t > kTMax) {
            dst[x] = lo;
          } else if (t < -kTMax) {
            dst[x] = 0.0f;  // log(ε + (1-ε) · 1)
          } else {
            const float et = std::exp(t);
            dst[x] = std::log(eps + scale * (pd + pm * et) / (pm + pd * et));
          }
        }
      }
    });
    return out;
  }
  cv::Mat out(log_l_background.size(), CV_32FC1);
  cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* lb = log_l_background.ptr<float>(y);
      const float* lo = log_l_object.ptr<float>(y);
      float* dst = out.ptr<float>(y);
      for (int x = 0; x < out.cols; ++x) {
        const bool b_finite = lb[x] > -std::numeric_limits<float>::max();  // false for -inf, NaN
        const bool o_finite = lo[x] > -std::numeric_limits<float>::max();
        if (!b_finite || !o_finite) {  // both impossible: no evidence; one impossible: saturated
          dst[x] = (b_finite == o_finite ? 0.0f : (o_finite ? saturation : -saturation)) - offset;
          continue;
        }
        const float t = lb[x] - lo[x];
        if (t > kTMax) {
          dst[x] = -saturation;
        } else if (t < -kTMax) {
          dst[x] = saturation;
        } else {
          const float et = std::exp(t);
          dst[x] = std::log((pd + pm * et) / (pm + pd * et));
        }
        dst[x] -= offset;
      }
    }
  });
  return out;
}

}  // namespace obscura
