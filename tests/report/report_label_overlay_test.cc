// SPDX-License-Identifier: Apache-2.0
/// @file report_label_overlay_test.cc
/// @brief Label overlays on a camera image: an analytic camera looks at labelled boxes; each
///        box's image carries its label's colour, U is grey, the nearer label is drawn on top.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "obscura/report/plot_canvas.h"
#include "obscura/report/plot_label_overlay.h"

namespace obscura {
namespace {

constexpr double kVoxel = 0.05;

/// 640x480, f = 500, centre (0, -5, 1), looking along +y (camera x = world x, y = -z, z = y).
Camera FrontCamera() {
  Camera c;
  c.name = "front";
  c.image_width = 640;
  c.image_height = 480;
  c.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  c.cam_from_world_R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  c.cam_from_world_t = -c.cam_from_world_R * Eigen::Vector3d(0, -5, 1);
  return c;
}

/// Fills the voxels whose centres lie in [lo, hi] (world metres) with `label`.
void FillBox(openvdb::FloatGrid& grid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, float label) {
  const openvdb::Coord a(std::lround(lo.x() / kVoxel), std::lround(lo.y() / kVoxel), std::lround(lo.z() / kVoxel));
  const openvdb::Coord b(std::lround(hi.x() / kVoxel), std::lround(hi.y() / kVoxel), std::lround(hi.z() / kVoxel));
  grid.tree().fill(openvdb::CoordBBox(a, b), label, true);
}

/// Label 1: a box at x -0.5..-0.2, depth y ~0; label 3: a larger box behind it (y ~1) whose
/// image contains label 1's; label 2 to the right; U low in the middle.
openvdb::FloatGrid::Ptr Labels() {
  openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.f);
  g->setTransform(openvdb::math::Transform::createLinearTransform(kVoxel));
  FillBox(*g, {-0.6, 0.9, 0.7}, {-0.1, 1.1, 1.3}, 3.f);
  FillBox(*g, {-0.5, -0.1, 0.8}, {-0.2, 0.1, 1.2}, 1.f);
  FillBox(*g, {0.2, -0.1, 0.8}, {0.5, 0.1, 1.2}, 2.f);
  FillBox(*g, {-0.1, -0.1, 0.2}, {0.1, 0.1, 0.4}, -1.f);
  return g;
}

cv::Vec3b Blend(uint8_t grey, const cv::Scalar& c, double alpha) {
  cv::Vec3b out;
  for (int ch = 0; ch < 3; ++ch) out[ch] = cv::saturate_cast<uint8_t>((1 - alpha) * grey + alpha * c[ch]);
  return out;
}

cv::Point Project(const Camera& cam, const Eigen::Vector3d& x) {
  const Eigen::Vector2d px = *cam.Project(x);
  return {static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))};
}

TEST(LabelOverlay, EachBoxCarriesItsLabelColourAndTheNearerOneWins) {
  const Camera cam = FrontCamera();
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  const openvdb::FloatGrid::Ptr labels = Labels();
  EXPECT_EQ(LabelsInGrid(*labels), (std::vector<int>{-1, 1, 2, 3}));
  const cv::Mat out = RenderLabelOverlay(image, *labels, cam, 640, 0.5);
  ASSERT_EQ(out.size(), image.size());
  // Label 1's centre: in front of label 3, so label 1's colour.
  EXPECT_EQ(out.at<cv::Vec3b>(Project(cam, {-0.35, 0, 1.0})), Blend(100, LabelColor(1), 0.5));
  EXPECT_EQ(out.at<cv::Vec3b>(Project(cam, {0.35, 0, 1.0})), Blend(100, LabelColor(2), 0.5));
  EXPECT_EQ(out.at<cv::Vec3b>(Project(cam, {0.0, 0, 0.3})), Blend(100, LabelColor(-1), 0.5));
  // Label 3 shows beside label 1 (x -0.15 at depth 1: right of label 1's image, inside its own).
  EXPECT_EQ(out.at<cv::Vec3b>(Project(cam, {-0.12, 1.0, 1.0})), Blend(100, LabelColor(3), 0.5));
  // Away from every box the image is untouched.
  EXPECT_EQ(out.at<cv::Vec3b>(40, 40), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(out.at<cv::Vec3b>(Project(cam, {0.0, 0, 1.8})), cv::Vec3b(100, 100, 100));
}

TEST(LabelOverlay, ThumbnailKeepsThePositions) {
  const Camera cam = FrontCamera();
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat out = RenderLabelOverlay(image, *Labels(), cam, 320, 0.5);
  ASSERT_EQ(out.size(), cv::Size(320, 240));
  const cv::Point p = Project(cam, {0.35, 0, 1.0});
  EXPECT_EQ(out.at<cv::Vec3b>(p.y / 2, p.x / 2), Blend(100, LabelColor(2), 0.5));
}

TEST(LabelOverlay, SheetOnlyForFramesWithALabelGrid) {
  const Camera cam = FrontCamera();
  ReportFrame f;
  f.frame = 7;
  f.images = {cv::Mat(480, 640, CV_8UC3, cv::Scalar(100, 100, 100))};
  ContactSheetOptions sheet;
  EXPECT_TRUE(RenderLabelOverlaySheet({f}, {cam}, sheet).empty());
  f.label = Labels();
  const cv::Mat out = RenderLabelOverlaySheet({f, f}, {cam}, sheet);
  ASSERT_FALSE(out.empty());
  EXPECT_GE(out.cols, 2 * sheet.thumbnail_width);  // two cells side by side
  EXPECT_GT(out.rows, 240);
}

}  // namespace
}  // namespace obscura
