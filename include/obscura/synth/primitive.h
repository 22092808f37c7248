// SPDX-License-Identifier: Apache-2.0
/// @file primitive.h
/// @brief Analytic solid primitives of the synthetic scenes: ray intersection, inside test, bounds.
///
/// Every shape of `obscura synth` (static occluders and the capsules that make up people) is one
/// of four closed solids, all in world coordinates (metres, +z up):
///   - capsule: the points within `radius` of the segment [a, b] (a sphere when a == b),
///   - vertical cylinder: centre (x, y), z in [z_min, z_max], radius,
///   - box: centre, half sizes along its own axes, rotated by `yaw` about +z,
///   - sphere: centre, radius.
/// Intersect() returns the first entry point of a ray into the solid in (t_min, t_max]; rays that
/// start inside a solid do not hit it (shadow rays start on surfaces, offset outwards). Contains()
/// is the exact point-in-solid test used to voxelize ground truth, so rendered silhouettes and GT
/// voxels describe the same solid.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>

namespace obscura::synth {

/// Axis-aligned box in world coordinates, metres.
struct Aabb {
  Eigen::Vector3d min_m = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max_m = Eigen::Vector3d::Constant(-1e300);

  bool Empty() const { return (max_m.array() < min_m.array()).any(); }
  void Extend(const Aabb& other) {
    min_m = min_m.cwiseMin(other.min_m);
    max_m = max_m.cwiseMax(other.max_m);
  }
  /// Slab test: does the ray origin + t * dir (inv_dir = 1 / dir per axis) meet the box for some
  /// t in [t_min, t_max]?
  bool HitBy(const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir, double t_min,
             double t_max) const {
    for (int a = 0; a < 3; ++a) {
      double t0 = (min_m[a] - origin[a]) * inv_dir[a];
      double t1 = (max_m[a] - origin[a]) * inv_dir[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_min) t_min = t0;
      if (t1 < t_max) t_max = t1;
      if (t_max < t_min) return false;
    }
    return true;
  }
};

/// Result of a ray-solid intersection.
struct SurfaceHit {
  double t = 0.0;                                         // distance along the unit ray, metres
  Eigen::Vector3d normal_in_world = Eigen::Vector3d::UnitZ();  // outward unit normal
};

struct Primitive {
  enum class Type { kCapsule, kCylinder, kBox, kSphere };
  Type type = Type::kSphere;
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();   // capsule end A; sphere/box centre; cylinder (x, y, z_min)
  Eigen::Vector3d b_m = Eigen::Vector3d::Zero();   // capsule end B; cylinder z_max in b_m.z()
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();  // box half sizes (own axes)
  double radius_m = 0.0;                           // capsule, cylinder, sphere
  double yaw_rad = 0.0;                            // box rotation about +z

  static Primitive Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
  static Primitive Sphere(const Eigen::Vector3d& center, double radius);
  static Primitive Cylinder(double x, double y, double z_min, double z_max, double radius);
  static Primitive Box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_size, double yaw_rad);

  /// First entry of the ray (unit `dir`) into the solid with t in (t_min, t_max].
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                 double t_max, SurfaceHit* hit) const;
  /// Exact point-in-solid test (boundary included).
  bool Contains(const Eigen::Vector3d& point_in_world) const;
  /// Tight axis-aligned bounds.
  Aabb Bounds() const;
  /// Volume in m^3 (for summaries and tests).
  double VolumeM3() const;
  std::string TypeName() const;
};

}  // namespace obscura::synth
