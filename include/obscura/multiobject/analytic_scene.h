// SPDX-License-Identifier: Apache-2.0
/// @file analytic_scene.h
/// @brief Analytic multi-person scenes for tests and benchmarks: vertical cylinders of uniform
///        colour seen by a ring of pinhole cameras, rendered by exact ray casting (inter-occlusion
///        included) over a textured background with Gaussian noise.
///
/// The background image of each camera is a deterministic checkerboard of two grey levels; its
/// per-pixel model is that mean with σ = noise_sigma (floored at 4), so log L_∅ is exact. Person
/// colour models are single Gaussians around the person's colour (UniformColorModel).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/appearance/color_gmm.h"
#include "obscura/core/camera.h"

namespace obscura::multiobject {

struct AnalyticPerson {
  int label = 1;
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double radius_m = 0.2;
  double height_m = 1.7;
  cv::Vec3b bgr = cv::Vec3b(40, 40, 200);
  bool Contains(const Eigen::Vector3d& p) const {
    return p.z() >= 0 && p.z() <= height_m && (p.head<2>() - center_xy_m).norm() <= radius_m;
  }
};

/// `count` cameras on a horizontal circle of radius ring_radius_m at height_m, all looking at
/// look_at, with focal length focal_px and the principal point at the image centre.
std::vector<Camera> MakeRingCameras(int count, double ring_radius_m, double height_m,
                                    const Eigen::Vector3d& look_at, int width, int height,
                                    double focal_px);

struct AnalyticViews {
  std::vector<cv::Mat> bgr;             ///< 8UC3
  std::vector<cv::Mat> log_background;  ///< CV_32FC1, log N(I; μ_B, σ²) per (8-bit level)^3
  std::vector<cv::Mat> visible_label;   ///< CV_32SC1, label of the first person hit, 0 if none
};

AnalyticViews RenderAnalyticViews(const std::vector<Camera>& cameras,
                                  const std::vector<AnalyticPerson>& persons, double noise_sigma,
                                  uint64_t seed);

/// Label of the person containing p (0 if none).
int TrueLabelAt(const std::vector<AnalyticPerson>& persons, const Eigen::Vector3d& p);

/// A one-component colour model around `bgr` with σ = sigma (8-bit levels), for camera `camera`.
ColorGmm UniformColorModel(const cv::Vec3b& bgr, double sigma, int label, const std::string& camera);

}  // namespace obscura::multiobject
