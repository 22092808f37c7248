// SPDX-License-Identifier: Apache-2.0
/// @file image_formation.h
/// @brief From linear radiance to an 8-bit camera image: optics blur, colour response, noise, JPEG.
///
/// Cameras are deliberately not colour calibrated: each has its own RGB gain and gamma, so the
/// same surface has different colours in different views. Order of operations, per camera:
///   1. Gaussian blur of the radiance (optics), sigma = blur_sigma_px;
///   2. v = exposure * gain_c(t) * vignette(u, v) * L (per channel c), clipped to [0, 1], where
///      gain_c(t) drifts with the white balance (GainAt) and vignette = 1 - vignetting * (r / r_corner)^2;
///   3. display encoding b + (255 - b) * v^(1 / gamma_camera), b = the camera's black level;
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
  Eigen::Vector3d gain_rgb = Eigen::Vector3d::Ones();  // at t = 0 (and for the background frames)
  double gamma = 2.2;
  Eigen::Vector3d wb_phase_rad = Eigen::Vector3d::Zero();  // white balance drift, per channel
  Eigen::Vector3d wb_period_s = Eigen::Vector3d::Constant(6.0);
  double black_level = 0.0;  // 8-bit levels: the encoded value is b + (255 - b) / 255 * v
};

/// The camera's channel gains at time t: gain_rgb * (1 + wb_drift * (sin(2 pi t / period + phase)
/// - sin(phase))), so that gain(0) = gain_rgb (the background frames' white balance).
Eigen::Vector3d GainAt(const CameraResponse& response, const ImagingSpec& imaging, double time_s);

/// `radiance_rgb` is CV_32FC3 in RGB order; returns CV_8UC3 in OpenCV's BGR order.
cv::Mat FormImage(const cv::Mat& radiance_rgb, const CameraResponse& response, const ImagingSpec& imaging,
                  std::uint32_t noise_seed);

}  // namespace obscura::synth
