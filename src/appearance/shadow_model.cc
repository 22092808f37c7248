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
  if (texture_window_px < 1 || texture_window_px > 10 || !(texture_min_snr > 0) ||
      !(texture_min_ncc > -1 && texture_min_ncc < 1)) {
    *error = "shadow: need texture_window_px in [1, 10], texture_min_snr > 0, texture_min_ncc in (-1, 1)";
    return false;
  }
  if (!(extra_sigma >= 0)) {
    *error = "shadow.extra_sigma must be >= 0 (8-bit levels)";
    return false;
  }
  return true;
}

cv::Mat ShadowLogLikelihood(const cv::Mat& bgr, const BackgroundModel& background,
                            const cv::Vec3f& gain_bgr, const ShadowModelOptions& options,
                            const cv::Mat& skip_map, float skip_at_least) {
  if (bgr.type() != CV_8UC3 || bgr.size() != background.Size())
    throw InputError("shadow model of camera '" + background.Source().camera_name +
                     "': frame must be 8-bit BGR of the model's size");
  CV_Assert(skip_map.empty() || (skip_map.type() == CV_32FC1 && skip_map.size() == bgr.size()));
  const float a0 = static_cast<float>(options.min_attenuation);
  const float a1 = static_cast<float>(options.max_attenuation);
  const float s2 = static_cast<float>(options.extra_sigma * options.extra_sigma);
  // min(1, √(2π) σ_α / Δα) = 1 / √max(1, fisher Δα² / 2π), fisher = 1 / σ_α².
  const float range_factor = static_cast<float>(std::pow(options.max_attenuation - options.min_attenuation, 2) / (2 * M_PI));
  // Relit branch (shadow_model.h): β ∈ [b0, b1] = [1 / max_attenuation, 1 / min_attenuation].
  const bool relit = options.relit;
  const float b0 = static_cast<float>(1.0 / options.max_attenuation);
  const float b1 = static_cast<float>(1.0 / options.min_attenuation);
  const float relit_range_factor = static_cast<float>(std::pow(1.0 / options.min_attenuation - 1.0 / options.max_attenuation, 2) / (2 * M_PI));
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
      const float* skip = skip_map.empty() ? nullptr : skip_map.ptr<float>(y);
      // Outside the volume's footprint the term is not evaluated (-inf, as a skipped pixel).
      int x_begin = 0, x_end = bgr.cols;
      background.Footprint().Span(y, bgr.cols, &x_begin, &x_end);
      std::fill(dst, dst + x_begin, -INFINITY);
      std::fill(dst + x_end, dst + bgr.cols, -INFINITY);
      for (int x = x_begin; x < x_end; ++x) {
        if (skip != nullptr && skip[x] >= skip_at_least) {
          dst[x] = -INFINITY;
          continue;
        }
        float m[3], num = 0, den = 0;
        for (int c = 0; c < 3; ++c) {
          m[c] = gain_bgr[c] * mu[x][c];
          // α* by weighted least squares with the mid-range noise, then clamped to the range.
          const float w = 1.0f / (0.36f * v[x][c] + s2);
          num += w * src[x][c] * m[c];
          den += w * m[c] * m[c];
        }
        const bool brighter = relit && den > 0 && num > den;  // unclamped α* > 1: the relit branch
        if (brighter && (src[x][0] == 255 || src[x][1] == 255 || src[x][2] == 255)) {
          // β* from the unclipped channels only (a channel at 255 only says β m_c >= 255).
          float n2 = 0, d2 = 0;
          for (int c = 0; c < 3; ++c) {
            if (src[x][c] == 255) continue;
            const float w = 1.0f / (0.36f * v[x][c] + s2);
            n2 += w * src[x][c] * m[c];
            d2 += w * m[c] * m[c];
          }
          if (d2 > 0) num = n2, den = d2;
        }
        const float alpha = den > 0 ? (brighter ? std::clamp(num / den, b0, b1) : std::clamp(num / den, a0, a1)) : a0;
        float maha = 0, det = 1, fisher = 0;  // at α*: Σ* = α*² Σ + s² 1
        for (int c = 0; c < 3; ++c) {
          const float vs = alpha * alpha * v[x][c] + s2;
          const float pred = alpha * m[c];
          // A channel clipped at 255 agrees with any prediction above it (only β > 1 reaches there).
          const float d = src[x][c] == 255 && pred > 255.0f ? 0.0f : src[x][c] - pred;
          maha += d * d / vs;
          det *= vs;
          fisher += m[c] * m[c] / vs;
        }
        // log N(I; α* m, Σ*) + log min(1, √(2π) σ_α / Δα), with one log per pixel.
        dst[x] = -0.5f * (3 * kLog2Pi + maha +
                          std::log(det * std::max(1.0f, fisher * (brighter ? relit_range_factor : range_factor))));
      }
    }
  });
  return out;
}

}  // namespace obscura
