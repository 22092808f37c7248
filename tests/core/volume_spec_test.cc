// SPDX-License-Identifier: Apache-2.0
/// @file volume_spec_test.cc
/// @brief The voxel lattice (centre of ijk at ijk * voxel_size_m) against a brute-force count.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "obscura/core/volume_spec.h"

namespace obscura {
namespace {

VolumeSpec Box(Eigen::Vector3d min_m, Eigen::Vector3d max_m, double voxel_size_m) {
  VolumeSpec v;
  v.min_m = min_m;
  v.max_m = max_m;
  v.voxel_size_m = voxel_size_m;
  return v;
}

TEST(VolumeSpec, UnitCubeOnTheLatticeIncludesBothFaces) {
  const VolumeSpec v = Box({0, 0, 0}, {1, 1, 1}, 0.25);
  EXPECT_EQ(v.IndexMin(), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(v.IndexMax(), Eigen::Vector3i(4, 4, 4));
  EXPECT_EQ(v.Dims(), Eigen::Vector3i(5, 5, 5));
  EXPECT_EQ(v.VoxelCount(), 125);
  EXPECT_DOUBLE_EQ(v.VolumeM3(), 1.0);
  EXPECT_EQ(v.VoxelCenter({4, 2, 1}), Eigen::Vector3d(1.0, 0.5, 0.25));
}

TEST(VolumeSpec, FacesOnLatticePointsSurviveRoundingOfDecimalSizes) {
  // 0.3 / 0.1 = 2.9999999999999996 and 0.7 / 0.1 = 6.999999999999999 in binary floating point.
  const VolumeSpec v = Box({0.3, -0.7, 0.0}, {0.7, -0.3, 0.1}, 0.1);
  EXPECT_EQ(v.IndexMin(), Eigen::Vector3i(3, -7, 0));
  EXPECT_EQ(v.IndexMax(), Eigen::Vector3i(7, -3, 1));
  EXPECT_EQ(v.VoxelCount(), 5 * 5 * 2);
}

TEST(VolumeSpec, OffLatticeFacesKeepOnlyCentresInside) {
  const VolumeSpec v = Box({-0.31, 0.05, -1.0}, {0.29, 0.15, -0.95}, 0.1);
  EXPECT_EQ(v.IndexMin(), Eigen::Vector3i(-3, 1, -10));
  EXPECT_EQ(v.IndexMax(), Eigen::Vector3i(2, 1, -10));
  EXPECT_EQ(v.VoxelCount(), 6);
}

TEST(VolumeSpec, BoxWithoutAnyCentreIsEmpty) {
  const VolumeSpec v = Box({0.01, 0, 0}, {0.09, 1, 1}, 0.1);
  EXPECT_EQ(v.Dims().x(), 0);
  EXPECT_EQ(v.VoxelCount(), 0);
  const VolumeSpec inverted = Box({1, 1, 1}, {0, 0, 0}, 0.1);
  EXPECT_EQ(inverted.VoxelCount(), 0);
}

TEST(VolumeSpec, RandomBoxesMatchABruteForceCountOfCentres) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> corner(-2.0, 2.0), extent(0.0, 1.5), size(0.05, 0.3);
  for (int trial = 0; trial < 200; ++trial) {
    const double vs = size(rng);
    const Eigen::Vector3d lo(corner(rng), corner(rng), corner(rng));
    const Eigen::Vector3d hi = lo + Eigen::Vector3d(extent(rng), extent(rng), extent(rng));
    const VolumeSpec v = Box(lo, hi, vs);
    for (int a = 0; a < 3; ++a) {
      int first = 1 << 30, last = -(1 << 30), count = 0;
      for (int i = -100; i <= 100; ++i) {
        const double c = i * vs;
        if (c >= lo[a] && c <= hi[a]) {
          first = std::min(first, i);
          last = std::max(last, i);
          ++count;
        }
      }
      EXPECT_EQ(v.Dims()[a], count) << "trial " << trial << " axis " << a;
      if (count > 0) {
        EXPECT_EQ(v.IndexMin()[a], first);
        EXPECT_EQ(v.IndexMax()[a], last);
      }
    }
  }
}

}  // namespace
}  // namespace obscura
