// SPDX-License-Identifier: Apache-2.0
/// @file plot_canvas.cc
/// @brief The report plots' shared drawing kit (see plot_canvas.h).
#include "obscura/report/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "obscura/core/atomic_file.h"
#include "obscura/core/options_error.h"

namespace obscura {
namespace {
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.45;
constexpr double kLabelScale = 0.5;
constexpr double kTitleScale = 0.6;

cv::Size TextSize(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline);
}
}  // namespace

cv::Point2d PlotAxes::ToPixel(double x, double y) const {
  const double u = area.x + (x - x_min) / (x_max - x_min) * area.width;
  const double v = area.y + area.height - (y - y_min) / (y_max - y_min) * area.height;
  return {u, v};
}

cv::Point PlotAxes::Pixel(double x, double y) const {
  const cv::Point2d p = ToPixel(x, y);
  // Pixel c covers [c, c + 1) in continuous coordinates.
  return {static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))};
}

double PlotAxes::XAt(int col) const { return x_min + (col + 0.5 - area.x) / area.width * (x_max - x_min); }
double PlotAxes::YAt(int row) const {
  return y_min + (area.y + area.height - (row + 0.5)) / area.height * (y_max - y_min);
}

bool PlotLayout::Check(std::string* error) const {
  if (margin_left < 0 || margin_right < 0 || margin_top < 0 || margin_bottom < 0) {
    *error = "plot margins must be >= 0";
    return false;
  }
  if (canvas.width - margin_left - margin_right < 16 || canvas.height - margin_top - margin_bottom < 16) {
    *error = "plot canvas " + std::to_string(canvas.width) + "x" + std::to_string(canvas.height) +
             " leaves a plot area under 16 pixels";
    return false;
  }
  return true;
}

PlotImage NewPlot(const PlotLayout& layout, double x_min, double x_max, double y_min, double y_max) {
  CheckOptions(layout, "plot layout");
  if (!(x_max > x_min)) x_min -= 0.5, x_max += 0.5;
  if (!(y_max > y_min)) y_min -= 0.5, y_max += 0.5;
  PlotImage plot;
  plot.image = cv::Mat(layout.canvas, CV_8UC3, plot_colors::kBackground);
  const int w = layout.canvas.width - layout.margin_left - layout.margin_right;
  const int h = layout.canvas.height - layout.margin_top - layout.margin_bottom;
  cv::Rect area(layout.margin_left, layout.margin_top, w, h);
  if (layout.equal_aspect) {
    const double scale = std::min(w / (x_max - x_min), h / (y_max - y_min));  // pixels per unit
    const int aw = std::max(1, static_cast<int>(std::lround(scale * (x_max - x_min))));
    const int ah = std::max(1, static_cast<int>(std::lround(scale * (y_max - y_min))));
    area = cv::Rect(layout.margin_left + (w - aw) / 2, layout.margin_top + (h - ah) / 2, aw, ah);
  }
  plot.axes.area = area;
  plot.axes.x_min = x_min;
  plot.axes.x_max = x_max;
  plot.axes.y_min = y_min;
  plot.axes.y_max = y_max;
  return plot;
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  std::vector<double> ticks;
  if (!(hi > lo) || target_count < 1) return ticks;
  const double raw = (hi - lo) / target_count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double eps = 1e-9 * step;
  for (double t = std::ceil((lo - eps) / step) * step; t <= hi + eps; t += step)
    ticks.push_back(std::abs(t) < eps ? 0.0 : t);
  return ticks;
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

void DrawText(cv::Mat& image, const std::string& text, const cv::Point& origin, double scale,
              const cv::Scalar& color) {
  cv::putText(image, text, origin, kFont, scale, color, 1, cv::LINE_AA);
}

void DrawAxes(cv::Mat& image, const PlotAxes& axes, const std::string& x_label, const std::string& y_label,
              const std::string& title, bool grid) {
  const cv::Rect& a = axes.area;
  const int x_target = std::max(2, a.width / 90), y_target = std::max(2, a.height / 60);
  const std::vector<double> xt = NiceTicks(axes.x_min, axes.x_max, x_target);
  const std::vector<double> yt = NiceTicks(axes.y_min, axes.y_max, y_target);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) {
    const int u = static_cast<int>(std::lround(axes.ToPixel(t, axes.y_min).x));
    if (grid) cv::line(image, {u, a.y}, {u, a.y + a.height - 1}, plot_colors::kGrid, 1);
    cv::line(image, {u, a.y + a.height}, {u, a.y + a.height + 5}, plot_colors::kAxis, 1);
    const std::string s = FormatTick(t, xs);
    DrawText(image, s, {u - TextSize(s, kTickScale).width / 2, a.y + a.height + 20}, kTickScale);
  }
  for (double t : yt) {
    const int v = static_cast<int>(std::lround(axes.ToPixel(axes.x_min, t).y));
    if (grid) cv::line(image, {a.x, v}, {a.x + a.width - 1, v}, plot_colors::kGrid, 1);
    cv::line(image, {a.x - 5, v}, {a.x - 1, v}, plot_colors::kAxis, 1);
    const std::string s = FormatTick(t, ys);
    const cv::Size ts = TextSize(s, kTickScale);
    DrawText(image, s, {a.x - 8 - ts.width, v + ts.height / 2}, kTickScale);
  }
  cv::rectangle(image, cv::Rect(a.x - 1, a.y - 1, a.width + 2, a.height + 2), plot_colors::kAxis, 1);
  if (!x_label.empty()) {
    const cv::Size ts = TextSize(x_label, kLabelScale);
    DrawText(image, x_label, {a.x + (a.width - ts.width) / 2, a.y + a.height + 42}, kLabelScale);
  }
  if (!y_label.empty()) {
    // Rotated text: draw horizontally on a strip, rotate it 90 degrees counter-clockwise.
    const cv::Size ts = TextSize(y_label, kLabelScale);
    cv::Mat strip(ts.height + 8, ts.width + 4, CV_8UC3, plot_colors::kBackground);
    DrawText(strip, y_label, {2, ts.height + 2}, kLabelScale);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x0 = std::max(0, a.x - 62);
    const int y0 = std::max(0, a.y + (a.height - rotated.rows) / 2);
    if (x0 + rotated.cols <= image.cols && y0 + rotated.rows <= image.rows)
      rotated.copyTo(image(cv::Rect(x0, y0, rotated.cols, rotated.rows)));
  }
  if (!title.empty()) DrawText(image, title, {a.x, std::max(16, a.y - 14)}, kTitleScale);
}

cv::Vec3b ColormapColor(int colormap, double v, double lo, double hi) {
  // cv::applyColorMap builds its table on every call: keep one 256-entry table per colour map.
  static std::mutex mutex;
  static std::map<int, cv::Mat> luts;
  const cv::Mat* lut = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex);
    cv::Mat& entry = luts[colormap];
    if (entry.empty()) {
      cv::Mat ramp(256, 1, CV_8UC1);
      for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(i) = static_cast<uint8_t>(i);
      cv::applyColorMap(ramp, entry, colormap);
    }
    lut = &entry;  // std::map nodes are stable
  }
  const double t = hi > lo ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  return lut->at<cv::Vec3b>(static_cast<int>(std::lround(255 * t)));
}

void DrawColorBar(cv::Mat& image, const cv::Rect& bar, int colormap, double lo, double hi,
                  const std::string& label) {
  cv::Mat ramp(bar.height, 1, CV_8UC1);
  for (int r = 0; r < bar.height; ++r)
    ramp.at<uint8_t>(r) = static_cast<uint8_t>(std::lround(255.0 * (bar.height - 1 - r) / std::max(1, bar.height - 1)));
  cv::Mat colored, wide;
  cv::applyColorMap(ramp, colored, colormap);
  cv::resize(colored, wide, bar.size(), 0, 0, cv::INTER_NEAREST);
  wide.copyTo(image(bar));
  cv::rectangle(image, cv::Rect(bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2), plot_colors::kAxis, 1);
  const std::vector<double> ticks = NiceTicks(lo, hi, std::max(2, bar.height / 50));
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const int v = bar.y + static_cast<int>(std::lround((hi - t) / (hi - lo) * (bar.height - 1)));
    cv::line(image, {bar.x + bar.width, v}, {bar.x + bar.width + 4, v}, plot_colors::kAxis, 1);
    DrawText(image, FormatTick(t, step), {bar.x + bar.width + 7, v + 5}, kTickScale);
  }
  if (!label.empty()) DrawText(image, label, {bar.x - 4, std::max(12, bar.y - 10)}, kLabelScale);
}

void DrawLegend(cv::Mat& image, const cv::Point& top_left,
                const std::vector<std::pair<std::string, cv::Scalar>>& entries, bool lines) {
  if (entries.empty()) return;
  constexpr int kRow = 20, kSwatch = 22, kPad = 6;
  int text_w = 0;
  for (const auto& e : entries) text_w = std::max(text_w, TextSize(e.first, kTickScale).width);
  const cv::Rect box(top_left.x, top_left.y, kPad * 3 + kSwatch + text_w, kPad * 2 + kRow * static_cast<int>(entries.size()));
  cv::rectangle(image, box, plot_colors::kBackground, cv::FILLED);
  cv::rectangle(image, box, plot_colors::kAxis, 1);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y = box.y + kPad + kRow * static_cast<int>(i) + kRow / 2;
    const int x = box.x + kPad;
    if (lines) cv::line(image, {x, y}, {x + kSwatch, y}, entries[i].second, 2, cv::LINE_AA);
    else cv::rectangle(image, cv::Rect(x + kSwatch / 2 - 6, y - 6, 12, 12), entries[i].second, cv::FILLED);
    DrawText(image, entries[i].first, {x + kSwatch + kPad, y + 5}, kTickScale);
  }
}

cv::Scalar LabelColor(int label) {
  if (label < 0) return cv::Scalar(128, 128, 128);  // U
  // Tableau 10 without its grey (kept for U), plus navy; BGR.
  static const cv::Scalar kPalette[10] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                          {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188},
                                          {207, 190, 23},  {128, 0, 0}};
  return kPalette[(std::max(label, 1) - 1) % 10];
}

std::string LabelName(int label) { return label < 0 ? std::string("U") : "L" + std::to_string(label); }

void WritePlotPng(const std::filesystem::path& path, const cv::Mat& image) {
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    if (!cv::imwrite(tmp.string(), image)) throw std::runtime_error("cannot write " + tmp.string());
  });
}

}  // namespace obscura
