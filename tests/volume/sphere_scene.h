// SPDX-License-Identifier: Apache-2.0
/// @file sphere_scene.h
/// @brief Analytic test scene for the volume module: a sphere seen by small pinhole cameras, with
///        exact silhouette masks rendered by ray casting and a brute-force visual hull.
///
/// Cameras (160 x 120, f = 140 px, 3 m from the origin) look at the origin from +-x, +-y, +-z and two
/// diagonals, so that the whole 64^3 test volume (2 cm voxels, [-0.64, 0.62]^3) is inside every
/// image. A pixel is inside the silhouette iff its viewing ray passes within `radius` of the centre
/// (soft masks: a one-pixel linear ramp across the rim).
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::testing {

inline Camera LookAtCamera(const std::string& name, const Eigen::Vector3d& centre_in_world,
                           const Eigen::Vector3d& target_in_world, double focal_px, int width, int height) {
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  cam.K << focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1;
  const Eigen::Vector3d z = (target_in_world - centre_in_world).normalized();
  Eigen::Vector3d up(0, 0, 1);
  if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cam.cam_from_world_R.row(0) = x.transpose();
  cam.cam_from_world_R.row(1) = y.transpose();
  cam.cam_from_world_R.row(2) = z.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * centre_in_world;
  return cam;
}

struct SphereScene {
  std::vector<Camera> cameras;
  VolumeSpec volume;
  Eigen::Vector3d centre_in_world = Eigen::Vector3d(0.03, -0.05, 0.02);
  double radius_m = 0.35;
  double camera_distance_m = 3.0;
  double focal_px = 140.0;
};

inline SphereScene MakeSphereScene() {
  SphereScene s;
  s.volume.min_m = Eigen::Vector3d::Constant(-0.64);
  s.volume.max_m = Eigen::Vector3d::Constant(0.62);
  s.volume.voxel_size_m = 0.02;
  const std::vector<Eigen::Vector3d> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                             {0, 0, 1}, {0, 0, -1}, {1, 1, 1}, {-1, 1, 0.5}};
  for (size_t i = 0; i < dirs.size(); ++i)
    s.cameras.push_back(LookAtCamera("cam" + std::to_string(i), dirs[i].normalized() * s.camera_distance_m,
                                     Eigen::Vector3d::Zero(), s.focal_px, 160, 120));
  return s;
}

/// Mask of the sphere in `cam` (8-bit, 255 inside). soft: linear ramp one pixel wide across the rim.
inline cv::Mat RenderSphereMask(const Camera& cam, const Eigen::Vector3d& centre, double radius, bool soft) {
  cv::Mat mask(cam.image_height, cam.image_width, CV_8UC1);
  for (int v = 0; v < cam.image_height; ++v)
    for (int u = 0; u < cam.image_width; ++u) {
      const Ray ray = cam.PixelRay(Eigen::Vector2d(u, v));
      const Eigen::Vector3d oc = centre - ray.origin_in_world;
      const double t = oc.dot(ray.direction_in_world);
      const double dist = (oc - t * ray.direction_in_world).norm();
      double m = (t > 0 && dist < radius) ? 1.0 : 0.0;
      if (soft && t > 0) {
        const double pixel_m = t / cam.K(0, 0);  // one pixel at the sphere's depth
        m = std::clamp(0.5 + (radius - dist) / pixel_m, 0.0, 1.0);
      }
      mask.at<uint8_t>(v, u) = static_cast<uint8_t>(std::lround(255.0 * m));
    }
  return mask;
}

/// Number of views in which the centre of voxel ijk projects (nearest pixel) onto a mask pixel
/// >= 128, and the number of views that see it at all (Camera::Project, the reference).
inline void CountViews(const std::vector<Camera>& cams, const std::vector<cv::Mat>& masks, const VolumeSpec& volume,
                       const Eigen::Vector3i& ijk, int* inside, int* seen) {
  *inside = *seen = 0;
  for (size_t c = 0; c < cams.size(); ++c) {
    Eigen::Vector2d px;
    if (!cams[c].Project(volume.VoxelCenter(ijk), &px) || !cams[c].InImage(px)) continue;
    ++*seen;
    const int x = static_cast<int>(std::floor(px.x() + 0.5)), y = static_cast<int>(std::floor(px.y() + 0.5));
    if (masks[c].at<uint8_t>(y, x) >= 128) ++*inside;
  }
}

/// Evidence maps of binary/soft masks under `sensor` (EvidenceFromMask per view).
inline std::vector<cv::Mat> EvidenceFromMasks(const std::vector<cv::Mat>& masks, const SilhouetteSensorOptions& sensor) {
  std::vector<cv::Mat> ev;
  for (const cv::Mat& m : masks) ev.push_back(EvidenceFromMask(m, sensor));
  return ev;
}

/// Calls fn(ijk) for every finest voxel of `v` (z innermost).
template <typename Fn>
void ForEachVoxel(const VolumeSpec& v, const Fn& fn) {
  const Eigen::Vector3i lo = v.IndexMin(), hi = v.IndexMax();
  for (int i = lo.x(); i <= hi.x(); ++i)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int k = lo.z(); k <= hi.z(); ++k) fn(Eigen::Vector3i(i, j, k));
}

}  // namespace obscura::testing
