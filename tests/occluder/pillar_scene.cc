// SPDX-License-Identifier: Apache-2.0
/// @file pillar_scene.cc
/// @brief Ray casting and the dense hull of the analytic pillar scene.
#include "occluder/pillar_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace obscura::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest t > 0 with |(o + t d)_xy - c_xy| = r and z(t) in [z0, z1] (side of a vertical cylinder).
double HitCylinderSide(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector2d& c,
                       double r, double z0, double z1) {
  const Eigen::Vector2d oc = o.head<2>() - c;
  const Eigen::Vector2d dd = d.head<2>();
  const double a = dd.squaredNorm(), b = 2 * oc.dot(dd), cc = oc.squaredNorm() - r * r;
  if (a < 1e-15) return kInf;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return kInf;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    if (t <= 1e-9) continue;
    const double z = o.z() + t * d.z();
    if (z >= z0 && z <= z1) return t;
  }
  return kInf;
}

double HitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double a = d.squaredNorm(), b = 2 * oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return kInf;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)})
    if (t > 1e-9) return t;
  return kInf;
}

// Cap disk at height z (centre c, radius r).
double HitDisk(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector2d& c, double r, double z) {
  if (std::abs(d.z()) < 1e-15) return kInf;
  const double t = (z - o.z()) / d.z();
  if (t <= 1e-9) return kInf;
  const Eigen::Vector3d p = o + t * d;
  return (p.head<2>() - c).squaredNorm() <= r * r ? t : kInf;
}

}  // namespace

Camera LookAtCamera(const Eigen::Vector3d& center, const Eigen::Vector3d& target, int width,
                    int height, double focal_px, const std::string& name) {
  const Eigen::Vector3d f = (target - center).normalized();
  const Eigen::Vector3d r = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d d = f.cross(r);
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  cam.K << focal_px, 0, 0.5 * width - 0.5, 0, focal_px, 0.5 * height - 0.5, 0, 0, 1;
  cam.cam_from_world_R.row(0) = r.transpose();
  cam.cam_from_world_R.row(1) = d.transpose();
  cam.cam_from_world_R.row(2) = f.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * center;
  return cam;
}

void PillarScene::Build(double voxel_size_m) {
  volume.min_m = Eigen::Vector3d(-1.4, -1.4, 0.0);
  volume.max_m = Eigen::Vector3d(1.4, 1.4, 2.2);
  volume.voxel_size_m = voxel_size_m;
  cameras.clear();
  for (int i = 0; i < num_cameras; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / num_cameras;
    const Eigen::Vector3d c(ring_radius_m * std::cos(a), ring_radius_m * std::sin(a), camera_height_m);
    cameras.push_back(LookAtCamera(c, Eigen::Vector3d(0, 0, 1.0), width, height, focal_px,
                                   "cam" + std::to_string(i)));
  }
}

Eigen::Vector3d PillarScene::PersonAt(int frame, double phase_rad) const {
  const double a = 2 * M_PI * frame / frames_per_orbit + phase_rad;
  return Eigen::Vector3d(orbit_radius_m * std::cos(a), orbit_radius_m * std::sin(a), 0.0);
}

double PillarScene::HitPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              const Eigen::Vector3d& person) const {
  const double r = person_radius_m;
  const Eigen::Vector3d a(person.x(), person.y(), r), b(person.x(), person.y(), person_height_m - r);
  double t = HitCylinderSide(o, d, person.head<2>(), r, a.z(), b.z());
  t = std::min(t, HitSphere(o, d, a, r));
  t = std::min(t, HitSphere(o, d, b, r));
  return t;
}

double PillarScene::HitPillar(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  const Eigen::Vector2d c(0, 0);
  double t = HitCylinderSide(o, d, c, pillar_radius_m, 0.0, pillar_height_m);
  t = std::min(t, HitDisk(o, d, c, pillar_radius_m, pillar_height_m));
  return t;
}

bool PillarScene::InsidePillar(const Eigen::Vector3d& p, double dilation_m) const {
  return p.head<2>().norm() <= pillar_radius_m + dilation_m && p.z() >= -dilation_m &&
         p.z() <= pillar_height_m + dilation_m;
}

bool PillarScene::InsidePerson(const Eigen::Vector3d& p, const Eigen::Vector3d& person) const {
  const double r = person_radius_m;
  const double z = std::clamp(p.z(), r, person_height_m - r);
  return (p - Eigen::Vector3d(person.x(), person.y(), z)).norm() <= r;
}

cv::Mat PillarScene::RenderMask(int i, const Eigen::Vector3d& person, bool with_pillar) const {
  const Camera& cam = cameras[i];
  cv::Mat mask(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < cam.image_height; ++v)
    for (int u = 0; u < cam.image_width; ++u) {
      const Ray ray = cam.PixelRay(Eigen::Vector2d(u, v));
      const double tp = HitPerson(ray.origin_in_world, ray.direction_in_world, person);
      if (!std::isfinite(tp)) continue;
      if (with_pillar && HitPillar(ray.origin_in_world, ray.direction_in_world) < tp) continue;
      mask.at<uint8_t>(v, u) = 255;
    }
  return mask;
}

std::vector<float> DenseHull(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                             const VolumeSpec& volume,
                             const std::function<float(int, int, float, float)>& adjust) {
  const Eigen::Vector3i lo = volume.IndexMin(), dims = volume.Dims();
  std::vector<float> p(static_cast<size_t>(dims.prod()), 0.0f);
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        const Eigen::Vector3d x = volume.VoxelCenter(lo + Eigen::Vector3i(i, j, k));
        double logit = 0;
        for (size_t c = 0; c < cameras.size(); ++c) {
          const Eigen::Vector3d pc = cameras[c].PointInCamera(x);
          Eigen::Vector2d uv;
          if (!cameras[c].ProjectFromCamera(pc, &uv)) continue;
          const long u = std::lround(uv.x()), v = std::lround(uv.y());
          if (u < 0 || v < 0 || u >= cameras[c].image_width || v >= cameras[c].image_height) continue;
          float e = evidence[c].at<float>(static_cast<int>(v), static_cast<int>(u));
          if (adjust) e = adjust(static_cast<int>(c), static_cast<int>(v * cameras[c].image_width + u),
                                 static_cast<float>(pc.z()), e);
          logit += e;
        }
        p[(static_cast<size_t>(k) * dims.y() + j) * dims.x() + i] =
            static_cast<float>(1.0 / (1.0 + std::exp(-logit)));
      }
  return p;
}

}  // namespace obscura::testing

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/occluder/foreground_share.h"

namespace obscura::testing {

const PillarWalk& SharedPillarWalk() {
  static const PillarWalk walk = [] {
    PillarWalk w;
    w.scene.Build(0.04);
    SilhouetteSensorOptions sensor;
    for (int f = 0; f < w.scene.frames_per_orbit; ++f) {
      const Eigen::Vector3d person = w.scene.PersonAt(f);
      std::vector<cv::Mat> evidence, shares;
      for (int i = 0; i < w.scene.num_cameras; ++i) {
        const cv::Mat mask = w.scene.RenderMask(i, person, /*with_pillar=*/true);
        evidence.push_back(EvidenceFromMask(mask, sensor));
        shares.push_back(ForegroundShareFromMask(mask));
      }
      w.hull.push_back(DenseHull(w.scene.cameras, evidence, w.scene.volume));
      // The exact dynamic occupancy (p = 0.99 inside the person), isolating the occluder model
      // from the visual-hull overestimate.
      std::vector<float> exact(w.hull.back().size(), 0.0f);
      const Eigen::Vector3i lo = w.scene.volume.IndexMin(), dims = w.scene.volume.Dims();
      for (int k = 0; k < dims.z(); ++k)
        for (int j = 0; j < dims.y(); ++j)
          for (int i = 0; i < dims.x(); ++i) {
            const Eigen::Vector3d x = w.scene.volume.VoxelCenter(lo + Eigen::Vector3i(i, j, k));
            if (w.scene.InsidePerson(x, person))
              exact[(static_cast<size_t>(k) * dims.y() + j) * dims.x() + i] = 0.99f;
          }
      w.exact_occupancy.push_back(std::move(exact));
      w.foreground_share.push_back(shares);
      w.person.push_back(person);
    }
    return w;
  }();
  return walk;
}

}  // namespace obscura::testing
