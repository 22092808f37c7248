// SPDX-License-Identifier: Apache-2.0
/// @file pixel_likelihoods.cc
/// @brief Likelihood maps of one frame and view: compensated background, uniform, object GMMs.
#include "obscura/appearance/pixel_likelihoods.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <stdexcept>

#include "appearance/evidence_kernels.h"
#include "obscura/core/options_error.h"
#include "obscura/appearance/shadow_texture.h"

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
                                double max_log_foreground, const cv::Mat& max_log_foreground_map) {
  CheckOptions(options, "pixel likelihood options");
  const bool per_pixel = !max_log_foreground_map.empty();
  const float margin = static_cast<float>(options.neighborhood_skip_margin);
  const float accept = per_pixel ? margin : static_cast<float>(max_log_foreground) + margin;
  cv::Mat log_gauss = background.LogLikelihood(bgr, gain_bgr, options.background_neighborhood_radius_px,
                                               accept, max_log_foreground_map);
  if (!options.shadow.enabled) return log_gauss;
  // Where the Gaussian alone beats every foreground model by the margin, adding the shadow term
  // cannot change the evidence: skipped (same rule as the window search).
  const float skip_at = accept - static_cast<float>(std::log1p(-options.shadow.prior));
  cv::Mat log_shadow =
      per_pixel ? ShadowLogLikelihood(bgr, background, gain_bgr, options.shadow,
                                      log_gauss - max_log_foreground_map, skip_at)
                : ShadowLogLikelihood(bgr, background, gain_bgr, options.shadow, log_gauss, skip_at);
  // Texture consistency (shadow_texture.h): no shadow or relit branch where the frame's texture
  // contradicts the background's.
  if (options.shadow.texture_gate)
    log_shadow.setTo(-std::numeric_limits<float>::infinity(), ShadowTextureMismatch(bgr, background, options.shadow));
  // L_∅ = (1 - p_s) L_gauss + p_s L_sh, by log-sum-exp.
  const float log_keep = static_cast<float>(std::log1p(-options.shadow.prior));
  const float log_ps = static_cast<float>(std::log(options.shadow.prior));
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {  // skipped pixels (sh = -inf): log_keep + g exactly
      int x_begin = 0, x_end = 0;  // outside the volume's footprint L_∅ stays the Gaussian's peak
      background.Footprint().Span(y, bgr.cols, &x_begin, &x_end);
      appearance_internal::AddShadowRow(log_shadow.ptr<float>(y) + x_begin, log_keep, log_ps,
                                        log_gauss.ptr<float>(y) + x_begin, x_end - x_begin);
    }
  });
  return log_gauss;
}

PixelLikelihoods ComputePixelLikelihoods(const cv::Mat& bgr, const BackgroundModel& background,
                                         const std::vector<const ColorGmm*>& objects,
                                         const PixelLikelihoodOptions& options) {
  CheckOptions(options, "pixel likelihood options");
  PixelLikelihoods out;
  out.compensation = EstimateColorCompensation(bgr, background, options.compensation);
  // L_∅(I) = N(I; g ⊙ μ_B, Σ_B) (method "Inputs", with the gain of color_compensation.h).
  out.footprint = background.Footprint();  // maps evaluated there only (pixel_footprint.h)
  out.log_objects.reserve(objects.size());
  cv::Mat max_log_foreground;  // max(log L_U, log L_k) per pixel, only with object models
  for (const ColorGmm* gmm : objects) {
    if (gmm == nullptr) throw std::invalid_argument("ComputePixelLikelihoods: null object model");
    out.log_objects.push_back(gmm->LogLikelihood(bgr, out.footprint));  // L_k(I) = C_i^k(I)
    max_log_foreground = max_log_foreground.empty()
                             ? cv::max(out.log_objects.back(), out.log_uniform)
                             : cv::max(max_log_foreground, out.log_objects.back());
  }
  out.log_background = BackgroundLogLikelihood(bgr, background, out.compensation.gain_bgr, options,
                                               out.log_uniform, max_log_foreground);

  return out;
}

}  // namespace obscura
