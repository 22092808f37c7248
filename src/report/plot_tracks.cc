// SPDX-License-Identifier: Apache-2.0
/// @file plot_tracks.cc
/// @brief Top view of the ground-plane tracks (see plot_tracks.h).
#include "obscura/report/plot_tracks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "obscura/core/options_error.h"

namespace obscura {
namespace {

bool Present(const multiobject::TrackRecord& t) { return t.state == "new" || t.state == "tracked"; }

void DashedRect(cv::Mat& image, const cv::Point& a, const cv::Point& b, const cv::Scalar& color) {
  const cv::Point corners[4] = {a, {b.x, a.y}, b, {a.x, b.y}};
  for (int e = 0; e < 4; ++e) {
    const cv::Point p = corners[e], q = corners[(e + 1) % 4];
    const double len = std::hypot(q.x - p.x, q.y - p.y);
    for (double s = 0; s < len; s += 12) {
      const double s1 = std::min(len, s + 6);
      cv::line(image, p + (q - p) * (s / len), p + (q - p) * (s1 / len), color, 1);
    }
  }
}

}  // namespace

bool TrackPlotOptions::Check(std::string* error) const {
  if (max_area_side_px < 64) {
    *error = "max_area_side_px must be >= 64, got " + std::to_string(max_area_side_px);
    return false;
  }
  return true;
}

PlotImage RenderTrackPlot(const std::vector<multiobject::TrackRecord>& tracks, const VolumeSpec& volume,
                          const TrackPlotOptions& options) {
  CheckOptions(options, "track plot");
  std::map<int, std::vector<const multiobject::TrackRecord*>> by_label;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& t : tracks) {
    if (!Present(t) || !std::isfinite(t.x_m) || !std::isfinite(t.y_m)) continue;
    by_label[t.label].push_back(&t);
    x_lo = std::min(x_lo, t.x_m), x_hi = std::max(x_hi, t.x_m);
    y_lo = std::min(y_lo, t.y_m), y_hi = std::max(y_hi, t.y_m);
  }
  if (by_label.empty()) return {};
  const bool has_volume = volume.VolumeM3() > 0;
  if (has_volume) {
    x_lo = volume.min_m.x(), x_hi = volume.max_m.x(), y_lo = volume.min_m.y(), y_hi = volume.max_m.y();
  } else {
    x_lo -= 0.5, x_hi += 0.5, y_lo -= 0.5, y_hi += 0.5;
  }
  // A 3% border so that tracks on the volume's edge stay inside the plot area.
  const double pad = 0.03 * std::max(x_hi - x_lo, y_hi - y_lo);
  const double u_min = x_lo - pad, u_max = x_hi + pad, v_min = y_lo - pad, v_max = y_hi + pad;
  const double px_per_m = options.max_area_side_px / std::max(u_max - u_min, v_max - v_min);
  PlotLayout layout;
  layout.equal_aspect = true;
  layout.margin_right = 110;
  const int area_w = static_cast<int>(std::lround((u_max - u_min) * px_per_m));
  const int area_h = static_cast<int>(std::lround((v_max - v_min) * px_per_m));
  layout.canvas = cv::Size(std::max(16, area_w) + layout.margin_left + layout.margin_right,
                           std::max(std::max(16, area_h), 26 * static_cast<int>(by_label.size()) + 20) +
                               layout.margin_top + layout.margin_bottom);
  PlotImage plot = NewPlot(layout, u_min, u_max, v_min, v_max);
  DrawAxes(plot.image, plot.axes, "x (m)", "y (m)", "Ground-plane tracks (top view)", true);
  if (has_volume)
    DashedRect(plot.image, plot.axes.Pixel(x_lo, y_hi), plot.axes.Pixel(x_hi, y_lo), plot_colors::kAxis);
  constexpr int kShift = 4;
  auto fixed = [&](const multiobject::TrackRecord* t) {
    const cv::Point2d q = plot.axes.ToPixel(t->x_m, t->y_m);
    return cv::Point(static_cast<int>(std::lround(q.x * (1 << kShift))),
                     static_cast<int>(std::lround(q.y * (1 << kShift))));
  };
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (auto& [label, rows] : by_label) {
    std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->frame < b->frame; });
    const cv::Scalar color = LabelColor(label);
    // Rows of consecutive frames are joined; a gap (lost rows, or none) breaks the line.
    for (size_t i = 1; i < rows.size(); ++i)
      if (rows[i]->frame == rows[i - 1]->frame + 1)
        cv::line(plot.image, fixed(rows[i - 1]), fixed(rows[i]), color, 2, cv::LINE_AA, kShift);
    for (size_t i = 0; i < rows.size(); ++i)  // isolated points stay visible
      if ((i == 0 || rows[i]->frame != rows[i - 1]->frame + 1) &&
          (i + 1 == rows.size() || rows[i + 1]->frame != rows[i]->frame + 1))
        cv::circle(plot.image, fixed(rows[i]), 2 << kShift, color, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(plot.image, fixed(rows.front()), 6 << kShift, color, 2, cv::LINE_AA, kShift);
    cv::circle(plot.image, fixed(rows.back()), 4 << kShift, color, cv::FILLED, cv::LINE_AA, kShift);
    const cv::Point end = plot.axes.Pixel(rows.back()->x_m, rows.back()->y_m);
    DrawText(plot.image, LabelName(label), end + cv::Point(7, -7), 0.5, color);
    legend.emplace_back(LabelName(label) + "  frames " + std::to_string(rows.front()->frame) + "-" +
                            std::to_string(rows.back()->frame),
                        color);
  }
  // Legend: name and frame span per label (right margin; widened if the text needs it).
  int text_w = 0;
  for (const auto& e : legend) {
    int baseline = 0;
    text_w = std::max(text_w, cv::getTextSize(e.first, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width);
  }
  const int legend_x = plot.axes.area.x + plot.axes.area.width + 12;
  const int needed = legend_x + text_w + 50 - plot.image.cols;
  if (needed > 0) cv::copyMakeBorder(plot.image, plot.image, 0, 0, 0, needed, cv::BORDER_CONSTANT, plot_colors::kBackground);
  DrawLegend(plot.image, {legend_x, plot.axes.area.y}, legend, true);
  return plot;
}

}  // namespace obscura
