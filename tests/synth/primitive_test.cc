// SPDX-License-Identifier: Apache-2.0
/// @file primitive_test.cc
/// @brief Ray/solid intersections checked against brute-force ray marching of Contains().
#include "obscura/synth/primitive.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace obscura::synth {
namespace {

std::vector<Primitive> Shapes() {
  return {Primitive::Sphere({0.2, -0.1, 1.0}, 0.4),
          Primitive::Capsule({-0.3, 0.1, 0.5}, {0.4, -0.2, 1.4}, 0.15),
          Primitive::Cylinder(0.1, 0.2, 0.0, 1.8, 0.3),
          Primitive::Box({0.0, 0.1, 0.9}, {0.5, 0.2, 0.6}, 0.6)};
}

// First t in [0, 6] where the marched ray is inside the solid (step 1e-3 m), or -1.
double MarchedEntry(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  for (double t = 0; t <= 6.0; t += 1e-3)
    if (p.Contains(o + t * d)) return t;
  return -1;
}

TEST(PrimitiveIntersect, AgreesWithRayMarchingForRandomRays) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Primitive& p : Shapes()) {
    int hits = 0;
    for (int r = 0; r < 300; ++r) {
      const Eigen::Vector3d o(3.0 * u(rng), 3.0 * u(rng), 1.0 + 1.5 * u(rng));
      if (p.Contains(o)) continue;
      const Eigen::Vector3d target(0.5 * u(rng), 0.5 * u(rng), 0.9 + 0.6 * u(rng));
      const Eigen::Vector3d d = (target - o).normalized();
      SurfaceHit hit;
      const bool got = p.Intersect(o, d, 0.0, 1e9, &hit);
      const double marched = MarchedEntry(p, o, d);
      // Grazing rays may fall between marching steps; only require agreement away from tangency.
      if (got) {
        ++hits;
        EXPECT_GE(marched, 0) << p.TypeName();
        if (marched >= 0) EXPECT_NEAR(hit.t, marched, 2e-3) << p.TypeName();
        EXPECT_NEAR(hit.normal_in_world.norm(), 1.0, 1e-9);
        EXPECT_LT(hit.normal_in_world.dot(d), 1e-9) << "normal must face the ray";
        EXPECT_TRUE(p.Contains(o + (hit.t + 1e-6) * d)) << p.TypeName();
        EXPECT_FALSE(p.Contains(o + (hit.t - 1e-6) * d)) << p.TypeName();
      } else if (marched >= 0) {
        // A miss with a marched hit must be a graze: the chord is shorter than a few steps.
        double t = marched;
        while (t < 6.0 && p.Contains(o + t * d)) t += 1e-4;
        EXPECT_LT(t - marched, 5e-3) << p.TypeName() << " missed a ray that passes well inside";
      }
    }
    EXPECT_GT(hits, 50) << p.TypeName() << ": test rays should mostly hit";
  }
}

TEST(PrimitiveIntersect, RespectsTMax) {
  const Primitive s = Primitive::Sphere({0, 0, 5}, 1.0);
  SurfaceHit hit;
  EXPECT_TRUE(s.Intersect({0, 0, 0}, {0, 0, 1}, 0.0, 10.0, &hit));
  EXPECT_NEAR(hit.t, 4.0, 1e-12);
  EXPECT_FALSE(s.Intersect({0, 0, 0}, {0, 0, 1}, 0.0, 3.9, &hit));
}

TEST(PrimitiveBounds, ContainAllInsidePoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Primitive& p : Shapes()) {
    const Aabb b = p.Bounds();
    int inside = 0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d x(u(rng), u(rng), 1.0 + u(rng));
      if (!p.Contains(x)) continue;
      ++inside;
      EXPECT_TRUE((x.array() >= b.min_m.array()).all() && (x.array() <= b.max_m.array()).all()) << p.TypeName();
    }
    // Monte Carlo volume agrees with the closed form (4 sigma of a binomial estimate).
    const double box_volume = 4.0 * 4.0 * 4.0;
    const double estimate = box_volume * inside / 20000.0;
    EXPECT_NEAR(estimate, p.VolumeM3(), 4.0 * box_volume * std::sqrt(p.VolumeM3() / box_volume / 20000.0)) << p.TypeName();
  }
}

}  // namespace
}  // namespace obscura::synth
