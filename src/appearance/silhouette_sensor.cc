// SPDX-License-Identifier: Apache-2.0
#include "obscura/appearance/silhouette_sensor.h"

#include <cmath>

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
  return true;
}

cv::Mat EvidenceFromMask(const cv::Mat& mask8u, const SilhouetteSensorOptions& options) {
  CV_Assert(mask8u.type() == CV_8UC1);
  // A lookup table over the 256 mask values: 𝒫_1 / 𝒫_∅ with the mixed pixel term (method part A).
  float lut[256];
  const double pd = options.p_detect;
  for (int v = 0; v < 256; ++v) {
    const double m = v / 255.0;
    const double p1 = pd * m + (1.0 - pd) * (1.0 - m);
    const double p0 = (1.0 - pd) * m + pd * (1.0 - m);
    lut[v] = static_cast<float>(std::log(p1) - std::log(p0));
  }
  cv::Mat out(mask8u.size(), CV_32FC1);
  for (int y = 0; y < mask8u.rows; ++y) {
    const uint8_t* src = mask8u.ptr<uint8_t>(y);
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < mask8u.cols; ++x) dst[x] = lut[src[x]];
  }
  return out;
}

cv::Mat EvidenceFromLogLikelihoods(const cv::Mat& log_l_background, const cv::Mat& log_l_object,
                                   const SilhouetteSensorOptions& options) {
  CV_Assert(log_l_background.type() == CV_32FC1 && log_l_object.type() == CV_32FC1 &&
            log_l_background.size() == log_l_object.size());
  const double log_pd = std::log(options.p_detect), log_pm = std::log(1.0 - options.p_detect);
  cv::Mat out(log_l_background.size(), CV_32FC1);
  // log(a e^x + b e^y) computed stably; 𝒫_1 = P_d L_1 + (1-P_d) L_∅, 𝒫_∅ = (1-P_d) L_1 + P_d L_∅.
  auto log_sum = [](double a, double b) { return a > b ? a + std::log1p(std::exp(b - a)) : b + std::log1p(std::exp(a - b)); };
  for (int y = 0; y < out.rows; ++y) {
    const float* lb = log_l_background.ptr<float>(y);
    const float* lo = log_l_object.ptr<float>(y);
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      const double p1 = log_sum(log_pd + lo[x], log_pm + lb[x]);
      const double p0 = log_sum(log_pm + lo[x], log_pd + lb[x]);
      dst[x] = static_cast<float>(p1 - p0);
    }
  }
  return out;
}

}  // namespace obscura
