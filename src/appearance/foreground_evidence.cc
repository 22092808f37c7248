// SPDX-License-Identifier: Apache-2.0
/// @file foreground_evidence.cc
/// @brief Background subtraction evidence: U or the U/object mixture against L_∅.
#include "obscura/appearance/foreground_evidence.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <vector>

#include "appearance/evidence_kernels.h"
#include "obscura/core/options_error.h"

namespace obscura {

bool ForegroundEvidenceOptions::Check(std::string* error) const {
  if (!sensor.Check(error) || !Likelihood().Check(error)) return false;
  if (!(uniform_weight > 0 && uniform_weight <= 1)) {
    *error = "foreground.uniform_weight must be in (0, 1], got " + std::to_string(uniform_weight);
    return false;
  }
  if (view_miss_sample_frames < 1) {
    *error = "foreground.view_miss_sample_frames must be >= 1, got " + std::to_string(view_miss_sample_frames);
    return false;
  }
  if (!view_miss.Check(error)) {
    *error = "foreground.view_miss: " + *error;
    return false;
  }
  return true;
}

cv::Mat ForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                           const SilhouetteSensorOptions& sensor, const ColorCompensation* compensation,
                           const PixelLikelihoodOptions& likelihood) {
  const cv::Vec3f gain =
      compensation != nullptr && compensation->valid ? compensation->gain_bgr : cv::Vec3f(1, 1, 1);
  const cv::Mat log_background = BackgroundLogLikelihood(bgr, background, gain, likelihood);
  cv::Mat log_uniform(bgr.size(), CV_32FC1, cv::Scalar(kLogUniformColorDensity));
  background.Footprint().FillOutside(&log_uniform, -INFINITY);  // L_U = 0 outside the volume's footprint
  return EvidenceFromLogLikelihoods(log_background, log_uniform, sensor);
}

namespace {

// log L_1 = log(w_U L_U + (1 - w_U)/m Σ_k L_k) per pixel (empty: no object models, L_1 = L_U).
cv::Mat LogForeground(const PixelLikelihoods& likelihoods, double uniform_weight) {
  if (!(uniform_weight > 0 && uniform_weight <= 1))
    throw std::invalid_argument("uniform_weight must be in (0, 1], got " + std::to_string(uniform_weight));
  if (likelihoods.log_objects.empty() || uniform_weight >= 1.0) return likelihoods.LogUniformMap();
  const cv::Size size = likelihoods.log_background.size();
  const int m = static_cast<int>(likelihoods.log_objects.size());
  for (const cv::Mat& lk : likelihoods.log_objects) CV_Assert(lk.type() == CV_32FC1 && lk.size() == size);
  const float log_wu = static_cast<float>(std::log(uniform_weight) + likelihoods.log_uniform);
  const float log_wk = static_cast<float>(std::log((1.0 - uniform_weight) / m));
  cv::Mat log_foreground(size, CV_32FC1);
  // log L_1 <= best + log(m + 1): where log L_∅ exceeds that by the evidence's saturation margin
  // (EvidenceFromLogLikelihoods' t > 20), the evidence is saturated whatever the exact sum, so the
  // log-sum-exp is skipped and `best` stands in for it (the same evidence, bit for bit).
  const float skip_margin = kEvidenceSaturationMargin + std::log(static_cast<float>(m + 1));
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    std::vector<const float*> src(m);
    std::vector<float> scratch(2 * static_cast<size_t>(size.width));
    for (int y = rows.start; y < rows.end; ++y) {
      int x_begin = 0, x_end = 0;  // the volume's footprint; -inf outside (below)
      likelihoods.footprint.Span(y, size.width, &x_begin, &x_end);
      for (int k = 0; k < m; ++k) src[k] = likelihoods.log_objects[k].ptr<float>(y) + x_begin;
      appearance_internal::MixtureLogForegroundRow(src.data(), m, likelihoods.log_background.ptr<float>(y) + x_begin,
                                                   log_wu, log_wk, skip_margin, scratch.data(),
                                                   log_foreground.ptr<float>(y) + x_begin, x_end - x_begin);
    }
  });
  likelihoods.footprint.FillOutside(&log_foreground, -INFINITY);  // L_1 = 0 outside the volume's footprint
  return log_foreground;
}

}  // namespace

cv::Mat ForegroundEvidence(const PixelLikelihoods& likelihoods, const SilhouetteSensorOptions& sensor,
                           double uniform_weight) {
  return EvidenceFromLogLikelihoods(likelihoods.log_background, LogForeground(likelihoods, uniform_weight), sensor);
}

cv::Mat ForegroundEvidence(const PixelLikelihoods& likelihoods, double p_detect, double uniform_weight,
                           const cv::Mat& p_view_miss_pixels) {
  return RobustEvidenceFromLogLikelihoods(likelihoods.log_background, LogForeground(likelihoods, uniform_weight),
                                          p_view_miss_pixels, p_detect);
}

ForegroundEvidenceResult ComputeForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                                                   const ForegroundEvidenceOptions& options,
                                                   const std::vector<const ColorGmm*>& objects) {
  CheckOptions(options, "foreground evidence options");
  const PixelLikelihoods likelihoods =
      ComputePixelLikelihoods(bgr, background, objects, options.Likelihood());
  return {ForegroundEvidence(likelihoods, options.sensor, options.uniform_weight),
          likelihoods.compensation};
}

ForegroundEvidenceResult ComputeForegroundEvidence(const cv::Mat& bgr, const BackgroundModel& background,
                                                   const ForegroundEvidenceOptions& options,
                                                   const std::vector<const ColorGmm*>& objects,
                                                   const cv::Mat& p_view_miss_pixels) {
  CheckOptions(options, "foreground evidence options");
  const PixelLikelihoods likelihoods =
      ComputePixelLikelihoods(bgr, background, objects, options.Likelihood());
  return {ForegroundEvidence(likelihoods, options.sensor.p_detect, options.uniform_weight, p_view_miss_pixels),
          likelihoods.compensation};
}

}  // namespace obscura
