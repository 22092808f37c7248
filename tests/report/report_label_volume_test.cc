// SPDX-License-Identifier: Apache-2.0
/// @file report_label_volume_test.cc
/// @brief The per-label volume plot (Fig. 14): one curve per label in its report colour, at the
///        label's volume, only over the frames the label exists; U in grey when given.
#include <gtest/gtest.h>

#include <vector>

#include "obscura/report/plot_label_volume.h"

namespace obscura {
namespace {

bool Near(const cv::Vec3b& a, const cv::Scalar& b, int tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

/// True if a pixel of colour c lies within `rows` rows of (col, row).
bool ColourNear(const PlotImage& p, int col, int row, const cv::Scalar& c, int rows = 3) {
  for (int r = row - rows; r <= row + rows; ++r)
    if (r >= 0 && r < p.image.rows && Near(p.image.at<cv::Vec3b>(r, col), c, 30)) return true;
  return false;
}

bool ColourInColumn(const PlotImage& p, int col, const cv::Scalar& c) {
  const cv::Rect& a = p.axes.area;
  for (int r = a.y; r < a.y + a.height; ++r)
    if (Near(p.image.at<cv::Vec3b>(r, col), c, 30)) return true;
  return false;
}

std::vector<multiobject::TrackRecord> Tracks() {
  std::vector<multiobject::TrackRecord> t;
  for (int f = 0; f < 20; ++f) {
    t.push_back({f, 1, 0, 0, 0, 0.10, f == 0 ? "new" : "tracked"});
    if (f >= 10) t.push_back({f, 2, 1, 0, 0, 0.05, f == 10 ? "new" : "tracked"});
  }
  return t;
}

TEST(LabelVolumePlot, EachLabelAtItsVolumeOverItsFrames) {
  std::vector<VolumeSample> unknown;
  for (int f = 0; f < 20; ++f) unknown.push_back({f, f < 8 ? 0.0 : (f < 10 ? 0.08 : 0.0)});
  const PlotImage plot = RenderLabelVolumePlot(Tracks(), unknown);
  ASSERT_FALSE(plot.empty());
  auto px = [&](double f, double v) { return plot.axes.Pixel(f, v); };
  EXPECT_TRUE(ColourNear(plot, px(4.5, 0.10).x, px(4.5, 0.10).y, LabelColor(1)));
  EXPECT_TRUE(ColourNear(plot, px(15.5, 0.10).x, px(15.5, 0.10).y, LabelColor(1)));
  EXPECT_TRUE(ColourNear(plot, px(15.5, 0.05).x, px(15.5, 0.05).y, LabelColor(2)));
  // Label 2 does not exist before frame 10: not in those columns.
  for (double f : {1.0, 4.0, 8.0}) EXPECT_FALSE(ColourInColumn(plot, px(f, 0).x, LabelColor(2))) << f;
  // U rises to 0.08 at frames 8-9 (a person entering), grey.
  EXPECT_TRUE(ColourNear(plot, px(8.5, 0.08).x, px(8.5, 0.08).y, LabelColor(-1)));
  EXPECT_FALSE(ColourNear(plot, px(4.5, 0.08).x, px(4.5, 0.08).y, LabelColor(-1), 1));
}

TEST(LabelVolumePlot, ALabelThatLeavesFallsToZero) {
  std::vector<multiobject::TrackRecord> t;
  for (int f = 0; f < 20; ++f) t.push_back({f, 3, 0, 0, 0, f < 10 ? 0.1 : 0.0, f < 10 ? "tracked" : "lost"});
  const PlotImage plot = RenderLabelVolumePlot(t, {});
  ASSERT_FALSE(plot.empty());
  const cv::Point late = plot.axes.Pixel(15.5, 0.0), early = plot.axes.Pixel(4.5, 0.1);
  EXPECT_TRUE(ColourNear(plot, late.x, late.y, LabelColor(3)));
  EXPECT_TRUE(ColourNear(plot, early.x, early.y, LabelColor(3)));
  EXPECT_FALSE(ColourNear(plot, late.x, plot.axes.Pixel(15.5, 0.1).y, LabelColor(3), 1));
}

TEST(LabelVolumePlot, NoTracksNoPlot) { EXPECT_TRUE(RenderLabelVolumePlot({}, {}).empty()); }

TEST(LabelVolumePlot, LabelsHaveDistinctColoursAndUIsGrey) {
  for (int a = 1; a <= 10; ++a)
    for (int b = a + 1; b <= 10; ++b) EXPECT_NE(LabelColor(a), LabelColor(b)) << a << " " << b;
  const cv::Scalar u = LabelColor(-1);
  EXPECT_TRUE(u[0] == u[1] && u[1] == u[2]);
  for (int a = 1; a <= 10; ++a) EXPECT_NE(LabelColor(a), u);
}

}  // namespace
}  // namespace obscura
