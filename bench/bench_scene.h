// SPDX-License-Identifier: Apache-2.0
/// @file bench_scene.h
/// @brief Analytic benchmark scenes for the volume module: capsule-shaped "people" in a box, seen by
///        a ring of cameras, with exact soft-edged silhouettes rendered by ray casting.
///
/// Presets mirror the synth presets' sizes: `plaza` (6 x 6 x 2.2 m, 9 cameras 720x480, 3 people)
/// and `courtyard` (40 x 40 x 4 m, 12 cameras 1280x720, 8 people), 2 cm voxels. A person is a
/// capsule (segment from 0.25 m to 1.55 m above the ground, radius 0.25 m). A pixel's mask value is
/// the coverage of a one-pixel linear ramp across the capsule's rim (soft, antialiased edges);
/// only pixels inside each capsule's projected bounding box are ray cast.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::bench {

struct Capsule {
  Eigen::Vector3d a_in_world, b_in_world;  // segment end points, metres
  double radius_m = 0.25;
};

struct BenchScene {
  std::string name;
  std::vector<Camera> cameras;
  VolumeSpec volume;
  std::vector<Capsule> people;
  std::vector<cv::Mat> masks;     // CV_8UC1 per camera
  std::vector<cv::Mat> evidence;  // CV_32FC1 per camera (EvidenceFromMask, P_d = 0.9)
};

inline Camera RingCamera(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                         double focal_px, int width, int height) {
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  cam.K << focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1;
  cam.dist << -0.05, 0.01, 0, 0, 0;  // mild barrel distortion, as the dataset-format example
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d(0, 0, 1)).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cam.cam_from_world_R.row(0) = x.transpose();
  cam.cam_from_world_R.row(1) = y.transpose();
  cam.cam_from_world_R.row(2) = z.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * centre;
  return cam;
}

/// Distance from the ray o + t d (t >= 0, |d| = 1) to the segment [a, b], and the ray parameter t
/// of the closest point.
inline double RaySegmentDistance(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, double* t_out) {
  const Eigen::Vector3d u = b - a, w = o - a;
  const double uu = u.dot(u), ud = u.dot(d), uw = u.dot(w), dw = d.dot(w);
  const double denom = uu - ud * ud;  // |d| = 1
  double s = denom > 1e-12 ? (uw - ud * dw) / denom : 0.0;  // segment parameter (unclamped)
  s = std::clamp(s, 0.0, 1.0);
  double t = std::max(0.0, (a + s * u - o).dot(d));
  s = std::clamp((o + t * d - a).dot(u) / uu, 0.0, 1.0);
  t = std::max(0.0, (a + s * u - o).dot(d));
  *t_out = t;
  return (o + t * d - (a + s * u)).norm();
}

inline cv::Mat RenderCapsules(const Camera& cam, const std::vector<Capsule>& people) {
  cv::Mat mask(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0));
  for (const Capsule& c : people) {
    // Projected bounding box of the capsule's axis-aligned box, grown by 2 px.
    const Eigen::Vector3d lo = c.a_in_world.cwiseMin(c.b_in_world) - Eigen::Vector3d::Constant(c.radius_m);
    const Eigen::Vector3d hi = c.a_in_world.cwiseMax(c.b_in_world) + Eigen::Vector3d::Constant(c.radius_m);
    double umin = 1e18, vmin = 1e18, umax = -1e18, vmax = -1e18;
    bool ok = true;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
      Eigen::Vector2d px;
      if (!cam.Project(p, &px)) { ok = false; break; }
      umin = std::min(umin, px.x()); umax = std::max(umax, px.x());
      vmin = std::min(vmin, px.y()); vmax = std::max(vmax, px.y());
    }
    if (!ok) { umin = vmin = 0; umax = cam.image_width; vmax = cam.image_height; }
    const int x0 = std::max(0, static_cast<int>(umin) - 2), x1 = std::min(cam.image_width - 1, static_cast<int>(umax) + 2);
    const int y0 = std::max(0, static_cast<int>(vmin) - 2), y1 = std::min(cam.image_height - 1, static_cast<int>(vmax) + 2);
    for (int v = y0; v <= y1; ++v)
      for (int u = x0; u <= x1; ++u) {
        const Ray ray = cam.PixelRay(Eigen::Vector2d(u, v));
        double t;
        const double dist = RaySegmentDistance(ray.origin_in_world, ray.direction_in_world, c.a_in_world, c.b_in_world, &t);
        if (t <= 0) continue;
        const double m = std::clamp(0.5 + (c.radius_m - dist) / (t / cam.K(0, 0)), 0.0, 1.0);
        uint8_t& out = mask.at<uint8_t>(v, u);
        out = std::max(out, static_cast<uint8_t>(std::lround(255.0 * m)));
      }
  }
  return mask;
}

/// half_extent_m: the box is [-h, h]^2 x [0, height_m]; cameras on a circle of radius ring_m at
/// camera_height_m look at the box centre at 1 m.
inline BenchScene MakeBenchScene(const std::string& name, double half_extent_m, double height_m, int n_cameras,
                                 int width, int height, double ring_m, double camera_height_m, double focal_px,
                                 int n_people, unsigned seed) {
  BenchScene s;
  s.name = name;
  s.volume.min_m = Eigen::Vector3d(-half_extent_m, -half_extent_m, 0.0);
  s.volume.max_m = Eigen::Vector3d(half_extent_m, half_extent_m, height_m);
  s.volume.voxel_size_m = 0.02;
  for (int i = 0; i < n_cameras; ++i) {
    const double a = 2.0 * M_PI * i / n_cameras;
    s.cameras.push_back(RingCamera("cam" + std::to_string(i),
                                   Eigen::Vector3d(ring_m * std::cos(a), ring_m * std::sin(a), camera_height_m),
                                   Eigen::Vector3d(0, 0, 1.0), focal_px, width, height));
  }
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> pos(-0.7 * half_extent_m, 0.7 * half_extent_m);
  while (static_cast<int>(s.people.size()) < n_people) {
    const Eigen::Vector3d g(pos(gen), pos(gen), 0.0);
    bool apart = true;
    for (const Capsule& c : s.people) apart &= (c.a_in_world - g).head<2>().norm() > 0.8;
    if (!apart) continue;
    s.people.push_back({g + Eigen::Vector3d(0, 0, 0.25), g + Eigen::Vector3d(0, 0, 1.55), 0.25});
  }
  const SilhouetteSensorOptions sensor;
  for (const Camera& cam : s.cameras) {
    s.masks.push_back(RenderCapsules(cam, s.people));
    s.evidence.push_back(EvidenceFromMask(s.masks.back(), sensor));
  }
  return s;
}

/// `plaza`: 6 x 6 x 2.2 m at 2 cm (300 x 300 x 111 voxels), 9 cameras 720x480, 3 people.
inline BenchScene MakePlaza() { return MakeBenchScene("plaza", 3.0, 2.2, 9, 720, 480, 6.0, 3.0, 520.0, 3, 1); }

/// `courtyard`: 40 x 40 x 4 m at 2 cm (2001 x 2001 x 201 voxels = 805 M), 12 cameras 1280x720,
/// 8 people.
inline BenchScene MakeCourtyard() {
  return MakeBenchScene("courtyard", 20.0, 4.0, 12, 1280, 720, 30.0, 8.0, 900.0, 8, 2);
}

}  // namespace obscura::bench
