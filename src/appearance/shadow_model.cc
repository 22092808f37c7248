// SPDX-License-Identifier: Apache-2.0
/// @file shadow_model.cc
/// @brief Laplace approximation of the attenuated-background (shadow) density.
#include "obscura/appearance/shadow_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>

#include "obscura/appearance/background_model.h"
#include "obscura/core/error.h"

namespace obscura {

bool ShadowModelOptions::Check(std::string* error) const {
  if (!(min_attenuation > 0 && min_attenuation < max_attenuation && max_attenuation <= 1)) {
    *error = "shadow: need 0 < min_attenuation < max_attenuation <= 1";
    return false;
  }
  if (!(prior > 0 && prior < 1)) {
    *error = "shadow.prior must be in (0, 1), got " + std::to_string(prior);
    return false;
  }
  if (!(extra_sigma >= 0)) {
    *error = "shadow.extra_sigma must be >= 0 (8-bit levels)";
    return false;
  }
  return true;
}

cv::Mat ShadowLogLikelihood(const cv::Mat& bgr, const BackgroundModel& background,
                            const cv::Vec3f& gain_bgr, const ShadowModelOptions& options) {
  if (bgr.type() != CV_8UC3 || bgr.size() != background.Size())
    throw InputError("shadow model of camera '" + background.Source().camera_name +
                     "': frame must be 8-bit BGR of the model's size");
  const float a0 = static_cast<float>(options.min_attenuation);
  const float a1 = static_cast<float>(options.max_attenuation);
  const float s2 = static_cast<float>(options.extra_sigma * options.extra_sigma);
  const float log_sqrt_2pi_over_range =
      static_cast<float>(0.5 * std::log(2 * M_PI) - std::log(options.max_attenuation - options.min_attenuation));
  constexpr float kLog2Pi = 1.8378770664f;
  const cv::Mat& mean = background.Mean();
  const cv::Mat& var = background.Variance();
  cv::Mat out(bgr.size(), CV_32FC1);
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(y);
      const cv::Vec3f* mu = mean.ptr<cv::Vec3f>(y);
      const cv::Vec3f* v = var.ptr<cv::Vec3f>(y);
      float* dst = out.ptr<float>(y);
      for (int x = 0; x < bgr.cols; ++x) {
        float m[3], num = 0, den = 0;
        for (int c = 0; c < 3; ++c) {
          m[c] = gain_bgr[c] * mu[x][c];
          // α* by weighted least squares with the mid-range noise, then clamped to the range.
          const float w = 1.0f / (0.36f * v[x][c] + s2);
          num += w * src[x][c] * m[c];
          den += w * m[c] * m[c];
        }
        const float alpha = den > 0 ? std::clamp(num / den, a0, a1) : a0;
        float maha = 0, log_det = 0, fisher = 0;  // at α*: Σ* = α*² Σ + s² 1
        for (int c = 0; c < 3; ++c) {
          const float vs = alpha * alpha * v[x][c] + s2;
          const float d = src[x][c] - alpha * m[c];
          maha += d * d / vs;
          log_det += std::log(vs);
          fisher += m[c] * m[c] / vs;
        }
        // log N(I; α* m, Σ*) + log min(1, √(2π) σ_α / Δα), σ_α = fisher^-1/2.
        const float occam = std::min(0.0f, log_sqrt_2pi_over_range - 0.5f * std::log(std::max(fisher, 1e-12f)));
        dst[x] = -0.5f * (3 * kLog2Pi + log_det + maha) + occam;
      }
    }
  });
  return out;
}

}  // namespace obscura
