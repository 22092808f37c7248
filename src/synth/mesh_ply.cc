// SPDX-License-Identifier: Apache-2.0
/// @file mesh_ply.cc
/// @brief Triangulated primitives written as ASCII PLY (gt/meshes/<occluder>.ply).
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <vector>

#include "obscura/core/atomic_file.h"
#include "obscura/synth/ground_truth.h"

namespace obscura::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 32;  // around cylinders, capsules and spheres

struct Mesh {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  int Add(const Eigen::Vector3d& p) { v.push_back(p); return static_cast<int>(v.size()) - 1; }
};

// A body of revolution around axis (a -> b) in a local frame (e1, e2, axis): rings of
// (offset along axis, radius); the first and last ring may have radius 0 (poles).
void Revolve(Mesh* m, const Eigen::Vector3d& a, const Eigen::Vector3d& axis, const std::vector<Eigen::Vector2d>& rings) {
  Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::vector<int> start;
  for (const auto& r : rings) {
    start.push_back(static_cast<int>(m->v.size()));
    for (int s = 0; s < kSegments; ++s) {
      const double t = 2 * kPi * s / kSegments;
      m->Add(a + r.x() * axis + r.y() * (std::cos(t) * e1 + std::sin(t) * e2));
    }
  }
  for (size_t i = 0; i + 1 < rings.size(); ++i)
    for (int s = 0; s < kSegments; ++s) {
      const int s1 = (s + 1) % kSegments;
      const int p0 = start[i] + s, p1 = start[i] + s1, q0 = start[i + 1] + s, q1 = start[i + 1] + s1;
      m->f.emplace_back(p0, p1, q1);
      m->f.emplace_back(p0, q1, q0);
    }
  // Flat caps where the end rings have a radius.
  const int first = start.front(), last = start.back();
  if (rings.front().y() > 0) {
    const int c = m->Add(a + rings.front().x() * axis);
    for (int s = 0; s < kSegments; ++s) m->f.emplace_back(c, first + (s + 1) % kSegments, first + s);
  }
  if (rings.back().y() > 0) {
    const int c = m->Add(a + rings.back().x() * axis);
    for (int s = 0; s < kSegments; ++s) m->f.emplace_back(c, last + s, last + (s + 1) % kSegments);
  }
}

void AddPrimitive(Mesh* m, const Primitive& p) {
  switch (p.type) {
    case Primitive::Type::kBox: {
      const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
      const int base = static_cast<int>(m->v.size());
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d l((k & 1 ? 1 : -1) * p.half_size_m.x(), (k & 2 ? 1 : -1) * p.half_size_m.y(),
                                (k & 4 ? 1 : -1) * p.half_size_m.z());
        m->Add(p.a_m + Eigen::Vector3d(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z()));
      }
      const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
      for (const auto& q : quads) {
        m->f.emplace_back(base + q[0], base + q[1], base + q[2]);
        m->f.emplace_back(base + q[0], base + q[2], base + q[3]);
      }
      break;
    }
    case Primitive::Type::kCylinder:
      Revolve(m, p.a_m, Eigen::Vector3d::UnitZ(), {{0.0, p.radius_m}, {p.b_m.z() - p.a_m.z(), p.radius_m}});
      break;
    case Primitive::Type::kSphere:
    case Primitive::Type::kCapsule: {
      const Eigen::Vector3d ab = p.b_m - p.a_m;
      const double len = ab.norm();
      const Eigen::Vector3d axis = len > 1e-12 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::UnitZ();
      std::vector<Eigen::Vector2d> rings;
      constexpr int kHalf = 8;
      for (int i = kHalf; i >= 1; --i) {  // lower hemisphere, pole excluded
        const double t = kPi / 2 * i / kHalf;
        rings.emplace_back(-p.radius_m * std::sin(t), p.radius_m * std::cos(t));
      }
      rings.emplace_back(0.0, p.radius_m);
      for (int i = 1; i <= kHalf; ++i) {
        const double t = kPi / 2 * i / kHalf;
        rings.emplace_back(len + p.radius_m * std::sin(t), p.radius_m * std::cos(t));
      }
      // Close the poles with a tiny cap (radius 0 rings would make degenerate quads).
      rings.front().y() = std::max(rings.front().y(), 1e-6);
      rings.back().y() = std::max(rings.back().y(), 1e-6);
      Revolve(m, p.a_m, axis, rings);
      break;
    }
  }
}

}  // namespace

void WritePrimitivesPly(const std::filesystem::path& path, const std::vector<Primitive>& parts) {
  Mesh m;
  for (const auto& p : parts) AddPrimitive(&m, p);
  std::ostringstream os;
  os.precision(9);
  os << "ply\nformat ascii 1.0\ncomment obscura synth occluder (world metres, +z up)\n"
     << "element vertex " << m.v.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
     << "element face " << m.f.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.v) os << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : m.f) os << "3 " << f.x() << " " << f.y() << " " << f.z() << "\n";
  WriteTextFileAtomically(path, os.str());
}

}  // namespace obscura::synth
