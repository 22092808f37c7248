// SPDX-License-Identifier: Apache-2.0
/// @file reprojection_test.cc
/// @brief Boundary extraction and rasterization of voxel sets against analytic answers.
#include "obscura/report/reprojection.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/test_dataset.h"

namespace obscura {
namespace {

openvdb::FloatGrid::Ptr BoxGrid(int n, bool as_tile, double voxel_size_m) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size_m));
  const openvdb::CoordBBox box(openvdb::Coord(0), openvdb::Coord(n - 1));
  if (as_tile) {
    grid->tree().fill(box, 0.9f, true);  // n = 8 at an aligned origin becomes one leaf-sized tile
  } else {
    for (auto it = box.begin(); it; ++it) grid->tree().setValue(*it, 0.9f);
  }
  return grid;
}

TEST(OccupiedBoundaryVoxels, SolidCubeHasItsSurfaceShell) {
  for (bool tile : {false, true}) {
    const int n = 8;
    auto grid = BoxGrid(n, tile, 0.1);
    const auto boundary = OccupiedBoundaryVoxels(*grid, 0.5f);
    EXPECT_EQ(boundary.size(), static_cast<size_t>(n * n * n - (n - 2) * (n - 2) * (n - 2))) << "tile " << tile;
  }
}

TEST(OccupiedBoundaryVoxels, BelowThresholdIsEmpty) {
  auto grid = BoxGrid(6, false, 0.1);
  EXPECT_TRUE(OccupiedBoundaryVoxels(*grid, 0.95f).empty());
}

// The image of an axis-aligned box is the convex hull of its 8 projected corners (pinhole camera):
// the rasterized voxels must cover it with an IoU close to 1 (pixels on the edge may differ).
TEST(ReprojectOccupancy, BoxProjectsToTheHullOfItsCorners) {
  const double s = 0.05;
  const int n = 8;
  auto grid = BoxGrid(n, false, s);
  const Camera cam = testing::LookAtCamera("c", {1.5, -2.0, 1.2}, {0.2, 0.2, 0.2}, 320, 240, 400);
  const cv::Mat mask = ReprojectOccupancy(*grid, 0.5f, {cam})[0];
  std::vector<cv::Point2f> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1) ? (n - 0.5) * s : -0.5 * s, (k & 2) ? (n - 0.5) * s : -0.5 * s,
                            (k & 4) ? (n - 0.5) * s : -0.5 * s);
    const Eigen::Vector2d px = *cam.Project(c);
    corners.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  cv::Mat expected(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < expected.rows; ++y)
    for (int x = 0; x < expected.cols; ++x)
      if (cv::pointPolygonTest(hull, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), false) >= 0)
        expected.at<uint8_t>(y, x) = 255;
  ASSERT_GT(cv::countNonZero(expected), 1000);
  EXPECT_GE(MaskIoU(mask, expected), 0.97);
}

TEST(ReprojectOccupancy, BehindTheCameraDrawsNothing) {
  auto grid = BoxGrid(4, false, 0.05);
  const Camera cam = testing::LookAtCamera("c", {0, -2.0, 0.1}, {0, -4.0, 0.1}, 64, 48, 60);
  EXPECT_EQ(cv::countNonZero(ReprojectOccupancy(*grid, 0.5f, {cam})[0]), 0);
}

TEST(MaskIoU, KnownOverlap) {
  cv::Mat a(10, 10, CV_8UC1, cv::Scalar(0)), b(10, 10, CV_8UC1, cv::Scalar(0));
  a(cv::Rect(0, 0, 4, 10)).setTo(255);  // 40 pixels
  b(cv::Rect(2, 0, 4, 10)).setTo(255);  // 40 pixels, 20 shared
  EXPECT_NEAR(MaskIoU(a, b), 20.0 / 60.0, 1e-12);
  EXPECT_EQ(MaskIoU(cv::Mat(3, 3, CV_8UC1, cv::Scalar(0)), cv::Mat(3, 3, CV_8UC1, cv::Scalar(0))), 1.0);
}

}  // namespace
}  // namespace obscura
