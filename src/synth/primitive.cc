// SPDX-License-Identifier: Apache-2.0
/// @file primitive.cc
/// @brief Closed-form ray/solid intersections (quadrics and slabs) and exact inside tests.
#include "obscura/synth/primitive.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace obscura::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Entry of a unit ray into a sphere; false if the entry is outside (t_min, t_max].
bool HitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r,
               double t_min, double t_max, SurfaceHit* hit) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - r * r;
  const double h = b * b - cc;
  if (h < 0.0) return false;
  const double t = -b - std::sqrt(h);
  if (!(t > t_min && t <= t_max)) return false;
  hit->t = t;
  hit->normal_in_world = (o + t * d - c) / r;
  return true;
}

}  // namespace

Primitive Primitive::Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  Primitive p;
  p.type = Type::kCapsule;
  p.a_m = a;
  p.b_m = b;
  p.radius_m = radius;
  return p;
}

Primitive Primitive::Sphere(const Eigen::Vector3d& center, double radius) {
  Primitive p;
  p.type = Type::kSphere;
  p.a_m = center;
  p.b_m = center;
  p.radius_m = radius;
  return p;
}

Primitive Primitive::Cylinder(double x, double y, double z_min, double z_max, double radius) {
  Primitive p;
  p.type = Type::kCylinder;
  p.a_m = {x, y, z_min};
  p.b_m = {x, y, z_max};
  p.radius_m = radius;
  return p;
}

Primitive Primitive::Box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_size, double yaw_rad) {
  Primitive p;
  p.type = Type::kBox;
  p.a_m = center;
  p.b_m = center;
  p.half_size_m = half_size;
  p.yaw_rad = yaw_rad;
  return p;
}

bool Primitive::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                          double t_max, SurfaceHit* hit) const {
  switch (type) {
    case Type::kSphere:
      return HitSphere(o, d, a_m, radius_m, t_min, t_max, hit);
    case Type::kCapsule: {
      // Union of the two end spheres and the finite cylinder around [a, b]; the nearest entry wins.
      bool any = false;
      SurfaceHit h;
      if (HitSphere(o, d, a_m, radius_m, t_min, t_max, &h)) { *hit = h; t_max = h.t; any = true; }
      const Eigen::Vector3d ba = b_m - a_m;
      const double baba = ba.squaredNorm();
      if (baba < 1e-18) return any;
      if (HitSphere(o, d, b_m, radius_m, t_min, t_max, &h)) { *hit = h; t_max = h.t; any = true; }
      // Infinite cylinder |(p - a) x ba| = r |ba|, restricted to 0 < (p - a).ba < |ba|^2.
      const Eigen::Vector3d oa = o - a_m;
      const double bard = ba.dot(d), baoa = ba.dot(oa);
      const double qa = baba - bard * bard;
      if (qa > 1e-14 * baba) {
        const double qb = baba * d.dot(oa) - baoa * bard;
        const double qc = baba * oa.squaredNorm() - baoa * baoa - radius_m * radius_m * baba;
        const double disc = qb * qb - qa * qc;
        if (disc >= 0.0) {
          const double t = (-qb - std::sqrt(disc)) / qa;
          const double y = baoa + t * bard;
          if (t > t_min && t <= t_max && y > 0.0 && y < baba) {
            const Eigen::Vector3d p = o + t * d;
            hit->t = t;
            hit->normal_in_world = (p - (a_m + ba * (y / baba))) / radius_m;
            any = true;
          }
        }
      }
      return any;
    }
    case Type::kCylinder: {
      bool any = false;
      const double cx = a_m.x(), cy = a_m.y(), z0 = a_m.z(), z1 = b_m.z(), r = radius_m;
      const double ox = o.x() - cx, oy = o.y() - cy;
      const double qa = d.x() * d.x() + d.y() * d.y();
      if (qa > 1e-18) {
        const double qb = ox * d.x() + oy * d.y();
        const double qc = ox * ox + oy * oy - r * r;
        const double disc = qb * qb - qa * qc;
        if (disc >= 0.0) {
          const double t = (-qb - std::sqrt(disc)) / qa;
          const double z = o.z() + t * d.z();
          if (t > t_min && t <= t_max && z >= z0 && z <= z1) {
            hit->t = t;
            hit->normal_in_world = Eigen::Vector3d((ox + t * d.x()) / r, (oy + t * d.y()) / r, 0.0);
            t_max = t;
            any = true;
          }
        }
      }
      if (std::abs(d.z()) > 1e-18) {
        // Caps: the ray enters through the top when going down, through the bottom when going up.
        const double zc = d.z() < 0 ? z1 : z0;
        const double t = (zc - o.z()) / d.z();
        if (t > t_min && t <= t_max) {
          const double px = ox + t * d.x(), py = oy + t * d.y();
          if (px * px + py * py <= r * r) {
            hit->t = t;
            hit->normal_in_world = Eigen::Vector3d(0, 0, d.z() < 0 ? 1.0 : -1.0);
            any = true;
          }
        }
      }
      return any;
    }
    case Type::kBox: {
      const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
      // Local frame: world rotated by -yaw about +z around the centre.
      const Eigen::Vector3d ow = o - a_m;
      const Eigen::Vector3d ol(c * ow.x() + s * ow.y(), -s * ow.x() + c * ow.y(), ow.z());
      const Eigen::Vector3d dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
      double t_near = -1e300, t_far = 1e300;
      int axis = -1;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(dl[k]) < 1e-300) {
          if (std::abs(ol[k]) > half_size_m[k]) return false;
          continue;
        }
        double t0 = (-half_size_m[k] - ol[k]) / dl[k];
        double t1 = (half_size_m[k] - ol[k]) / dl[k];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_near) { t_near = t0; axis = k; }
        if (t1 < t_far) t_far = t1;
        if (t_far < t_near) return false;
      }
      if (axis < 0 || !(t_near > t_min && t_near <= t_max)) return false;
      Eigen::Vector3d nl = Eigen::Vector3d::Zero();
      nl[axis] = dl[axis] > 0 ? -1.0 : 1.0;
      hit->t = t_near;
      hit->normal_in_world = Eigen::Vector3d(c * nl.x() - s * nl.y(), s * nl.x() + c * nl.y(), nl.z());
      return true;
    }
  }
  return false;
}

bool Primitive::Contains(const Eigen::Vector3d& p) const {
  switch (type) {
    case Type::kSphere:
      return (p - a_m).squaredNorm() <= radius_m * radius_m;
    case Type::kCapsule: {
      const Eigen::Vector3d ba = b_m - a_m;
      const double baba = ba.squaredNorm();
      const double h = baba > 0 ? std::clamp((p - a_m).dot(ba) / baba, 0.0, 1.0) : 0.0;
      return (p - a_m - h * ba).squaredNorm() <= radius_m * radius_m;
    }
    case Type::kCylinder: {
      const double dx = p.x() - a_m.x(), dy = p.y() - a_m.y();
      return p.z() >= a_m.z() && p.z() <= b_m.z() && dx * dx + dy * dy <= radius_m * radius_m;
    }
    case Type::kBox: {
      const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
      const Eigen::Vector3d w = p - a_m;
      const Eigen::Vector3d l(c * w.x() + s * w.y(), -s * w.x() + c * w.y(), w.z());
      return (l.cwiseAbs().array() <= half_size_m.array()).all();
    }
  }
  return false;
}

Aabb Primitive::Bounds() const {
  Aabb box;
  switch (type) {
    case Type::kSphere:
    case Type::kCapsule:
      box.min_m = a_m.cwiseMin(b_m).array() - radius_m;
      box.max_m = a_m.cwiseMax(b_m).array() + radius_m;
      break;
    case Type::kCylinder:
      box.min_m = Eigen::Vector3d(a_m.x() - radius_m, a_m.y() - radius_m, a_m.z());
      box.max_m = Eigen::Vector3d(a_m.x() + radius_m, a_m.y() + radius_m, b_m.z());
      break;
    case Type::kBox: {
      const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
      const Eigen::Vector3d ext(c * half_size_m.x() + s * half_size_m.y(),
                                s * half_size_m.x() + c * half_size_m.y(), half_size_m.z());
      box.min_m = a_m - ext;
      box.max_m = a_m + ext;
      break;
    }
  }
  return box;
}

double Primitive::VolumeM3() const {
  const double r3 = radius_m * radius_m * radius_m;
  switch (type) {
    case Type::kSphere: return 4.0 / 3.0 * kPi * r3;
    case Type::kCapsule: return 4.0 / 3.0 * kPi * r3 + kPi * radius_m * radius_m * (b_m - a_m).norm();
    case Type::kCylinder: return kPi * radius_m * radius_m * (b_m.z() - a_m.z());
    case Type::kBox: return 8.0 * half_size_m.prod();
  }
  return 0.0;
}

std::string Primitive::TypeName() const {
  switch (type) {
    case Type::kSphere: return "sphere";
    case Type::kCapsule: return "capsule";
    case Type::kCylinder: return "cylinder";
    case Type::kBox: return "box";
  }
  return "?";
}

}  // namespace obscura::synth
