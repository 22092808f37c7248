// SPDX-License-Identifier: Apache-2.0
/// @file color_compensation.cc
/// @brief Robust per-channel gain: all-pixel median of ratios, then medians over inliers.
#include "obscura/appearance/color_compensation.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "appearance/upper_median.h"
#include "obscura/appearance/background_model.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {

bool ColorCompensationOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& what) {
    *error = "compensation." + what;
    return false;
  };
  if (iterations < 0) return fail("iterations must be >= 0");
  if (!(inlier_mahalanobis > 0)) return fail("inlier_mahalanobis must be > 0");
  if (!(min_level >= 0 && max_level <= 255 && min_level < max_level))
    return fail("min_level/max_level must satisfy 0 <= min_level < max_level <= 255");
  if (!(min_gain > 0 && min_gain < 1 && max_gain > 1)) return fail("need 0 < min_gain < 1 < max_gain");
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1))
    return fail("min_inlier_fraction must be in [0, 1]");
  if (sample_stride < 1) return fail("sample_stride must be >= 1");
  return true;
}

ColorCompensation EstimateColorCompensation(const cv::Mat& bgr, const BackgroundModel& background,
                                            const ColorCompensationOptions& options) {
  ColorCompensation result;
  if (!options.enabled) return result;
  CheckOptions(options, "colour compensation options");
  if (bgr.type() != CV_8UC3 || bgr.size() != background.Size())
    throw InputError("colour compensation for camera '" + background.Source().camera_name +
                     "': frame must be 8-bit BGR of the model's size");

  const cv::Mat& mean = background.Mean();
  const cv::Mat& var = background.Variance();
  const float lo = static_cast<float>(options.min_level), hi = static_cast<float>(options.max_level);
  const int stride = options.sample_stride;

  // Usable samples, gathered once: frame value, model mean, model inverse variance.
  struct Sample {
    cv::Vec3f value, mean, inv_var;
  };
  std::vector<Sample> samples;
  samples.reserve(static_cast<size_t>(bgr.rows / stride + 1) * (bgr.cols / stride + 1));
  for (int y = 0; y < bgr.rows; y += stride) {
    const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3f* mu = mean.ptr<cv::Vec3f>(y);
    const cv::Vec3f* v = var.ptr<cv::Vec3f>(y);
    for (int x = 0; x < bgr.cols; x += stride) {
      bool usable = true;
      for (int c = 0; c < 3; ++c)
        usable = usable && src[x][c] >= lo && src[x][c] <= hi && mu[x][c] >= lo && mu[x][c] <= hi;
      if (!usable) continue;
      samples.push_back({cv::Vec3f(src[x][0], src[x][1], src[x][2]), mu[x],
                         cv::Vec3f(1.f / v[x][0], 1.f / v[x][1], 1.f / v[x][2])});
    }
  }
  result.pixels_usable = static_cast<long>(samples.size());
  if (samples.empty()) return result;

  std::vector<float> ratios[3];
  for (auto& r : ratios) r.reserve(samples.size());
  // Stage 1: median of I_c / μ_c over every usable pixel.
  for (const Sample& s : samples)
    for (int c = 0; c < 3; ++c) ratios[c].push_back(s.value[c] / s.mean[c]);
  cv::Vec3f gain;
  for (int c = 0; c < 3; ++c) gain[c] = appearance_internal::UpperMedian(&ratios[c]);
  long used = result.pixels_usable;

  // Stage 2: medians over the pixels that match the compensated model.
  const float gate2 = static_cast<float>(options.inlier_mahalanobis * options.inlier_mahalanobis);
  for (int it = 0; it < options.iterations; ++it) {
    for (auto& r : ratios) r.clear();
    for (const Sample& s : samples) {
      float d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const float d = s.value[c] - gain[c] * s.mean[c];
        d2 += d * d * s.inv_var[c];
      }
      if (d2 > gate2) continue;
      for (int c = 0; c < 3; ++c) ratios[c].push_back(s.value[c] / s.mean[c]);
    }
    used = static_cast<long>(ratios[0].size());
    if (used < options.min_inlier_fraction * result.pixels_usable || used == 0) {
      spdlog::debug("colour compensation, camera '{}': only {} of {} pixels match the model",
                    background.Source().camera_name, used, result.pixels_usable);
      return result;
    }
    for (int c = 0; c < 3; ++c) gain[c] = appearance_internal::UpperMedian(&ratios[c]);
  }
  for (int c = 0; c < 3; ++c)
    if (!(gain[c] >= options.min_gain && gain[c] <= options.max_gain)) {
      spdlog::debug("colour compensation, camera '{}': gain ({:.3f}, {:.3f}, {:.3f}) out of range",
                    background.Source().camera_name, gain[0], gain[1], gain[2]);
      return result;
    }
  result.gain_bgr = gain;
  result.valid = true;
  result.pixels_used = used;
  return result;
}

}  // namespace obscura
