// SPDX-License-Identifier: Apache-2.0
/// @file background_variance_prior.h
/// @brief Posterior predictive variance of a background learned from few frames (issue #21).
///
/// n frames give per pixel and channel the population variance s² (divided by n). With a scaled
/// inverse-χ² prior on σ² of ν pseudo-frames centred on v0 = the image's median of the unbiased
/// variance of that channel (sensor noise is about the same at every pixel of a camera), the
/// posterior mean is
///   σ̂² = (n s² + ν v0) / (n - 1 + ν),
/// and a new frame deviates from the n-frame mean with variance σ̂² (1 + 1/n). The returned map
/// is that predictive variance (before the model's floor).
#pragma once

#include <opencv2/core.hpp>

namespace obscura {

/// `population_variance`: CV_32FC3 (divided by n); `frames` = n >= 2; `prior_frames` = ν > 0.
cv::Mat PredictiveBackgroundVariance(const cv::Mat& population_variance, int frames, double prior_frames);

}  // namespace obscura
