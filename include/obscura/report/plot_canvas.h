// SPDX-License-Identifier: Apache-2.0
/// @file plot_canvas.h
/// @brief The drawing kit that every report plot (plot_*.h) shares: a data-to-pixel mapping with
///        metric axes, "nice" ticks, a colour bar, a legend, the per-label palette and atomic PNG
///        output.
///
/// Design. A plot is an 8UC3 BGR image on a white background with one rectangular plot area;
/// `PlotAxes` maps data coordinates (x right, y up) to pixels and back, so tests can check the
/// pixel where a known datum must appear. Spatial plots (slices, tracks) use one scale for both
/// axes (`equal_aspect`), so a metre is as long horizontally as vertically. Text is drawn with
/// cv::putText (Hershey simplex), sized to stay readable at the default plot sizes.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace obscura {

/// Data -> pixel mapping of one plot area. Pixel (column, row) of data (x, y): x grows to the
/// right, y grows upwards (row decreases).
struct PlotAxes {
  cv::Rect area;  ///< the plot area in image pixels
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;

  /// Continuous pixel position of data (x, y) (the area's left edge is x_min, bottom edge y_min).
  cv::Point2d ToPixel(double x, double y) const;
  /// Integer pixel (column, row) of data (x, y), clamped to nothing: may lie outside `area`.
  cv::Point Pixel(double x, double y) const;
  /// Data x at the centre of image column `col`, data y at the centre of image row `row`.
  double XAt(int col) const;
  double YAt(int row) const;
};

/// The result of a render function: the image and its axes (empty image = nothing to draw).
struct PlotImage {
  cv::Mat image;  ///< 8UC3 BGR
  PlotAxes axes;
  bool empty() const { return image.empty(); }
};

/// Layout of a plot: canvas size and margins around the plot area, pixels.
struct PlotLayout {
  cv::Size canvas = cv::Size(800, 480);
  int margin_left = 70, margin_right = 30, margin_top = 40, margin_bottom = 55;
  /// One scale (pixels per data unit) for both axes; the area shrinks along one axis to fit.
  bool equal_aspect = false;
  bool Check(std::string* error) const;
};

/// Colours of the kit (BGR).
namespace plot_colors {
inline const cv::Scalar kBackground(255, 255, 255);
inline const cv::Scalar kAxis(40, 40, 40);
inline const cv::Scalar kGrid(225, 225, 225);
inline const cv::Scalar kText(20, 20, 20);
/// Occluder slices: voxels with evidence but R <= reliability_min, and voxels with no evidence.
inline const cv::Scalar kUnreliable(150, 150, 150);
inline const cv::Scalar kNoEvidence(215, 215, 215);
}  // namespace plot_colors

/// A blank canvas and the axes of its plot area for the data ranges (ranges of zero length are
/// widened by ±0.5). With layout.equal_aspect the area is centred in the space the margins leave.
PlotImage NewPlot(const PlotLayout& layout, double x_min, double x_max, double y_min, double y_max);

/// Ticks at 1, 2 or 5 x 10^n steps inside [lo, hi], about `target_count` of them.
std::vector<double> NiceTicks(double lo, double hi, int target_count);
/// A tick label with as many decimals as the tick step needs.
std::string FormatTick(double value, double step);

/// Draws the frame of the plot area, tick marks, tick labels, light grid lines (under nothing:
/// call before or after the data; grid lines only where `grid`), axis labels and a title.
void DrawAxes(cv::Mat& image, const PlotAxes& axes, const std::string& x_label, const std::string& y_label,
              const std::string& title, bool grid);

/// A vertical colour bar of `colormap` (cv::ColormapTypes) for values lo (bottom) .. hi (top) in
/// `bar` (pixels), with ticks and a label above it.
void DrawColorBar(cv::Mat& image, const cv::Rect& bar, int colormap, double lo, double hi,
                  const std::string& label);

/// Colour of value v in [lo, hi] under `colormap` (as cv::applyColorMap draws it).
cv::Vec3b ColormapColor(int colormap, double v, double lo, double hi);

/// A legend box: one swatch (a short line if `lines`, else a filled square) and text per entry,
/// top-left corner at `top_left`.
void DrawLegend(cv::Mat& image, const cv::Point& top_left,
                const std::vector<std::pair<std::string, cv::Scalar>>& entries, bool lines);

/// Text with the kit's font: scale 0.45 (tick labels) to 0.6 (titles).
void DrawText(cv::Mat& image, const std::string& text, const cv::Point& origin, double scale,
              const cv::Scalar& color = plot_colors::kText);

/// The colour of object label k >= 1 (a 10-colour qualitative palette, cycled), and grey for the
/// unidentified label U (k = -1). Every report plot uses it, so a label has one colour throughout.
cv::Scalar LabelColor(int label);
/// "L3", or "U" for -1.
std::string LabelName(int label);

/// Writes `image` as PNG at `path` atomically. Throws std::runtime_error if OpenCV cannot.
void WritePlotPng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace obscura
