// SPDX-License-Identifier: Apache-2.0
/// @file occluded_recall_test.cc
/// @brief occluded_recall / occluded_recall_2 (occluded_recall.h) on a hand-made scene: two
///        cameras, a column of true voxels, images that hide some of them by a "static occluder"
///        (person in the true silhouette, background in the visible mask), counted by brute force.
#include "obscura/eval/occluded_recall.h"

#include <gtest/gtest.h>

namespace obscura::eval {
namespace {

/// A 100 x 100 pinhole camera at `centre` looking along +z (f = 100 px, principal point 50, 50).
Camera CameraAt(const Eigen::Vector3d& centre, const std::string& name) {
  Camera cam;
  cam.name = name;
  cam.image_width = cam.image_height = 100;
  cam.K << 100, 0, 50, 0, 100, 50, 0, 0, 1;
  cam.cam_from_world_R.setIdentity();
  cam.cam_from_world_t = -centre;
  return cam;
}

TEST(OccludedRecall, CountsVoxelsWhosePixelIsAPersonInTheSilhouetteButNotInTheVisibleMask) {
  const double h = 0.02;
  // True voxels (i, 0, 100) for i = 0..9: x = 0 .. 0.18 m at depth 2 m: pixels u = 50 .. 59, v = 50.
  auto truth = openvdb::FloatGrid::create(0.0f);
  auto predicted = openvdb::FloatGrid::create(0.0f);
  for (int i = 0; i < 10; ++i) truth->tree().setValueOn(openvdb::Coord(i, 0, 100), 1.0f);
  for (int i = 0; i < 10; i += 2) predicted->tree().setValueOn(openvdb::Coord(i, 0, 100), 1.0f);  // even i found
  const std::vector<Camera> cams = {CameraAt(Eigen::Vector3d::Zero(), "a"), CameraAt(Eigen::Vector3d::Zero(), "b")};
  // Both views see the person at every voxel's pixel; view a's visible mask loses u = 50..55
  // (voxels 0..5), view b's loses u = 54..59 (voxels 4..9); a person in front of another (view b at
  // u = 50: both images show label 2) hides nothing.
  std::vector<cv::Mat> sil(2, cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))), vis(2);
  for (int k = 0; k < 2; ++k) {
    sil[k] = cv::Mat(100, 100, CV_8UC1, cv::Scalar(0));
    sil[k](cv::Rect(50, 50, 10, 1)).setTo(1);
    vis[k] = sil[k].clone();
  }
  vis[0](cv::Rect(50, 50, 6, 1)).setTo(0);
  vis[1](cv::Rect(54, 50, 6, 1)).setTo(0);
  sil[1].at<uint8_t>(50, 50) = vis[1].at<uint8_t>(50, 50) = 2;
  const openvdb::CoordBBox box(openvdb::Coord(-100), openvdb::Coord(200));
  const OccludedRecallCounts c = CountOccludedRecall(*truth, *predicted, box, h, cams, sil, vis);
  // Brute force: hidden from >= 1 view: voxels 0..9 (all), found: 0, 2, 4, 6, 8; from both: 4, 5.
  EXPECT_EQ(c.hidden_1, 10);
  EXPECT_EQ(c.found_1, 5);
  EXPECT_EQ(c.hidden_2, 2);
  EXPECT_EQ(c.found_2, 1);
  EXPECT_DOUBLE_EQ(*c.Recall1(), 0.5);
  EXPECT_DOUBLE_EQ(*c.Recall2(), 0.5);
  // Outside the volume's box nothing counts; no hidden voxel: no recall.
  const OccludedRecallCounts none =
      CountOccludedRecall(*truth, *predicted, openvdb::CoordBBox(openvdb::Coord(-5), openvdb::Coord(-1)), h, cams, sil, vis);
  EXPECT_EQ(none.hidden_1, 0);
  EXPECT_FALSE(none.Recall1().has_value());
}

}  // namespace
}  // namespace obscura::eval
