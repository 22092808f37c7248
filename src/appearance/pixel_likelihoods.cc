// SPDX-License-Identifier: Apache-2.0
/// @file pixel_likelihoods.cc
/// @brief Likelihood maps of one frame and view: compensated background, uniform, object GMMs.
#include "obscura/appearance/pixel_likelihoods.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <stdexcept>

namespace obscura {

bool PixelLikelihoodOptions::Check(std::string* error) const {
  if (!compensation.Check(error)) return false;
  if (background_neighborhood_radius_px < 0 || background_neighborhood_radius_px > 5) {
    *error = "background_neighborhood_radius_px must be in [0, 5], got " +
             std::to_string(background_neighborhood_radius_px);
    return false;
  }
  if (!shadow.Check(error)) return false;
  if (!(neighborhood_skip_margin >= 0)) {
    *error = "neighborhood_skip_margin must be >= 0 (nats), got " + std::to_string(neighborhood_skip_margin);
    return false;
  }
  return true;
}

cv::Mat BackgroundLogLikelihood(const cv::Mat& bgr, const BackgroundModel& background,
                                const cv::Vec3f& gain_bgr, const PixelLikelihoodOptions& options,
                                double max_log_foreground) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument(error);
  cv::Mat log_gauss = background.LogLikelihood(
      bgr, gain_bgr, options.background_neighborhood_radius_px,
      static_cast<float>(max_log_foreground + options.neighborhood_skip_margin));
  if (!options.shadow.enabled) return log_gauss;
  const cv::Mat log_shadow = ShadowLogLikelihood(bgr, background, gain_bgr, options.shadow);
  // L_∅ = (1 - p_s) L_gauss + p_s L_sh, by log-sum-exp.
  const float log_keep = static_cast<float>(std::log1p(-options.shadow.prior));
  const float log_ps = static_cast<float>(std::log(options.shadow.prior));
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* g = log_gauss.ptr<float>(y);
      const float* sh = log_shadow.ptr<float>(y);
      for (int x = 0; x < bgr.cols; ++x) {
        const float a = log_keep + g[x], b = log_ps + sh[x];
        g[x] = a > b ? a + std::log1p(std::exp(b - a)) : b + std::log1p(std::exp(a - b));
      }
    }
  });
  return log_gauss;
}

PixelLikelihoods ComputePixelLikelihoods(const cv::Mat& bgr, const BackgroundModel& background,
                                         const std::vector<const ColorGmm*>& objects,
                                         const PixelLikelihoodOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument(error);
  PixelLikelihoods out;
  out.compensation = EstimateColorCompensation(bgr, background, options.compensation);
  // L_∅(I) = N(I; g ⊙ μ_B, Σ_B) (method "Inputs", with the gain of color_compensation.h).
  double max_log_foreground = out.log_uniform;
  for (const ColorGmm* gmm : objects) {
    if (gmm == nullptr) throw std::invalid_argument("ComputePixelLikelihoods: null object model");
    max_log_foreground = std::max(max_log_foreground, gmm->LogDensityUpperBound());
  }
  out.log_background =
      BackgroundLogLikelihood(bgr, background, out.compensation.gain_bgr, options, max_log_foreground);
  out.log_objects.reserve(objects.size());
  for (const ColorGmm* gmm : objects) out.log_objects.push_back(gmm->LogLikelihood(bgr));  // L_k = C_i^k

  return out;
}

}  // namespace obscura
