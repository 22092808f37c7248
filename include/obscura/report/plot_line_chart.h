// SPDX-License-Identifier: Apache-2.0
/// @file plot_line_chart.h
/// @brief The line chart that the report's time series use (occluder volume, per-label volume):
///        several named series over a shared x axis, a legend, metric axes.
///
/// Design. The y axis starts at 0 (volumes) and ends 5% above the largest value; the x axis spans
/// the union of the series' x. A NaN y breaks a series' line (a gap); a series of few points (or
/// an isolated point between gaps) also gets a dot per point, so a single sample stays visible.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/report/plot_canvas.h"

namespace obscura {

struct LineSeries {
  std::string name;
  cv::Scalar color_bgr;
  std::vector<cv::Point2d> points;  ///< (x, y) in ascending x; y = NaN breaks the line
  int thickness_px = 2;
};

struct LineChartText {
  std::string title, x_label, y_label;
};

/// 900 x 420 canvas with a 170-pixel right margin that holds the legend.
PlotLayout DefaultLineChartLayout();

/// Renders the chart (legend to the right of the plot area). Returns an empty PlotImage when no
/// series has a finite point.
PlotImage RenderLineChart(const std::vector<LineSeries>& series, const LineChartText& text,
                          const PlotLayout& layout = DefaultLineChartLayout());

}  // namespace obscura
