// SPDX-License-Identifier: Apache-2.0
/// @file report_occluder_volume_test.cc
/// @brief The occluder-volume-over-time plot: each curve is drawn at the height of its samples,
///        rises where the series rises, and nothing is drawn without samples.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "obscura/report/plot_occluder_volume.h"

namespace obscura {
namespace {

const cv::Scalar kRaw(40, 39, 214), kReliable(180, 119, 31);  // as plot_occluder_volume.cc draws them

bool Near(const cv::Vec3b& a, const cv::Scalar& b, int tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

/// The topmost row of column `col` inside the plot area that has colour `c`, if any.
std::optional<int> RowOfColour(const PlotImage& p, int col, const cv::Scalar& c) {
  const cv::Rect& a = p.axes.area;
  for (int r = a.y; r < a.y + a.height; ++r)
    if (Near(p.image.at<cv::Vec3b>(r, col), c, 30)) return r;
  return std::nullopt;
}

std::vector<OccluderVolumeSample> Series() {
  // Raw volume rises linearly 0 -> 0.9 m^3 over frames 0..9; reliable stays 0.1 until frame 5,
  // then jumps to 0.6.
  std::vector<OccluderVolumeSample> s;
  for (int f = 0; f < 10; ++f) s.push_back({f * 10, 0.1 * f, f < 5 ? 0.1 : 0.6});
  return s;
}

TEST(OccluderVolumePlot, CurvesFollowTheSeries) {
  const PlotImage plot = RenderOccluderVolumePlot(Series());
  ASSERT_FALSE(plot.empty());
  for (int f : {1, 3, 6, 8}) {
    const int col = plot.axes.Pixel(f * 10 + 2, 0).x;  // between samples f and f + 1: on the line
    const std::optional<int> raw = RowOfColour(plot, col, kRaw);
    ASSERT_TRUE(raw.has_value()) << "frame " << f * 10;
    EXPECT_NEAR(*raw, plot.axes.ToPixel(f * 10 + 2, 0.1 * f + 0.02).y, 3.0);
  }
  // Rises: the raw curve at frame 80 is higher (a smaller row) than at frame 20.
  EXPECT_LT(*RowOfColour(plot, plot.axes.Pixel(80, 0).x, kRaw), *RowOfColour(plot, plot.axes.Pixel(20, 0).x, kRaw) - 50);
  // The reliable curve is flat at 0.1 before frame 40 and at 0.6 after frame 50.
  EXPECT_NEAR(*RowOfColour(plot, plot.axes.Pixel(15, 0).x, kReliable), plot.axes.ToPixel(15, 0.1).y, 3.0);
  EXPECT_NEAR(*RowOfColour(plot, plot.axes.Pixel(75, 0).x, kReliable), plot.axes.ToPixel(75, 0.6).y, 3.0);
  // The y axis spans the largest value.
  EXPECT_GE(plot.axes.y_max, 0.9);
  EXPECT_LE(plot.axes.y_max, 1.0);
}

TEST(OccluderVolumePlot, SingleSampleIsVisible) {
  const PlotImage plot = RenderOccluderVolumePlot({{12, 0.5, 0.25}});
  ASSERT_FALSE(plot.empty());
  const cv::Point p = plot.axes.Pixel(12, 0.25);
  EXPECT_TRUE(Near(plot.image.at<cv::Vec3b>(p), kReliable, 30));
}

TEST(OccluderVolumePlot, NoSamplesNoPlot) { EXPECT_TRUE(RenderOccluderVolumePlot({}).empty()); }

}  // namespace
}  // namespace obscura
