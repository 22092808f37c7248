// SPDX-License-Identifier: Apache-2.0
/// @file revealed_occluder_test.cc
/// @brief The revealed-occluder set (DDA ray marching) against a brute-force reference that tests
///        the half-line behind every occluder voxel against every object voxel's cube (slab test).
#include "obscura/eval/revealed_occluder.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "eval/eval_dataset.h"

namespace obscura::eval {
namespace {

using testing::Box;

/// True if the half-line C + s (X - C), s > 1, passes through the open cube of voxel `cell`
/// (lattice h): the slab test with a positive-length overlap.
bool SegmentBehindHitsCell(const Eigen::Vector3d& c, const Eigen::Vector3d& x, const openvdb::Coord& cell, double h) {
  double s_in = 1.0, s_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = (cell[a] - 0.5) * h, hi = (cell[a] + 0.5) * h, d = x[a] - c[a];
    if (d == 0) {
      if (c[a] <= lo || c[a] >= hi) return false;
      continue;
    }
    double s0 = (lo - c[a]) / d, s1 = (hi - c[a]) / d;
    if (s0 > s1) std::swap(s0, s1);
    s_in = std::max(s_in, s0);
    s_out = std::min(s_out, s1);
  }
  return s_in < s_out;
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
