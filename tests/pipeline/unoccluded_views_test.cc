// SPDX-License-Identifier: Apache-2.0
/// @file unoccluded_views_test.cc
/// @brief The min-views rule with known occluders: three cameras around the origin, camera 0 with a
///        known occluder at 2.0 m depth over its whole image. Voxels behind it are seen by two views.
#include "pipeline/unoccluded_views.h"

#include <gtest/gtest.h>

#include <limits>

#include "volume/sphere_scene.h"

namespace obscura {
namespace {

std::vector<Camera> ThreeCameras() {
  return {testing::LookAtCamera("c0", {-2.5, 0, 0}, {0, 0, 0}, 100, 80, 60),
          testing::LookAtCamera("c1", {0, -2.5, 0}, {0, 0, 0}, 100, 80, 60),
          testing::LookAtCamera("c2", {0, 2.5, 0.3}, {0, 0, 0}, 100, 80, 60)};
}

std::vector<ViewOcclusion> WallForCameraZero(float p_front) {
  std::vector<ViewOcclusion> occlusion(3);
  occlusion[0].front_depth_m = cv::Mat(60, 80, CV_32FC1, cv::Scalar(2.5f));  // the plane x = 0
  occlusion[0].p_front = cv::Mat(60, 80, CV_32FC1, cv::Scalar(p_front));
  return occlusion;
}

openvdb::FloatGrid::Ptr Row() {  // voxels x = -0.2 .. 0.2 m on the x axis, 2 cm apart
  auto p = openvdb::FloatGrid::create(0.0f);
  p->setTransform(openvdb::math::Transform::createLinearTransform(0.02));
  for (int i = -10; i <= 10; ++i) p->tree().setValueOn(openvdb::Coord(i, 0, 0), 0.9f);
  return p;
}

TEST(RestrictToUnoccludedViews, VoxelsBehindAKnownOccluderNeedTheOtherViews) {
  const auto cameras = ThreeCameras();
  // min_views 2: everything is still seen by cameras 1 and 2.
  auto p = Row();
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, WallForCameraZero(1.0f), 2, p.get()), 0);
  EXPECT_EQ(p->activeVoxelCount(), 21u);
  // min_views 3: the voxels behind the wall (x > 0, depth > 2.5 m in camera 0) go.
  p = Row();
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, WallForCameraZero(1.0f), 3, p.get()), 10);
  for (int i = -10; i <= 10; ++i)
    EXPECT_EQ(p->tree().isValueOn(openvdb::Coord(i, 0, 0)), i <= 0) << i;
  EXPECT_EQ(p->tree().getValue(openvdb::Coord(5, 0, 0)), 0.0f);
  // An occluder below kHiddenViewMinPFront hides nothing; no occlusion at all changes nothing.
  p = Row();
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, WallForCameraZero(0.3f), 3, p.get()), 0);
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, {}, 3, p.get()), 0);
  EXPECT_EQ(p->activeVoxelCount(), 21u);
}

TEST(RestrictToUnoccludedViews, VoxelsOutsideTheImagesAreNotSeen) {
  const auto cameras = ThreeCameras();
  auto p = openvdb::FloatGrid::create(0.0f);
  p->setTransform(openvdb::math::Transform::createLinearTransform(0.02));
  p->tree().setValueOn(openvdb::Coord(0, 0, 0), 0.9f);
  p->tree().setValueOn(openvdb::Coord(0, 0, 150), 0.9f);  // 3 m up: outside every image
  std::vector<ViewOcclusion> none(3);                       // entries present, all Empty():
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, none, 2, p.get()), 0);  // the hull's own rule held
  EXPECT_EQ(RestrictToUnoccludedViews(cameras, WallForCameraZero(0.0f), 2, p.get()), 1);
  EXPECT_TRUE(p->tree().isValueOn(openvdb::Coord(0, 0, 0)));
  EXPECT_FALSE(p->tree().isValueOn(openvdb::Coord(0, 0, 150)));
}

}  // namespace
}  // namespace obscura
