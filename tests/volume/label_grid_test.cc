// SPDX-License-Identifier: Apache-2.0
/// @file label_grid_test.cc
/// @brief The label grid's argmax rule against a per-voxel brute force, tiles included.
#include "obscura/volume/label_grid.h"

#include <gtest/gtest.h>

#include <random>

namespace obscura {
namespace {

TEST(LabelGrid, ArgmaxOverObjectsAndUnknownAboveHalf) {
  const auto xf = openvdb::math::Transform::createLinearTransform(0.02);
  std::vector<openvdb::FloatGrid::Ptr> grids;
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int g = 0; g < 3; ++g) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(xf->copy());
    auto acc = grid->getAccessor();
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        for (int k = 0; k < 6; ++k)
          if (u(gen) < 0.6f) acc.setValue(openvdb::Coord(i + 8 * g, j, k), u(gen));
    grids.push_back(grid);
  }
  // A tile of object 2 at p = 0.8 over voxels where the other grids have values.
  grids[1]->tree().fill(openvdb::CoordBBox(openvdb::Coord(16, 0, 8), openvdb::Coord(23, 7, 15)), 0.8f, true);
  grids[2]->tree().setValue(openvdb::Coord(17, 1, 9), 0.85f);  // U beats the tile here
  grids[0]->tree().setValue(openvdb::Coord(18, 2, 10), 0.8f);  // tie: the lower label wins

  const auto label = BuildLabelGrid({grids[0], grids[1]}, grids[2]);
  EXPECT_EQ(label->getName(), "label");
  EXPECT_EQ(label->background(), 0.0f);
  auto la = label->getConstAccessor();
  long labelled = 0;
  for (int i = -2; i < 45; ++i)
    for (int j = -2; j < 22; ++j)
      for (int k = -2; k < 18; ++k) {
        const openvdb::Coord c(i, j, k);
        const float p1 = grids[0]->tree().getValue(c), p2 = grids[1]->tree().getValue(c), pu = grids[2]->tree().getValue(c);
        float want = 0;
        const float best = std::max({p1, p2, pu});
        if (best >= 0.5f) want = (p1 == best) ? 1.0f : (p2 == best) ? 2.0f : -1.0f;
        ASSERT_EQ(la.getValue(c), want) << c;
        ASSERT_EQ(la.isValueOn(c), want != 0.0f) << c;
        labelled += want != 0;
      }
  EXPECT_GT(labelled, 500);
  EXPECT_EQ(la.getValue(openvdb::Coord(17, 1, 9)), -1.0f);
  EXPECT_EQ(la.getValue(openvdb::Coord(18, 2, 10)), 1.0f);
  EXPECT_EQ(la.getValue(openvdb::Coord(20, 5, 12)), 2.0f);
}

TEST(LabelGrid, LargeTilesStayTilesWhereTheOtherGridsAreEmpty) {
  // 512^3 voxels of tiles (e.g. unseen space at the prior): voxelizing them would take gigabytes.
  auto p1 = openvdb::FloatGrid::create(0.0f);
  p1->tree().fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(511)), 0.6f, true);
  auto pu = openvdb::FloatGrid::create(0.0f);
  pu->tree().setValue(openvdb::Coord(3, 4, 5), 0.9f);  // splits only the tile around one voxel
  const auto label = BuildLabelGrid({p1}, pu);
  EXPECT_EQ(label->activeVoxelCount(), 512ull * 512 * 512);
  EXPECT_LE(label->tree().leafCount(), 1u);
  EXPECT_EQ(label->tree().getValue(openvdb::Coord(3, 4, 5)), -1.0f);
  EXPECT_EQ(label->tree().getValue(openvdb::Coord(3, 4, 6)), 1.0f);
  EXPECT_EQ(label->tree().getValue(openvdb::Coord(400, 500, 300)), 1.0f);
}

TEST(LabelGrid, NoInputsGiveAnEmptyGrid) {
  const auto label = BuildLabelGrid({}, nullptr);
  EXPECT_EQ(label->activeVoxelCount(), 0u);
}

}  // namespace
}  // namespace obscura
