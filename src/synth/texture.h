// SPDX-License-Identifier: Apache-2.0
/// @file texture.h
/// @brief Procedural textures (private): hashed value noise, paving, facades, sky.
///
/// All textures are pure functions of world position and a seed (integer hashing, no state), so
/// every pixel can be shaded independently and in any order.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace obscura::synth::texture {

inline std::uint32_t Hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
inline std::uint32_t Hash3(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return Hash(static_cast<std::uint32_t>(x) * 0x8da6b343U ^ Hash(static_cast<std::uint32_t>(y) * 0xd8163841U ^
              Hash(static_cast<std::uint32_t>(z) * 0xcb1ab31fU ^ seed)));
}
/// Uniform in [0, 1) from a hash.
inline double Unit(std::uint32_t h) { return (h >> 8) * (1.0 / 16777216.0); }

/// Trilinear value noise in [0, 1) with cells of `cell_m` metres.
inline double ValueNoise(const Eigen::Vector3d& p, double cell_m, std::uint32_t seed) {
  const Eigen::Vector3d q = p / cell_m;
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  double tx = q.x() - fx, ty = q.y() - fy, tz = q.z() - fz;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  tz = tz * tz * (3 - 2 * tz);
  auto v = [&](int i, int j, int k) { return Unit(Hash3(x + i, y + j, z + k, seed)); };
  const double a = v(0, 0, 0) + tx * (v(1, 0, 0) - v(0, 0, 0));
  const double b = v(0, 1, 0) + tx * (v(1, 1, 0) - v(0, 1, 0));
  const double c = v(0, 0, 1) + tx * (v(1, 0, 1) - v(0, 0, 1));
  const double d = v(0, 1, 1) + tx * (v(1, 1, 1) - v(0, 1, 1));
  const double ab = a + ty * (b - a), cd = c + ty * (d - c);
  return ab + tz * (cd - ab);
}

/// Paving: tiles of `tile_m` with per-tile tone, grout lines, stains and grain.
inline Eigen::Vector3d Ground(double x, double y, double tile_m, std::uint32_t seed) {
  const double u = x / tile_m, v = y / tile_m;
  // Running bond: every other row shifted by half a tile.
  const double row = std::floor(v);
  const double us = u + 0.5 * (static_cast<int>(row) & 1);
  const double col = std::floor(us);
  const double fu = us - col, fv = v - row;
  const std::uint32_t h = Hash3(static_cast<int>(col), static_cast<int>(row), 7, seed);
  Eigen::Vector3d c(0.46, 0.43, 0.38);
  c *= 0.78 + 0.4 * Unit(h);
  c.x() *= 0.95 + 0.1 * Unit(Hash(h));
  const double grout = 0.03 / tile_m;
  if (fu < grout || fv < grout) c *= 0.45;
  const Eigen::Vector3d p(x, y, 0);
  c *= 0.8 + 0.4 * ValueNoise(p, 1.7, seed ^ 0x51u);
  c *= 0.88 + 0.24 * ValueNoise(p, 0.035, seed ^ 0x77u);
  return c;
}

/// Far facades on a cylinder: blocks of buildings with windows. Returns false above the roofline
/// (the ray sees the sky).
inline bool Facade(double angle_rad, double z, double radius_m, double height_m, std::uint32_t seed,
                   Eigen::Vector3d* albedo) {
  const double arc = angle_rad * radius_m;  // metres along the facade
  const double block_m = 9.0;
  const int block = static_cast<int>(std::floor(arc / block_m));
  const std::uint32_t h = Hash3(block, 0, 3, seed);
  const double roof = height_m * (0.35 + 0.65 * Unit(h));
  if (z > roof) return false;
  Eigen::Vector3d c(0.5 + 0.3 * Unit(Hash(h)), 0.45 + 0.25 * Unit(Hash(h + 1)), 0.4 + 0.2 * Unit(Hash(h + 2)));
  const double wx = arc / 2.2 - std::floor(arc / 2.2), wz = z / 3.0 - std::floor(z / 3.0);
  if (z > 1.0 && wx > 0.3 && wx < 0.75 && wz > 0.3 && wz < 0.8) c = Eigen::Vector3d(0.12, 0.14, 0.18) * (1 + Unit(Hash3(static_cast<int>(arc / 2.2), static_cast<int>(z / 3), 5, seed)));
  c *= 0.85 + 0.3 * ValueNoise(Eigen::Vector3d(arc, z, 0), 0.4, seed ^ 0x99u);
  *albedo = c;
  return true;
}

/// Sky radiance for a unit direction.
inline Eigen::Vector3d Sky(const Eigen::Vector3d& d) {
  const double t = std::clamp(d.z(), 0.0, 1.0);
  return Eigen::Vector3d(0.75, 0.85, 1.0) * (1 - t) + Eigen::Vector3d(0.35, 0.55, 0.95) * t;
}

}  // namespace obscura::synth::texture
