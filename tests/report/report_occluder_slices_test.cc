// SPDX-License-Identifier: Apache-2.0
/// @file report_occluder_slices_test.cc
/// @brief The occluder p(O) top and side views on an analytic map: a reliable box occluder in
///        reliable free space, an unreliable blob and unknown space; pixels are checked where
///        each must appear.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "obscura/core/options_error.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/report/plot_occluder_slices.h"

namespace obscura {
namespace {

constexpr double kRes = 0.1;
constexpr int kViews = 4;

// Volume [-1, 1] x [-1, 1] x [0, 1] at 10 cm: i, j in [-10, 10], k in [0, 10].
VolumeSpec Volume() {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-1, -1, 0);
  v.max_m = Eigen::Vector3d(1, 1, 1);
  v.voxel_size_m = 0.02;
  return v;
}

bool InBox(const Eigen::Vector3i& ijk) {  // the occluder: x 0.2..0.4, y -0.3..-0.1, z 0..0.5
  return ijk.x() >= 2 && ijk.x() <= 4 && ijk.y() >= -3 && ijk.y() <= -1 && ijk.z() >= 0 && ijk.z() <= 5;
}
bool InBlob(const Eigen::Vector3i& ijk) {  // unreliable evidence: x -0.8..-0.6, y 0.5..0.7, z 0..0.2
  return ijk.x() >= -8 && ijk.x() <= -6 && ijk.y() >= 5 && ijk.y() <= 7 && ijk.z() >= 0 && ijk.z() <= 2;
}

/// Box: strong positive evidence, reliable. Band j in [-3, 3], k in [0, 2] outside the box:
/// negative evidence, reliable (free space). Blob: positive evidence, R = 0. Elsewhere nothing.
OccluderMap AnalyticMap() {
  OccluderMapOptions options;
  options.resolution_m = kRes;
  OccluderMap map(options, kViews);
  map.BeginFrame(0);
  const std::vector<uint8_t> reliable(kViews, 255), unreliable(kViews, 0);
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j)
      for (int k = 0; k <= 10; ++k) {
        const Eigen::Vector3i ijk(i, j, k);
        if (InBox(ijk)) map.AddEvidence(ijk, OccluderMap::QuantizeLogOdds(8.0), kViews, reliable.data());
        else if (InBlob(ijk)) map.AddEvidence(ijk, OccluderMap::QuantizeLogOdds(8.0), kViews, unreliable.data());
        else if (std::abs(j) <= 3 && k <= 2)
          map.AddEvidence(ijk, OccluderMap::QuantizeLogOdds(-8.0), kViews, reliable.data());
      }
  return map;
}

cv::Vec3b Grey(const cv::Scalar& s) { return cv::Vec3b(s[0], s[1], s[2]); }
cv::Vec3b At(const PlotImage& p, double x, double y) { return p.image.at<cv::Vec3b>(p.axes.Pixel(x, y)); }

TEST(OccluderSlicePlot, TopViewColoursTheBoxAndMasksUnreliableVoxels) {
  const OccluderMap map = AnalyticMap();
  const PlotImage top = RenderOccluderSlice(map, Volume(), OccluderSliceView::kTop, {});
  ASSERT_FALSE(top.empty());
  const double p_box = map.Probability({3, -2, 0});
  ASSERT_GT(p_box, 0.99);
  EXPECT_EQ(At(top, 0.3, -0.2), ColormapColor(cv::COLORMAP_JET, p_box, 0, 1));
  EXPECT_EQ(At(top, 0.0, 0.2), ColormapColor(cv::COLORMAP_JET, map.Probability({0, 2, 0}), 0, 1));
  EXPECT_EQ(At(top, -0.7, 0.6), Grey(plot_colors::kUnreliable));
  EXPECT_EQ(At(top, 0.0, -0.8), Grey(plot_colors::kNoEvidence));

  // Every high-p (red side of jet: R > B) pixel of the plot area lies on the box's footprint.
  const cv::Rect a = top.axes.area;
  const cv::Point lo = top.axes.Pixel(0.15, -0.05), hi = top.axes.Pixel(0.45, -0.35);  // x right, y down
  int inside = 0;
  for (int r = a.y; r < a.y + a.height; ++r)
    for (int c = a.x; c < a.x + a.width; ++c) {
      const cv::Vec3b px = top.image.at<cv::Vec3b>(r, c);
      if (px[2] <= px[0] + 60) continue;
      EXPECT_TRUE(c >= lo.x - 1 && c <= hi.x + 1 && r >= lo.y - 1 && r <= hi.y + 1) << "red at " << c << "," << r;
      ++inside;
    }
  // The footprint is 3 x 3 voxels: all of it is red.
  EXPECT_GE(inside, (hi.x - lo.x - 1) * (hi.y - lo.y - 1));
}

TEST(OccluderSlicePlot, SideViewShowsTheBoxHeight) {
  const OccluderMap map = AnalyticMap();
  const PlotImage side = RenderOccluderSlice(map, Volume(), OccluderSliceView::kSide, {});
  ASSERT_FALSE(side.empty());
  EXPECT_GT(side.axes.area.width, 1.8 * side.axes.area.height);  // 2.1 m wide, 1.1 m high, one scale
  const cv::Vec3b red = ColormapColor(cv::COLORMAP_JET, map.Probability({3, -2, 2}), 0, 1);
  EXPECT_EQ(At(side, 0.3, 0.25), red);
  EXPECT_EQ(At(side, 0.3, 0.45), red);
  EXPECT_EQ(At(side, 0.3, 0.75), Grey(plot_colors::kNoEvidence));  // above the box: no evidence at all
  // The blob's columns (x -0.7) also hold reliable free voxels: the reliable value wins.
  EXPECT_EQ(At(side, -0.7, 0.1), ColormapColor(cv::COLORMAP_JET, map.Probability({-7, 0, 1}), 0, 1));
}

TEST(OccluderSlicePlot, HorizontalSliceAboveTheBoxIsAllUnknown) {
  const OccluderMap map = AnalyticMap();
  OccluderSliceOptions low, high;
  low.top_slice_height_m = 0.4;
  high.top_slice_height_m = 0.8;
  const PlotImage at_low = RenderOccluderSlice(map, Volume(), OccluderSliceView::kTop, low);
  const PlotImage at_high = RenderOccluderSlice(map, Volume(), OccluderSliceView::kTop, high);
  ASSERT_FALSE(at_low.empty());
  ASSERT_FALSE(at_high.empty());
  EXPECT_EQ(At(at_low, 0.3, -0.2), ColormapColor(cv::COLORMAP_JET, map.Probability({3, -2, 4}), 0, 1));
  // k = 4 has no free-space band (k <= 2): next to the box nothing is known.
  EXPECT_EQ(At(at_low, 0.0, 0.2), Grey(plot_colors::kNoEvidence));
  EXPECT_EQ(At(at_high, 0.3, -0.2), Grey(plot_colors::kNoEvidence));
}

TEST(OccluderSlicePlot, EmptyMapDrawsNothing) {
  OccluderMapOptions options;
  options.resolution_m = kRes;
  const OccluderMap map(options, kViews);
  EXPECT_TRUE(RenderOccluderSlice(map, Volume(), OccluderSliceView::kTop, {}).empty());
  EXPECT_TRUE(RenderOccluderSlice(map, Volume(), OccluderSliceView::kSide, {}).empty());
}

TEST(OccluderSlicePlot, LargeVolumeKeepsAThinOccluderVisible) {
  // 20 m at 10 cm = 201 cells on 64 pixels: the one-voxel occluder must still show.
  OccluderMapOptions options;
  options.resolution_m = kRes;
  OccluderMap map(options, kViews);
  map.BeginFrame(0);
  const std::vector<uint8_t> reliable(kViews, 255);
  map.AddEvidence({37, 11, 3}, OccluderMap::QuantizeLogOdds(8.0), kViews, reliable.data());
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-10, -10, 0);
  v.max_m = Eigen::Vector3d(10, 10, 2);
  OccluderSliceOptions small;
  small.max_area_side_px = 64;
  const PlotImage top = RenderOccluderSlice(map, v, OccluderSliceView::kTop, small);
  ASSERT_FALSE(top.empty());
  EXPECT_EQ(At(top, 3.7, 1.1), ColormapColor(cv::COLORMAP_JET, map.Probability({37, 11, 3}), 0, 1));
}

TEST(OccluderSlicePlot, InvalidOptionsThrow) {
  OccluderMapOptions options;
  const OccluderMap map(options, kViews);
  OccluderSliceOptions bad;
  bad.max_area_side_px = 10;
  EXPECT_THROW(RenderOccluderSlice(map, Volume(), OccluderSliceView::kTop, bad), OptionsError);
}

}  // namespace
}  // namespace obscura
