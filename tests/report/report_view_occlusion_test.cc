// SPDX-License-Identifier: Apache-2.0
/// @file report_view_occlusion_test.cc
/// @brief The part of the reprojection hidden by the known occluder (plot_view_occlusion.h): a
///        person-sized block behind a reliable pillar. In the camera the pillar hides the block from,
///        the occluded part is where a ray meets the pillar before the block (checked per pixel
///        against the analytic cylinder), and the IoU on the visible part of a silhouette cut by
///        the pillar is ~1 where the plain IoU is low; in a camera that sees the block in full,
///        nothing is occluded.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/test_dataset.h"
#include "obscura/report/plot_view_occlusion.h"
#include "obscura/report/reprojection.h"

namespace obscura {
namespace {

constexpr double kRes = 0.05;      // occluder map lattice
constexpr double kRadius = 0.3;    // the pillar at the origin, z 0..2
constexpr double kVoxel = 0.04;    // the reconstruction's lattice

OccluderMap Pillar(int views) {
  OccluderMapOptions options;
  options.resolution_m = kRes;
  OccluderMap map(options, views);
  map.BeginFrame(0);
  const std::vector<uint8_t> reliable(views, 255);
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      for (int k = 0; k <= 40; ++k)
        if (std::hypot(i, j) * kRes <= kRadius)
          map.AddEvidence({i, j, k}, OccluderMap::QuantizeLogOdds(8.0), views, reliable.data());
  return map;
}

/// p = 1 on a 0.4 x 0.3 x 1.6 m block centred at (-1, 0): behind the pillar seen from +x.
openvdb::FloatGrid::Ptr Person() {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(kVoxel));
  auto acc = grid->getAccessor();
  for (int i = -30; i <= -20; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int k = 1; k <= 40; ++k) acc.setValue(openvdb::Coord(i, j, k), 1.0f);
  return grid;
}

/// Does the ray through pixel (x, y) meet the pillar (infinite-height cylinder cut at z in [0, 2])?
bool RayMeetsPillar(const Camera& cam, int x, int y, double margin) {
  const Ray r = cam.PixelRay(Eigen::Vector2d(x, y));
  const Eigen::Vector2d o = r.origin_in_world.head<2>(), d = r.direction_in_world.head<2>();
  const double a = d.squaredNorm(), b = 2 * o.dot(d), c = o.squaredNorm() - std::pow(kRadius + margin, 2);
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  const double z = r.origin_in_world.z() + t * r.direction_in_world.z();
  return t > 0 && z > -margin && z < 2.0 + margin;
}

TEST(ViewOcclusion, TheOccludedPartIsWhereThePillarStandsBetweenCameraAndPerson) {
  const std::vector<Camera> cams = {testing::LookAtCamera("behind", {5, 0, 1.5}, {0, 0, 0.9}, 160, 120, 150),
                                    testing::LookAtCamera("side", {-1, 5, 1.5}, {-1, 0, 0.9}, 160, 120, 150)};
  const OccluderMap map = Pillar(4);  // R needs >= 4 observing views; the map's rig has 4
  const std::vector<Camera> rig = {cams[0], cams[1], testing::LookAtCamera("c2", {0, -5, 1.5}, {0, 0, 0.9}, 160, 120, 150),
                                   testing::LookAtCamera("c3", {-5, 0.5, 1.5}, {0, 0, 0.9}, 160, 120, 150)};
  ASSERT_EQ(FrontOccluderBuffer::Build(map, rig).size(), 4u);
  const auto front = FrontOccluderBuffer::Build(map, cams);
  const auto person = Person();
  const auto occluded = OccludedReprojection(*person, 0.5f, cams, front);
  const auto reprojected = ReprojectOccupancy(*person, 0.5f, cams);
  ASSERT_EQ(occluded.size(), 2u);

  const int hidden = cv::countNonZero(occluded[0]), shown = cv::countNonZero(reprojected[0]);
  ASSERT_GT(shown, 300);
  EXPECT_GT(hidden, shown / 2) << "the block is mostly behind the pillar in this view";
  EXPECT_EQ(cv::countNonZero(occluded[0] & ~reprojected[0]), 0) << "occluded is part of the reprojection";
  // Per pixel against the analytic pillar: an occluded pixel's ray meets the pillar (within one
  // map voxel: the map's voxels square its outline); a pixel of the reprojection whose ray misses
  // the pillar by more than a map voxel is not occluded.
  int wrong_hidden = 0, wrong_visible = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      if (!reprojected[0].at<uint8_t>(y, x)) continue;
      const bool occ = occluded[0].at<uint8_t>(y, x) != 0;
      if (occ && !RayMeetsPillar(cams[0], x, y, 1.5 * kRes)) ++wrong_hidden;
      if (!occ && RayMeetsPillar(cams[0], x, y, -1.5 * kRes)) ++wrong_visible;
    }
  EXPECT_EQ(wrong_hidden, 0);
  EXPECT_LE(wrong_visible, shown / 50) << "pixels in the pillar's core are occluded";
  EXPECT_EQ(cv::countNonZero(occluded[1]), 0) << "the side camera sees the block in full";

  // The reference a real camera gives: the block minus what the pillar hides. The plain IoU
  // scores the hidden part as a miss; the visible-part IoU does not.
  cv::Mat reference = reprojected[0].clone();
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if (RayMeetsPillar(cams[0], x, y, 0)) reference.at<uint8_t>(y, x) = 0;
  EXPECT_LT(MaskIoU(reprojected[0], reference), 0.5);
  EXPECT_GT(MaskIoUOutside(reprojected[0], reference, occluded[0]), 0.9);
  EXPECT_DOUBLE_EQ(MaskIoUOutside(reprojected[1], reprojected[1], occluded[1]), 1.0);
}

TEST(ViewOcclusion, IoUOutsideAnExclusionCountsOnlyTheKeptPixels) {
  cv::Mat a(10, 10, CV_8UC1, cv::Scalar(0)), b = a.clone(), ex = a.clone();
  a(cv::Rect(0, 0, 6, 10)).setTo(255);  // 60 px
  b(cv::Rect(0, 0, 4, 10)).setTo(255);  // 40 px
  EXPECT_DOUBLE_EQ(MaskIoU(a, b), 40.0 / 60.0);
  ex(cv::Rect(4, 0, 2, 10)).setTo(255);  // the 20 px where they differ
  EXPECT_DOUBLE_EQ(MaskIoUOutside(a, b, ex), 1.0);
  EXPECT_DOUBLE_EQ(MaskIoUOutside(a, b, cv::Mat()), 40.0 / 60.0);
  ex.setTo(255);
  EXPECT_DOUBLE_EQ(MaskIoUOutside(a, b, ex), 1.0) << "nothing left to compare: both empty";
}

TEST(ViewOcclusion, TheHatchIsDrawnOnlyInsideTheOccludedPartAndItsOutline) {
  cv::Mat image(40, 40, CV_8UC3, cv::Scalar(10, 10, 10)), occ(40, 40, CV_8UC1, cv::Scalar(0));
  occ(cv::Rect(10, 10, 20, 20)).setTo(255);
  const cv::Mat out = DrawOccludedPart(image, occ);
  cv::Mat changed;
  cv::cvtColor(out != image, changed, cv::COLOR_BGR2GRAY);
  cv::Mat grown;
  cv::dilate(occ, grown, cv::Mat(), cv::Point(-1, -1), 2);  // the anti-aliased outline
  EXPECT_GT(cv::countNonZero(changed & occ), 20);
  EXPECT_EQ(cv::countNonZero(changed & ~grown), 0);
  EXPECT_EQ(cv::countNonZero(cv::Mat(DrawOccludedPart(image, cv::Mat()) != image).reshape(1)), 0);
}

}  // namespace
}  // namespace obscura
