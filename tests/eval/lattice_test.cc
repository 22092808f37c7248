// SPDX-License-Identifier: Apache-2.0
/// @file lattice_test.cc
/// @brief Volume boxes, lattice checks, tile expansion and nearest resampling (vs brute force).
#include "obscura/eval/lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eval/eval_dataset.h"
#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

using testing::Box;
using testing::EmptyGrid;

TEST(VolumeIndexBox, HoldsTheVoxelCentresInsideTheVolume) {
  VolumeSpec volume;
  volume.min_m = {-0.5, -0.5, 0.0};
  volume.max_m = {0.5, 0.5, 1.0};
  const openvdb::CoordBBox box = VolumeIndexBox(volume, 0.02);
  EXPECT_EQ(box.min(), openvdb::Coord(-25, -25, 0));
  EXPECT_EQ(box.max(), openvdb::Coord(25, 25, 50));
  const openvdb::CoordBBox coarse = VolumeIndexBox(volume, 0.3);  // centres at -0.3, 0, 0.3 / 0..0.9
  EXPECT_EQ(coarse.min(), openvdb::Coord(-1, -1, 0));
  EXPECT_EQ(coarse.max(), openvdb::Coord(1, 1, 3));
}

TEST(LatticeVoxelSize, AcceptsTheContractAndRejectsOffsetOrAnisotropicTransforms) {
  auto grid = EmptyGrid("label", 0.04);
  EXPECT_DOUBLE_EQ(LatticeVoxelSize(*grid, "test"), 0.04);
  auto offset = EmptyGrid("label", 0.04);
  offset->transform().postTranslate(openvdb::Vec3d(0.02, 0, 0));  // vertex-centred: not the contract
  EXPECT_THROW(LatticeVoxelSize(*offset, "test"), InputError);
  auto aniso = EmptyGrid("label");
  aniso->setTransform(openvdb::math::Transform::createLinearTransform(openvdb::Mat4R(
      0.02, 0., 0., 0., 0., 0.02, 0., 0., 0., 0., 0.04, 0., 0., 0., 0., 1.)));
  EXPECT_THROW(LatticeVoxelSize(*aniso, "test"), InputError);
}

TEST(ForEachActiveVoxel, ExpandsTilesClippedToTheBox) {
  auto grid = EmptyGrid("label");
  grid->tree().fill(Box(0, 0, 0, 7, 7, 7), 2.0f, true);  // exactly one leaf: stored as a tile
  grid->tree().setValueOn(openvdb::Coord(20, 0, 0), 3.0f);
  ASSERT_GT(grid->tree().activeTileCount(), 0u);
  long count = 0;
  double sum = 0;
  ForEachActiveVoxel(*grid, Box(2, 0, 0, 30, 7, 3), [&](const openvdb::Coord&, float v) {
    ++count;
    sum += v;
  });
  EXPECT_EQ(count, 6 * 8 * 4 + 1);
  EXPECT_DOUBLE_EQ(sum, 2.0 * 6 * 8 * 4 + 3.0);
  EXPECT_EQ(CountActiveOutside(*grid, Box(2, 0, 0, 30, 7, 3)), 8 * 8 * 8 - 6 * 8 * 4);
}

/// Checks ResampleNearest against a per-voxel nearest lookup over the whole destination box.
void ExpectNearestResampling(double h_src, double h_dst, unsigned seed) {
  std::mt19937 rng(seed);
  auto src = EmptyGrid("label", h_src);
  auto acc = src->getAccessor();
  for (int n = 0; n < 300; ++n)
    acc.setValueOn(openvdb::Coord(int(rng() % 24) - 12, int(rng() % 24) - 12, int(rng() % 24) - 12), float(1 + rng() % 5));
  src->tree().fill(Box(-16, -16, 0, -9, -9, 7), 9.0f, true);  // a tile
  const openvdb::CoordBBox dst_box = Box(-20, -15, -10, 18, 12, 14);
  const auto dst = ResampleNearest(*src, h_dst, dst_box);
  EXPECT_DOUBLE_EQ(LatticeVoxelSize(*dst, "dst"), h_dst);
  const double r = h_dst / h_src;
  auto dst_acc = dst->getConstAccessor();
  auto src_acc = src->getConstAccessor();
  long active = 0;
  for (auto it = dst_box.begin(); it; ++it) {
    const openvdb::Coord j = *it;
    // The source voxel whose cell [i - 1/2, i + 1/2) contains the world centre j * h_dst.
    const openvdb::Coord i(static_cast<int>(std::floor(j.x() * r + 0.5)), static_cast<int>(std::floor(j.y() * r + 0.5)),
                           static_cast<int>(std::floor(j.z() * r + 0.5)));
    float expected = 0, got = 0;
    const bool expected_on = src_acc.probeValue(i, expected);
    const bool got_on = dst_acc.probeValue(j, got);
    ASSERT_EQ(got_on, expected_on) << "dst " << j << " src " << i;
    if (expected_on) {
      EXPECT_EQ(got, expected);
      ++active;
    }
  }
  EXPECT_EQ(static_cast<long>(dst->activeVoxelCount()), active);
  EXPECT_GT(active, 0);
}

TEST(ResampleNearest, CoarseToFineMatchesPerVoxelLookup) { ExpectNearestResampling(0.04, 0.02, 1); }
TEST(ResampleNearest, FineToCoarseMatchesPerVoxelLookup) { ExpectNearestResampling(0.02, 0.05, 2); }
TEST(ResampleNearest, NonIntegralRatioMatchesPerVoxelLookup) { ExpectNearestResampling(0.03, 0.02, 3); }

TEST(ReadFloatGrid, MissingFileOrGridIsAnInputErrorNamingIt) {
  testing::TempDir dir;
  try {
    ReadFloatGrid(dir / "nope.vdb", "label");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.vdb"), std::string::npos);
  }
  testing::WriteGrids(dir / "a.vdb", {EmptyGrid("other")});
  try {
    ReadFloatGrid(dir / "a.vdb", "label");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'label'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("other"), std::string::npos);
  }
}

}  // namespace
}  // namespace obscura::eval
