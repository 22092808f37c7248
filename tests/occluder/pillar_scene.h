// SPDX-License-Identifier: Apache-2.0
/// @file pillar_scene.h
/// @brief Test helper: the analytic scene of the occluder tests. A vertical cylinder (pillar) at
///        the origin, a person (vertical capsule) walking on a circle around it, a ring of cameras
///        looking at the centre. Silhouettes are rendered exactly by ray casting (the person is
///        hidden where the pillar is in front); the dynamic posterior is a small dense
///        probabilistic hull (eq. 24) evaluated at voxel centres.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::testing {

struct PillarScene {
  double pillar_radius_m = 0.3;
  double pillar_height_m = 2.2;
  double person_radius_m = 0.2;
  double person_height_m = 1.7;
  double orbit_radius_m = 0.8;
  int frames_per_orbit = 24;
  int num_cameras = 8;
  double ring_radius_m = 4.0;
  double camera_height_m = 2.2;
  int width = 200, height = 150;
  double focal_px = 150;
  VolumeSpec volume;  // set by Build()
  std::vector<Camera> cameras;

  /// Fills `cameras` and `volume` (x, y in [-1.4, 1.4], z in [0, 2.2], voxel_size_m = res).
  void Build(double voxel_size_m);
  /// Person base centre (x, y, 0) at a frame: angle 2 pi frame / frames_per_orbit, starting on
  /// the +x axis, turned by phase_rad.
  Eigen::Vector3d PersonAt(int frame, double phase_rad = 0) const;
  /// 8-bit mask of the person (255) as camera `i` sees it; the pillar hides it if with_pillar.
  cv::Mat RenderMask(int i, const Eigen::Vector3d& person, bool with_pillar) const;
  /// Ray parameter of the first hit of the person / pillar along origin + t dir (t > 0), or +inf.
  double HitPerson(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                   const Eigen::Vector3d& person) const;
  double HitPillar(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  bool InsidePillar(const Eigen::Vector3d& p, double dilation_m = 0) const;
  bool InsidePerson(const Eigen::Vector3d& p, const Eigen::Vector3d& person) const;
};

/// A camera at `center` looking at `target`, x right, y down (image), square pixels.
Camera LookAtCamera(const Eigen::Vector3d& center, const Eigen::Vector3d& target, int width,
                    int height, double focal_px, const std::string& name);

/// Dense probabilistic hull on `volume`: logit p = Σ_i e_i(x_i) over the views that see the
/// voxel centre (prior 0.5), with e_i the per-view evidence map; `adjust(view, pixel, depth, e)`
/// may rewrite the evidence (occlusion reasoning). Returns p per voxel, index i fastest.
std::vector<float> DenseHull(
    const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
    const VolumeSpec& volume,
    const std::function<float(int view, int pixel, float depth, float e)>& adjust = nullptr);

}  // namespace obscura::testing

namespace obscura::testing {

/// One orbit of the person around the pillar: per frame the dense hull (on scene.volume) and
/// the per-view foreground shares of the rendered masks.
struct PillarWalk {
  PillarScene scene;
  std::vector<std::vector<float>> hull;               // per frame, dense on scene.volume
  std::vector<std::vector<float>> exact_occupancy;    // per frame: 0.99 inside the person, else 0
  std::vector<std::vector<cv::Mat>> foreground_share;  // per frame, per view
  std::vector<Eigen::Vector3d> person;                // per frame
};

/// Built once per process (the tests share it). Voxel size 4 cm, 24 frames.
const PillarWalk& SharedPillarWalk();

}  // namespace obscura::testing
