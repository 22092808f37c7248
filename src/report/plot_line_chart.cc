// SPDX-License-Identifier: Apache-2.0
/// @file plot_line_chart.cc
/// @brief Line chart of named series (see plot_line_chart.h).
#include "obscura/report/plot_line_chart.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace obscura {
namespace {
/// Series with at most this many points get a dot per point.
constexpr size_t kDotsUpTo = 40;
}  // namespace

PlotLayout DefaultLineChartLayout() {
  PlotLayout layout;
  layout.canvas = cv::Size(900, 420);
  layout.margin_right = 170;
  return layout;
}

PlotImage RenderLineChart(const std::vector<LineSeries>& series, const LineChartText& text,
                          const PlotLayout& layout) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_max = 0;
  bool any = false;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      any = true;
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
      y_max = std::max(y_max, p.y);
    }
  if (!any) return {};
  if (!(y_max > 0)) y_max = 1;
  PlotImage plot = NewPlot(layout, x_min, x_max, 0.0, 1.05 * y_max);
  DrawAxes(plot.image, plot.axes, text.x_label, text.y_label, text.title, true);
  cv::Mat area = plot.image(plot.axes.area);
  const cv::Point offset(-plot.axes.area.x, -plot.axes.area.y);
  constexpr int kShift = 4;
  auto to_fixed = [&](const cv::Point2d& p) {
    const cv::Point2d q = plot.axes.ToPixel(p.x, p.y);
    return cv::Point(static_cast<int>(std::lround((q.x + offset.x) * (1 << kShift))),
                     static_cast<int>(std::lround((q.y + offset.y) * (1 << kShift))));
  };
  for (const auto& s : series) {
    const bool dots = s.points.size() <= kDotsUpTo;
    for (size_t i = 0; i < s.points.size(); ++i) {
      const cv::Point2d& p = s.points[i];
      if (!std::isfinite(p.y)) continue;
      const bool prev_ok = i > 0 && std::isfinite(s.points[i - 1].y);
      const bool next_ok = i + 1 < s.points.size() && std::isfinite(s.points[i + 1].y);
      if (prev_ok) cv::line(area, to_fixed(s.points[i - 1]), to_fixed(p), s.color_bgr, s.thickness_px, cv::LINE_AA, kShift);
      if (dots || (!prev_ok && !next_ok))
        cv::circle(area, to_fixed(p), (s.thickness_px + 1) << kShift, s.color_bgr, cv::FILLED, cv::LINE_AA, kShift);
    }
  }
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (const auto& s : series) legend.emplace_back(s.name, s.color_bgr);
  DrawLegend(plot.image, {plot.axes.area.x + plot.axes.area.width + 12, plot.axes.area.y}, legend, true);
  return plot;
}

}  // namespace obscura
