// SPDX-License-Identifier: Apache-2.0
/// @file coverage_test.cc
/// @brief Coverage on analytic rigs whose visible fractions are known exactly.
#include <gtest/gtest.h>

#include "core/test_dataset.h"
#include "obscura/core/coverage.h"

namespace obscura {
namespace {

/// Box x in [-1, 1], y in [-0.5, 0.5], z in [5, 6] at 0.1 m: 21 x 11 x 11 voxels.
VolumeSpec TestBox() {
  VolumeSpec v;
  v.min_m = {-1, -0.5, 5};
  v.max_m = {1, 0.5, 6};
  v.voxel_size_m = 0.1;
  return v;
}

/// Camera at the origin looking down +z (identity pose), 200x200 px, focal 100 px.
Camera Forward(const std::string& name, double cx) {
  Camera c;
  c.name = name;
  c.image_width = c.image_height = 200;
  c.K << 100, 0, cx, 0, 100, 99.5, 0, 0, 1;
  return c;
}

TEST(Coverage, CameraSeeingTheWholeBoxCoversEverything) {
  // |x/z| <= 0.2 -> |u - 99.5| <= 20 px: the box is well inside the image.
  const CoverageSummary s = ComputeCoverage({Forward("all", 99.5)}, TestBox());
  EXPECT_EQ(s.samples, 21 * 11 * 11);
  ASSERT_EQ(s.fraction_seen_by_camera.size(), 1u);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_camera[0], 1.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_all, 1.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_at_least_2, 0.0);
}

TEST(Coverage, HalfOutsideAndBehindGiveKnownFractions) {
  // Principal point on the left image edge (cx = -0.5): only voxels with x >= 0 are in the image,
  // i.e. 11 of the 21 columns. A camera turned around (R = diag(1, -1, -1)) sees nothing.
  Camera behind = Forward("behind", 99.5);
  behind.cam_from_world_R = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const std::vector<Camera> cams = {Forward("all", 99.5), Forward("half", -0.5), behind};
  const CoverageSummary s = ComputeCoverage(cams, TestBox());
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_camera[0], 1.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_camera[1], 11.0 / 21.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_camera[2], 0.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_at_least_2, 11.0 / 21.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_at_least_3, 0.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_all, 0.0);
}

TEST(Coverage, SubsampledLatticeEstimatesTheSameFraction) {
  // 201 columns at 0.01 m subsampled to <= 16 per axis: the x >= 0 fraction stays about 1/2.
  VolumeSpec v = TestBox();
  v.voxel_size_m = 0.01;
  CoverageOptions o;
  o.max_samples_per_axis = 16;
  const CoverageSummary s = ComputeCoverage({Forward("half", -0.5)}, v, o);
  EXPECT_LE(s.samples, 17L * 17 * 17);
  EXPECT_NEAR(s.fraction_seen_by_camera[0], 0.5, 0.05);
}

TEST(Coverage, RingOfCamerasSeesTheCentreFromEveryView) {
  const std::vector<Camera> cams = testing::RingCameras(4, 64, 48);
  VolumeSpec v;
  v.min_m = {-0.1, -0.1, 0.4};
  v.max_m = {0.1, 0.1, 0.6};
  v.voxel_size_m = 0.05;
  const CoverageSummary s = ComputeCoverage(cams, v);
  for (double f : s.fraction_seen_by_camera) EXPECT_DOUBLE_EQ(f, 1.0);
  EXPECT_DOUBLE_EQ(s.fraction_seen_by_at_least_3, 1.0);
}

}  // namespace
}  // namespace obscura
