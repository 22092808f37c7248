// SPDX-License-Identifier: Apache-2.0
/// @file block_inference_test.cc
/// @brief 2x2x2 blocks (block_inference.h): grouping, the settled-block rule, block regions that
///        hold every voxel footprint.
#include "obscura/multiobject/block_inference.h"

#include <gtest/gtest.h>

#include <set>

#include "obscura/multiobject/analytic_scene.h"

namespace obscura::multiobject {
namespace {

TEST(GroupIntoBlocks, EveryVoxelLiesInsideItsBlockIncludingNegativeIndices) {
  const ActiveVoxels voxels = ActiveVoxelsInBox({-3, -2, 0}, {2, 3, 3}, 0.02);
  const VoxelBlocks b = GroupIntoBlocks(voxels);
  ASSERT_EQ(b.block_of.size(), voxels.size());
  EXPECT_NEAR(b.blocks.voxel_size_m, 0.04, 1e-12);
  // x -3..2 -> blocks -2..1 (floor(-3/2) = -2), y -2..3 -> -1..1, z 0..3 -> 0..1: 4 x 3 x 2.
  EXPECT_EQ(b.blocks.size(), 24u);
  std::set<std::tuple<int, int, int>> unique;
  for (const auto& c : b.blocks.ijk) unique.insert({c.x(), c.y(), c.z()});
  EXPECT_EQ(unique.size(), b.blocks.size());
  for (size_t v = 0; v < voxels.size(); ++v) {
    // The block's centre is within half a voxel of each axis of its voxels' centres.
    const Eigen::Vector3d d = voxels.Center(v) - b.blocks.Center(b.block_of[v]);
    EXPECT_NEAR(std::abs(d.x()), 0.01, 1e-9) << v;
    EXPECT_NEAR(std::abs(d.y()), 0.01, 1e-9) << v;
    EXPECT_NEAR(std::abs(d.z()), 0.01, 1e-9) << v;
  }
}

TEST(SettledBlocks, OnlyBlocksWhoseNeighbourhoodSharesAConfidentLabelAreSettled) {
  // A 5x5x5 block cube, label 1 (p = 0.995) in the inner 3x3x3, ∅ (p = 0.999) outside; one inner
  // corner block is uncertain (p = 0.9).
  ActiveVoxels blocks = ActiveVoxelsInBox({0, 0, 0}, {4, 4, 4}, 0.04);
  LabelDistributions p;
  p.Resize(blocks.size(), 3);
  size_t uncertain = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::Vector3i c = blocks.ijk[b];
    const bool inner = (c.array() >= 1).all() && (c.array() <= 3).all();
    float* row = p.Row(b);
    if (inner) {
      row[1] = 0.995f, row[0] = 0.004f, row[2] = 0.001f;
    } else {
      row[0] = 0.999f, row[1] = 0.001f;
    }
    if (c == Eigen::Vector3i(1, 1, 1)) {
      row[1] = 0.9f, row[0] = 0.1f, row[2] = 0.f;
      uncertain = b;
    }
  }
  const std::vector<uint8_t> settled = SettledBlocks(blocks, p, 0.99);
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::Vector3i c = blocks.ijk[b];
    // Label 1 region: only the centre block (2,2,2) has all 26 neighbours labelled 1.
    // ∅ region: the outer shell touches the label region (not settled) except the blocks whose
    // neighbourhood stays in the shell; every shell block on the cube's boundary has inactive
    // neighbours, which count as ∅.
    bool expect = false;
    const bool inner = (c.array() >= 1).all() && (c.array() <= 3).all();
    if (inner) {
      expect = c == Eigen::Vector3i(2, 2, 2);
    } else {
      bool touches_inner = false;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
            touches_inner |= (n.array() >= 1).all() && (n.array() <= 3).all();
          }
      expect = !touches_inner;
    }
    EXPECT_EQ(settled[b] != 0, expect) << c.transpose();
  }
  EXPECT_FALSE(settled[uncertain]);
  // A lower threshold does not settle a block whose neighbour disagrees.
  p.Row(uncertain)[1] = 0.3f, p.Row(uncertain)[0] = 0.7f;
  const std::vector<uint8_t> s2 = SettledBlocks(blocks, p, 0.5);
  for (size_t b = 0; b < blocks.size(); ++b)
    if (blocks.ijk[b] == Eigen::Vector3i(2, 2, 2)) EXPECT_FALSE(s2[b]);
}

TEST(VoxelRegionsAroundBlocks, HoldEveryFootprintOfTheBlocksVoxels) {
  const auto cameras = MakeRingCameras(4, 3.0, 2.0, Eigen::Vector3d(0, 0, 0.9), 320, 240, 300);
  const ActiveVoxels voxels = ActiveVoxelsInBox({-12, -12, 0}, {11, 11, 80}, 0.02);
  const VoxelBlocks b = GroupIntoBlocks(voxels);
  VoxelProjections bp = ProjectVoxels(cameras, b.blocks);
  const std::vector<cv::Rect> roi = VoxelRegionsAroundBlocks(cameras, bp, voxels.voxel_size_m);
  EXPECT_TRUE(SetRegionsOfInterest(cameras, roi, &bp));
  VoxelProjections vp = ProjectVoxels(cameras, voxels);
  for (size_t i = 0; i < cameras.size(); ++i)
    EXPECT_EQ(vp.roi[i] & roi[i], vp.roi[i]) << "view " << i;
  ASSERT_TRUE(SetRegionsOfInterest(cameras, roi, &vp));
  for (size_t k = 0; k < vp.pixel.size(); ++k) {
    if (vp.pixel[k] < 0) continue;
    const int i = static_cast<int>(k % cameras.size());
    const int px = vp.pixel[k], w = cameras[i].image_width;
    EXPECT_EQ(vp.roi_index[k], (px / w - roi[i].y) * roi[i].width + (px % w - roi[i].x));
  }
  // A region that misses footprints is refused and leaves the projections unchanged.
  std::vector<cv::Rect> small = roi;
  small[0] = cv::Rect(roi[0].x + 5, roi[0].y + 5, 4, 4);
  const std::vector<int32_t> before = vp.roi_index;
  EXPECT_FALSE(SetRegionsOfInterest(cameras, small, &vp));
  EXPECT_EQ(vp.roi_index, before);
}

}  // namespace
}  // namespace obscura::multiobject
