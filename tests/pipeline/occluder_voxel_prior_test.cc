// SPDX-License-Identifier: Apache-2.0
/// @file occluder_voxel_prior_test.cc
/// @brief The Sect. 3.1.6 factor at the voxel itself: the closed form against the paper's sum over
///        (O, G) enumerated, and its application to a hull grid around one reliable occluder voxel.
#include "pipeline/occluder_voxel_prior.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace obscura {
namespace {

double Logit(double p) { return std::log(p / (1 - p)); }
double Sigmoid(double l) { return 1 / (1 + std::exp(-l)); }

TEST(OccluderVoxelPrior, ClosedFormEqualsTheSumOverOccluderAndObjectStates) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.02, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int views = 1 + trial % 9;
    const double pi = 0.1 + 0.8 * u(rng), p_o = trial % 10 == 0 ? 0.0 : u(rng), p_go = 0.01 + 0.2 * u(rng);
    // E_i(O = 0, G) per view; with O = 1 the view sees the occluder: E_i(1, G) = E_i(0, 0).
    double l1 = 1, l0 = 1, log_r = 0;
    for (int i = 0; i < views; ++i) {
      const double e1 = u(rng), e0 = u(rng);
      l1 *= e1;
      l0 *= e0;
      log_r += std::log(e1 / e0);
    }
    const double g1 = p_o * p_go * l0 + (1 - p_o) * pi * l1;          // Σ_O p(O) p(G=1|O) Π E(O, 1)
    const double g0 = p_o * (1 - p_go) * l0 + (1 - p_o) * (1 - pi) * l0;  // ... G = 0
    const double expected = std::log(g1 / g0);
    const double logit_hull = Logit(pi) + log_r;
    EXPECT_NEAR(OccluderVoxelPosteriorLogit(logit_hull, p_o, pi, p_go), expected, 1e-9) << "trial " << trial;
  }
  // The limits: no occluder leaves the hull alone; a certain one gives P_go whatever the views say.
  EXPECT_DOUBLE_EQ(OccluderVoxelPosteriorLogit(1.7, 0.0, 0.5, 0.01), 1.7);
  EXPECT_NEAR(Sigmoid(OccluderVoxelPosteriorLogit(9.0, 1.0, 0.5, 0.01)), 0.01, 1e-12);
  EXPECT_NEAR(Sigmoid(OccluderVoxelPosteriorLogit(-9.0, 1.0, 0.5, 0.01)), 0.01, 1e-12);
}

/// A map over 9 views with one reliable occluder voxel at `reliable` and one voxel that only one
/// view ever saw with something behind it (R = 1/3 < 0.8) at `unreliable`, both with p ~ 1.
OccluderMap TwoVoxelMap(const Eigen::Vector3i& reliable, const Eigen::Vector3i& unreliable) {
  const int views = 9;
  OccluderMap map(OccluderMapOptions{}, views);
  map.BeginFrame(0);
  std::vector<uint8_t> all(views, 255), one(views, 0);
  one[0] = 255;
  map.AddEvidence(reliable, OccluderMap::QuantizeLogOdds(20.0), views, all.data());
  map.AddEvidence(unreliable, OccluderMap::QuantizeLogOdds(20.0), views, one.data());
  return map;
}

TEST(OccluderVoxelPrior, ReliableOccluderVoxelLosesItsDynamicPosteriorAndNothingElseChanges) {
  const Eigen::Vector3i reliable(5, 0, 3), unreliable(-4, 2, 1);
  const OccluderMap map = TwoVoxelMap(reliable, unreliable);
  ASSERT_GT(map.Reliability(reliable), 0.8);
  ASSERT_LT(map.Reliability(unreliable), 0.8);
  const double h_d = 0.02, h_m = map.resolution_m();  // 2 cm dynamic voxels in 4 cm map voxels
  ASSERT_NEAR(h_m, 2 * h_d, 1e-12);

  auto p = openvdb::FloatGrid::create(0.0f);
  p->setTransform(openvdb::math::Transform::createLinearTransform(h_d));
  // An occupied block around both map voxels: a tile (8^3, all 0.9) plus single voxels at 0.97.
  p->tree().addTile(1, openvdb::Coord(8, -8, 0), 0.9f, true);  // x 8..15, y -8..-1, z 0..7
  p->tree().addTile(1, openvdb::Coord(8, 0, 0), 0.9f, true);   // x 8..15, y 0..7, z 0..7
  for (int i = -10; i <= -6; ++i)
    for (int j = 2; j <= 6; ++j)
      for (int k = 0; k <= 4; ++k) p->tree().setValue(openvdb::Coord(i, j, k), 0.97f);
  const auto before = p->deepCopy();

  OcclusionPriorOptions options;  // P_go = 0.01
  const OccluderVoxelPriorSummary s = ApplyOccluderVoxelPrior(map, options, 0.5, 0.05, p.get());
  EXPECT_EQ(s.map_voxels, 1);
  // Map voxel (5, 0, 3) spans [0.18, 0.22) x [-0.02, 0.02) x [0.10, 0.14) m: the dynamic voxels
  // centred there are x 9..10, y -1..0, z 5..6 (8 voxels, inside the tiles).
  EXPECT_EQ(s.voxels_changed, 8);
  EXPECT_EQ(s.voxels_cleared, 8);  // 0.9 -> about P_go = 0.01, below p_min_stored
  auto acc = p->getConstAccessor();
  auto ref = before->getConstAccessor();
  for (int i = 4; i <= 16; ++i)
    for (int j = -8; j <= 7; ++j)
      for (int k = 0; k <= 7; ++k) {
        const openvdb::Coord c(i, j, k);
        const bool in_reliable = (i == 9 || i == 10) && (j == -1 || j == 0) && (k == 5 || k == 6);
        if (in_reliable) {
          EXPECT_FALSE(acc.isValueOn(c)) << c;
          EXPECT_EQ(acc.getValue(c), 0.0f) << c;
        } else {
          EXPECT_EQ(acc.getValue(c), ref.getValue(c)) << c;
        }
      }
  // The unreliable voxel's dynamic voxels keep their posterior.
  for (int i = -10; i <= -6; ++i)
    for (int j = 2; j <= 6; ++j)
      for (int k = 0; k <= 4; ++k) EXPECT_EQ(acc.getValue(openvdb::Coord(i, j, k)), 0.97f);
}

}  // namespace
}  // namespace obscura
