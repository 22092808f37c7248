// SPDX-License-Identifier: Apache-2.0
/// @file revealed_occluder_test.cc
/// @brief The revealed-occluder set (DDA ray marching) against a brute-force reference that tests
///        the half-line behind every occluder voxel against every object voxel's cube (slab test).
#include "obscura/eval/revealed_occluder.h"

#include "obscura/eval/object_depth_raster.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "eval/eval_dataset.h"

namespace obscura::eval {
namespace {

using testing::Box;

/// The open interval (s_in, s_out) of C + s (X - C) inside the cube of `cell`, clipped to (lo, hi).
bool RayInterval(const Eigen::Vector3d& c, const Eigen::Vector3d& x, const openvdb::Coord& cell, double h, double lo,
                 double hi, double* s_in_out) {
  double s_in = lo, s_out = hi;
  for (int a = 0; a < 3; ++a) {
    const double b0 = (cell[a] - 0.5) * h, b1 = (cell[a] + 0.5) * h, d = x[a] - c[a];
    if (d == 0) {
      if (c[a] <= b0 || c[a] >= b1) return false;
      continue;
    }
    double s0 = (b0 - c[a]) / d, s1 = (b1 - c[a]) / d;
    if (s0 > s1) std::swap(s0, s1);
    s_in = std::max(s_in, s0);
    s_out = std::min(s_out, s1);
  }
  *s_in_out = s_in;
  return s_in < s_out;
}

/// True if the half-line C + s (X - C), s > 1, passes through the open cube of voxel `cell`
/// (lattice h): the slab test with a positive-length overlap.
bool SegmentBehindHitsCell(const Eigen::Vector3d& c, const Eigen::Vector3d& x, const openvdb::Coord& cell, double h) {
  double s_in;
  return RayInterval(c, x, cell, h, 1.0, std::numeric_limits<double>::infinity(), &s_in);
}

std::set<openvdb::Coord> BruteForceRevealed(const std::vector<openvdb::Coord>& occluder,
                                            const std::vector<openvdb::Coord>& objects,
                                            const std::vector<Camera>& cameras, double h) {
  std::set<openvdb::Coord> revealed;
  for (const openvdb::Coord& o : occluder) {
    const Eigen::Vector3d x(o.x() * h, o.y() * h, o.z() * h);
    for (const Camera& cam : cameras) {
      Eigen::Vector2d px;
      if (!cam.Project(x, &px) || !cam.InImage(px)) continue;
      bool hit = false;
      for (const openvdb::Coord& p : objects)
        if (p != o && SegmentBehindHitsCell(cam.CenterInWorld(), x, p, h)) hit = true;
      if (hit) {
        revealed.insert(o);
        break;
      }
    }
  }
  return revealed;
}

TEST(ComputeRevealedOccluder, WallInFrontOfAPersonRevealsOnlyItsShadowOnTheWall) {
  // One camera looks along +x through a wall (x = -5..-4) at a person box (x = 5..8) behind it.
  const double h = testing::kEvalVoxelM;
  const std::vector<Camera> cameras = {testing::EvalCameras()[0]};
  auto occluder = openvdb::BoolGrid::create(false);
  auto objects = openvdb::BoolGrid::create(false);
  objects->setTransform(openvdb::math::Transform::createLinearTransform(h));
  std::vector<openvdb::Coord> occluder_voxels, object_voxels;
  for (auto it = Box(-5, -10, 15, -4, 10, 35).begin(); it; ++it) {
    occluder->tree().setValueOn(*it, true);
    occluder_voxels.push_back(*it);
  }
  for (auto it = Box(5, -2, 22, 8, 2, 28).begin(); it; ++it) {
    objects->tree().setValueOn(*it, true);
    object_voxels.push_back(*it);
  }
  const auto revealed = ComputeRevealedOccluder(*occluder, h, *objects, cameras, /*threaded=*/false);
  const std::set<openvdb::Coord> expected = BruteForceRevealed(occluder_voxels, object_voxels, cameras, h);
  std::set<openvdb::Coord> got;
  for (auto it = revealed->cbeginValueOn(); it; ++it) got.insert(it.getCoord());
  EXPECT_EQ(got, expected);
  // The person's shadow on the wall: neither empty nor the whole wall.
  EXPECT_GT(got.size(), 20u);
  EXPECT_LT(got.size(), occluder_voxels.size() / 2);
}

TEST(ComputeRevealedOccluder, RandomScenesMatchBruteForceInEveryDirection) {
  const double h = 0.05;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Camera> cameras;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d center(1.3 * u(rng) + (c % 2 ? 1.7 : -1.7), 1.9 * u(rng), 0.5 + 0.8 * u(rng));
      cameras.push_back(testing::LookAtCamera("c" + std::to_string(c), center, {0.01 * u(rng), 0.02 * u(rng), 0.1},
                                              80, 60, 30));
    }
    auto occluder = openvdb::BoolGrid::create(false);
    auto objects = openvdb::BoolGrid::create(false);
    objects->setTransform(openvdb::math::Transform::createLinearTransform(h));
    std::vector<openvdb::Coord> occluder_voxels, object_voxels;
    for (int n = 0; n < 150; ++n) {
      const openvdb::Coord o(int(rng() % 16) - 8, int(rng() % 16) - 8, int(rng() % 10) - 3);
      if (!occluder->tree().isValueOn(o)) occluder_voxels.push_back(o);
      occluder->tree().setValueOn(o, true);
    }
    for (int n = 0; n < 60; ++n) {
      const openvdb::Coord p(int(rng() % 20) - 10, int(rng() % 20) - 10, int(rng() % 10) - 3);
      if (!objects->tree().isValueOn(p)) object_voxels.push_back(p);
      objects->tree().setValueOn(p, true);
    }
    const auto serial = ComputeRevealedOccluder(*occluder, h, *objects, cameras, /*threaded=*/false);
    const auto parallel = ComputeRevealedOccluder(*occluder, h, *objects, cameras, /*threaded=*/true);
    const std::set<openvdb::Coord> expected = BruteForceRevealed(occluder_voxels, object_voxels, cameras, h);
    std::set<openvdb::Coord> got, got_parallel;
    for (auto it = serial->cbeginValueOn(); it; ++it) got.insert(it.getCoord());
    for (auto it = parallel->cbeginValueOn(); it; ++it) got_parallel.insert(it.getCoord());
    EXPECT_EQ(got, expected) << "trial " << trial;
    EXPECT_EQ(got_parallel, got) << "trial " << trial;
    EXPECT_GT(expected.size(), 0u) << "trial " << trial;
  }
}

/// Brute force of ComputeRevealedFree: every blocker and object cube against every ray.
std::set<openvdb::Coord> BruteForceRevealedFree(const std::vector<openvdb::Coord>& free_voxels,
                                                const std::vector<openvdb::Coord>& blockers,
                                                const std::vector<openvdb::Coord>& objects,
                                                const std::vector<Camera>& cameras, double h) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::set<openvdb::Coord> revealed;
  for (const openvdb::Coord& f : free_voxels) {
    const Eigen::Vector3d x(f.x() * h, f.y() * h, f.z() * h);
    for (const Camera& cam : cameras) {
      Eigen::Vector2d px;
      if (!cam.Project(x, &px) || !cam.InImage(px)) continue;
      const Eigen::Vector3d c = cam.CenterInWorld();
      bool blocked_in_front = false;
      double s_blocked = kInf, s;
      for (const openvdb::Coord& b : blockers) {
        if (RayInterval(c, x, b, h, 0.0, 1.0, &s)) blocked_in_front = true;
        if (b != f && RayInterval(c, x, b, h, 1.0, kInf, &s)) s_blocked = std::min(s_blocked, s);
      }
      if (blocked_in_front) continue;
      bool seen = false;
      for (const openvdb::Coord& p : objects)
        if (p != f && RayInterval(c, x, p, h, 1.0, kInf, &s) && s < s_blocked) seen = true;
      if (seen) {
        revealed.insert(f);
        break;
      }
    }
  }
  return revealed;
}

TEST(ComputeRevealedFree, RandomScenesMatchBruteForce) {
  const double h = 0.05;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  size_t total_revealed = 0, total_unrevealed = 0;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Camera> cameras;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d center(1.3 * u(rng) + (c % 2 ? 1.7 : -1.7), 1.9 * u(rng), 0.5 + 0.8 * u(rng));
      cameras.push_back(testing::LookAtCamera("c" + std::to_string(c), center, {0.01 * u(rng), 0.02 * u(rng), 0.1},
                                              80, 60, 30));
    }
    auto blockers = openvdb::BoolGrid::create(false);
    auto objects = openvdb::BoolGrid::create(false);
    auto free_grid = openvdb::BoolGrid::create(false);
    for (auto* g : {blockers.get(), objects.get(), free_grid.get()})
      g->setTransform(openvdb::math::Transform::createLinearTransform(h));
    std::vector<openvdb::Coord> blocker_voxels, object_voxels, free_voxels;
    for (int n = 0; n < 120; ++n) {
      const openvdb::Coord o(int(rng() % 16) - 8, int(rng() % 16) - 8, int(rng() % 10) - 3);
      if (!blockers->tree().isValueOn(o)) blocker_voxels.push_back(o);
      blockers->tree().setValueOn(o, true);
    }
    for (int n = 0; n < 60; ++n) {
      const openvdb::Coord p(int(rng() % 20) - 10, int(rng() % 20) - 10, int(rng() % 10) - 3);
      if (!objects->tree().isValueOn(p)) object_voxels.push_back(p);
      objects->tree().setValueOn(p, true);
    }
    for (int n = 0; n < 200; ++n) {
      const openvdb::Coord f(int(rng() % 16) - 8, int(rng() % 16) - 8, int(rng() % 10) - 3);
      if (blockers->tree().isValueOn(f) || free_grid->tree().isValueOn(f)) continue;
      free_voxels.push_back(f);
      free_grid->tree().setValueOn(f, true);
    }
    const auto serial = ComputeRevealedFree(*free_grid, h, *objects, *blockers, cameras, /*threaded=*/false);
    const auto parallel = ComputeRevealedFree(*free_grid, h, *objects, *blockers, cameras, /*threaded=*/true);
    const std::set<openvdb::Coord> expected =
        BruteForceRevealedFree(free_voxels, blocker_voxels, object_voxels, cameras, h);
    std::set<openvdb::Coord> got, got_parallel;
    for (auto it = serial->cbeginValueOn(); it; ++it) got.insert(it.getCoord());
    for (auto it = parallel->cbeginValueOn(); it; ++it) got_parallel.insert(it.getCoord());
    EXPECT_EQ(got, expected) << "trial " << trial;
    EXPECT_EQ(got_parallel, got) << "trial " << trial;
    total_revealed += expected.size();
    total_unrevealed += free_voxels.size() - expected.size();
  }
  // Both outcomes occur, so the comparison is not vacuous.
  EXPECT_GT(total_revealed, 20u);
  EXPECT_GT(total_unrevealed, 20u);
}

TEST(ComputeRevealedFree, WallBetweenCameraAndPersonHidesTheFreeSpaceInFrontOfIt) {
  // Camera 0 looks along +x. Free voxels in front of a person box; a wall between the camera and
  // the free voxels hides everything, a wall behind the person nothing.
  const double h = testing::kEvalVoxelM;
  const std::vector<Camera> cameras = {testing::EvalCameras()[0]};
  auto make = [&](const openvdb::CoordBBox& b) {
    auto g = openvdb::BoolGrid::create(false);
    g->setTransform(openvdb::math::Transform::createLinearTransform(h));
    for (auto it = b.begin(); it; ++it) g->tree().setValueOn(*it, true);
    return g;
  };
  const auto free_space = make(Box(-2, -2, 22, 2, 2, 28));
  const auto person = make(Box(5, -2, 22, 8, 2, 28));
  auto no_blockers = openvdb::BoolGrid::create(false);
  no_blockers->setTransform(openvdb::math::Transform::createLinearTransform(h));
  const auto wall_in_front = make(Box(-8, -10, 15, -7, 10, 35));
  const auto wall_behind = make(Box(12, -10, 15, 13, 10, 35));
  const auto open = ComputeRevealedFree(*free_space, h, *person, *no_blockers, cameras);
  EXPECT_GT(open->activeVoxelCount(), 50u);
  EXPECT_EQ(ComputeRevealedFree(*free_space, h, *person, *wall_in_front, cameras)->activeVoxelCount(), 0u);
  EXPECT_EQ(ComputeRevealedFree(*free_space, h, *person, *wall_behind, cameras)->activeVoxelCount(),
            open->activeVoxelCount());
}

TEST(ComputeRevealedOccluder, ObjectInFrontOfTheOccluderRevealsNothing) {
  const double h = testing::kEvalVoxelM;
  const std::vector<Camera> cameras = {testing::EvalCameras()[0]};  // looks along +x
  auto occluder = openvdb::BoolGrid::create(false);
  auto objects = openvdb::BoolGrid::create(false);
  objects->setTransform(openvdb::math::Transform::createLinearTransform(h));
  for (auto it = Box(5, -10, 15, 6, 10, 35).begin(); it; ++it) occluder->tree().setValueOn(*it, true);
  for (auto it = Box(-8, -2, 22, -5, 2, 28).begin(); it; ++it) objects->tree().setValueOn(*it, true);
  EXPECT_EQ(ComputeRevealedOccluder(*occluder, h, *objects, cameras)->activeVoxelCount(), 0u);
}

}  // namespace
}  // namespace obscura::eval

namespace obscura::eval {
namespace {

TEST(ObjectDepthRaster, BoundsEveryObjectCubeTheRayMeetsAndPrunesRaysWithNothingBehind) {
  // Random object cubes in front of four cameras; for random points, the raster's bound must exceed
  // the entry parameter of every cube the ray meets (the brute-force slab test), and say "nothing
  // behind" (<= 1) for most points behind every object.
  const double h = 0.05;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  size_t met = 0, pruned_far = 0, far_points = 0;
  for (int trial = 0; trial < 4; ++trial) {
    auto objects = openvdb::BoolGrid::create(false);
    std::vector<openvdb::Coord> object_voxels;
    for (int n = 0; n < 80; ++n) {
      const openvdb::Coord p(int(rng() % 20) - 10, int(rng() % 20) - 10, int(rng() % 10) - 3);
      if (!objects->tree().isValueOn(p)) object_voxels.push_back(p);
      objects->tree().setValueOn(p, true);
    }
    for (int c = 0; c < 4; ++c) {
      const double angle = 1.5708 * c + 0.3 * u(rng);
      const Eigen::Vector3d center(4 * std::cos(angle), 4 * std::sin(angle), 0.5 + 0.5 * u(rng));
      const Camera cam = testing::LookAtCamera("c", center, {0.05 * u(rng), 0.05 * u(rng), 0.1}, 80, 60, 30);
      const ObjectDepthRaster raster(cam, *objects, h, /*max_cells_per_axis=*/64);
      const Eigen::Vector3d cc = cam.CenterInWorld();
      for (int n = 0; n < 400; ++n) {
        // Points between the camera and 1.6x beyond the scene's centre.
        const Eigen::Vector3d target(0.6 * u(rng), 0.6 * u(rng), 0.1 + 0.3 * u(rng));
        const double t = 0.3 + 1.3 * (u(rng) + 1) / 2;
        const Eigen::Vector3d x = cc + t * (target - cc);
        const double bound = raster.MaxRayParameter(x);
        double s_in;
        for (const openvdb::Coord& p : object_voxels)
          if (RayInterval(cc, x, p, h, 0.0, std::numeric_limits<double>::infinity(), &s_in)) {
            ++met;
            EXPECT_LT(s_in, bound) << "trial " << trial << " camera " << c << " cube " << p;
          }
        if (t > 1.5) {  // beyond the far side of every object cube (the scene spans radius ~0.7 m)
          ++far_points;
          if (bound <= 1.0) ++pruned_far;
        }
      }
    }
  }
  EXPECT_GT(met, 500u);
  EXPECT_GT(far_points, 100u);
  EXPECT_GT(pruned_far, far_points * 9 / 10);
}

TEST(ObjectDepthRaster, ObjectBehindTheCameraDisablesTheBound) {
  const Camera cam = testing::LookAtCamera("c", {0, -3, 0.5}, {0, 0, 0.5}, 80, 60, 30);
  auto objects = openvdb::BoolGrid::create(false);
  objects->tree().setValueOn(openvdb::Coord(0, -100, 10), true);  // y = -5 m: behind the camera
  const ObjectDepthRaster raster(cam, *objects, 0.05);
  EXPECT_EQ(raster.MaxRayParameter({0, 0, 0.5}), std::numeric_limits<double>::infinity());
  const ObjectDepthRaster empty(cam, *openvdb::BoolGrid::create(false), 0.05);
  EXPECT_LE(empty.MaxRayParameter({0, 0, 0.5}), 1.0);
}

}  // namespace
}  // namespace obscura::eval
