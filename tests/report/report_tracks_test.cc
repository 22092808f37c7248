// SPDX-License-Identifier: Apache-2.0
/// @file report_tracks_test.cc
/// @brief The top-view track plot: a label walking along x is drawn in its colour at the expected
///        columns and row, lost rows are not drawn, and no present row means no plot.
#include <gtest/gtest.h>

#include <vector>

#include "obscura/report/plot_tracks.h"

namespace obscura {
namespace {

bool Near(const cv::Vec3b& a, const cv::Scalar& b, int tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

bool ColourWithin(const PlotImage& p, const cv::Point& at, int radius, const cv::Scalar& c) {
  for (int r = at.y - radius; r <= at.y + radius; ++r)
    for (int col = at.x - radius; col <= at.x + radius; ++col)
      if (r >= 0 && col >= 0 && r < p.image.rows && col < p.image.cols && Near(p.image.at<cv::Vec3b>(r, col), c, 30))
        return true;
  return false;
}

VolumeSpec Volume() {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-3, -3, 0);
  v.max_m = Eigen::Vector3d(3, 3, 2);
  return v;
}

/// Label 1 walks from x = -2 to x = 2 along y = 1 over frames 0..20, then is lost (its lost rows
/// carry a position far from the track, which must not be drawn). Label 2 stands at (-1, -2).
std::vector<multiobject::TrackRecord> Tracks() {
  std::vector<multiobject::TrackRecord> t;
  for (int f = 0; f <= 20; ++f) {
    t.push_back({f, 1, -2.0 + 0.2 * f, 1.0, 0.9, 0.08, f == 0 ? "new" : "tracked"});
    t.push_back({f, 2, -1.0, -2.0, 0.9, 0.08, "tracked"});
  }
  for (int f = 21; f <= 25; ++f) t.push_back({f, 1, 2.0, -2.5, 0.9, 0.0, "lost"});
  return t;
}

TEST(TrackPlot, AWalkAlongXIsDrawnAtTheExpectedColumns) {
  const PlotImage plot = RenderTrackPlot(Tracks(), Volume());
  ASSERT_FALSE(plot.empty());
  const cv::Scalar c1 = LabelColor(1), c2 = LabelColor(2);
  for (double x : {-1.5, -0.5, 0.5, 1.5})
    EXPECT_TRUE(ColourWithin(plot, plot.axes.Pixel(x, 1.0), 2, c1)) << "x = " << x;
  // The track is horizontal: nothing of label 1 one metre above or below it.
  for (double x : {-1.5, 0.5}) {
    EXPECT_FALSE(ColourWithin(plot, plot.axes.Pixel(x, 2.0), 3, c1));
    EXPECT_FALSE(ColourWithin(plot, plot.axes.Pixel(x, 0.0), 3, c1));
  }
  // Nothing of label 1 left of its start (x < -2 minus the start ring) on its row.
  EXPECT_FALSE(ColourWithin(plot, plot.axes.Pixel(-2.6, 1.0), 3, c1));
  // The lost rows' position is not drawn.
  EXPECT_FALSE(ColourWithin(plot, plot.axes.Pixel(2.0, -2.5), 3, c1));
  // Label 2 stands still: a dot in its colour at (-1, -2).
  EXPECT_TRUE(ColourWithin(plot, plot.axes.Pixel(-1.0, -2.0), 2, c2));
  // One scale for both axes, and the volume's footprint inside the axes.
  const double sx = plot.axes.area.width / (plot.axes.x_max - plot.axes.x_min);
  const double sy = plot.axes.area.height / (plot.axes.y_max - plot.axes.y_min);
  EXPECT_NEAR(sx, sy, 0.01 * sx);
  EXPECT_LE(plot.axes.x_min, -3.0);
  EXPECT_GE(plot.axes.x_max, 3.0);
}

TEST(TrackPlot, OnlyLostRowsNoPlot) {
  std::vector<multiobject::TrackRecord> t = {{0, 1, 0, 0, 0, 0, "lost"}};
  EXPECT_TRUE(RenderTrackPlot(t, Volume()).empty());
  EXPECT_TRUE(RenderTrackPlot({}, Volume()).empty());
}

TEST(TrackPlot, ZeroVolumeUsesTheTracksBoundingBox) {
  const PlotImage plot = RenderTrackPlot(Tracks(), VolumeSpec{});
  ASSERT_FALSE(plot.empty());
  EXPECT_NEAR(plot.axes.x_min, -2.5, 0.2);
  EXPECT_NEAR(plot.axes.x_max, 2.5, 0.2);
  EXPECT_TRUE(ColourWithin(plot, plot.axes.Pixel(0.5, 1.0), 2, LabelColor(1)));
}

}  // namespace
}  // namespace obscura
