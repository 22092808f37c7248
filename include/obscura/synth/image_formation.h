// SPDX-License-Identifier: Apache-2.0
/// @file image_formation.h
/// @brief From linear radiance to an 8-bit camera image: optics blur, colour response, noise, JPEG.
///
/// Cameras are deliberately not colour calibrated: each has its own RGB gain and gamma, so the
/// same surface has different colours in different views. Order of operations, per camera:
///   1. Gaussian blur of the radiance (optics), sigma = blur_sigma_px;
///   2. v = exposure * gain_c * L (per channel c), clipped to [0, 1];
///   3. display encoding 255 * v^(1 / gamma_camera);
///   4. additive Gaussian sensor noise (noise_sigma grey levels), from a counter-based hash of
///      (seed, pixel, channel) so that it is identical for any thread count;
///   5. rounding to 8 bits, then optionally a JPEG encode/decode round trip (artefacts).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>

#include "obscura/synth/synth_spec.h"

namespace obscura::synth {

struct CameraResponse {
  Eigen::Vector3d gain_rgb = Eigen::Vector3d::Ones();
  double gamma = 2.2;
};

/// `radiance_rgb` is CV_32FC3 in RGB order; returns CV_8UC3 in OpenCV's BGR order.
cv::Mat FormImage(const cv::Mat& radiance_rgb, const CameraResponse& response, const ImagingSpec& imaging,
                  std::uint32_t noise_seed);

}  // namespace obscura::synth
