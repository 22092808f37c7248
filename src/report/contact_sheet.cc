// SPDX-License-Identifier: Apache-2.0
/// @file contact_sheet.cc
/// @brief Overlay of reprojected silhouettes on camera images, tiled into one sheet.
#include "obscura/report/contact_sheet.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace obscura {
namespace {
constexpr int kCaptionHeight = 22;
constexpr int kMargin = 4;
}  // namespace

bool ContactSheetOptions::Check(std::string* error) const {
  if (thumbnail_width < 32) {
    *error = "thumbnail_width must be >= 32, got " + std::to_string(thumbnail_width);
    return false;
  }
  if (max_columns < 1) {
    *error = "max_columns must be >= 1, got " + std::to_string(max_columns);
    return false;
  }
  if (!(tint_alpha >= 0 && tint_alpha <= 1)) {
    *error = "tint_alpha must be in [0, 1], got " + std::to_string(tint_alpha);
    return false;
  }
  return true;
}

namespace {

/// External contours of the >= 128 set of `mask`, found at full resolution and scaled by `scale`
/// (thin silhouettes stay visible in the thumbnail).
std::vector<std::vector<cv::Point>> ScaledContours(const cv::Mat& mask, double scale) {
  const cv::Mat binary = mask >= 128;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (auto& contour : contours)
    for (auto& p : contour) p = cv::Point(static_cast<int>(p.x * scale), static_cast<int>(p.y * scale));
  return contours;
}

}  // namespace

cv::Mat RenderOverlay(const cv::Mat& image, const cv::Mat& silhouette, const ContactSheetOptions& options,
                      const cv::Mat& reference) {
  CV_Assert(!image.empty() && silhouette.type() == CV_8UC1 && silhouette.size() == image.size());
  CV_Assert(reference.empty() || (reference.type() == CV_8UC1 && reference.size() == image.size()));
  cv::Mat bgr;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else bgr = image.clone();
  const double scale = static_cast<double>(options.thumbnail_width) / bgr.cols;
  const cv::Size thumb_size(options.thumbnail_width, std::max(1, static_cast<int>(std::lround(bgr.rows * scale))));
  const cv::Mat binary = silhouette >= 128;
  cv::Mat thumb, mask_small;
  cv::resize(bgr, thumb, thumb_size, 0, 0, cv::INTER_AREA);
  cv::resize(binary, mask_small, thumb_size, 0, 0, cv::INTER_NEAREST);
  cv::Mat tinted(thumb.size(), thumb.type(), options.tint_bgr);
  cv::Mat blended;
  cv::addWeighted(thumb, 1.0 - options.tint_alpha, tinted, options.tint_alpha, 0.0, blended);
  blended.copyTo(thumb, mask_small);
  if (!reference.empty())
    cv::drawContours(thumb, ScaledContours(reference, scale), -1, options.reference_contour_bgr, 1, cv::LINE_AA);
  cv::drawContours(thumb, ScaledContours(silhouette, scale), -1, options.contour_bgr, 1, cv::LINE_AA);
  return thumb;
}

cv::Mat TileCells(const std::vector<cv::Mat>& thumbs, const std::vector<std::string>& captions,
                  const ContactSheetOptions& options) {
  CV_Assert(thumbs.size() == captions.size());
  if (thumbs.empty()) return cv::Mat(kCaptionHeight, options.thumbnail_width, CV_8UC3, cv::Scalar(32, 32, 32));
  int cell_h = 0, cell_w = options.thumbnail_width;
  for (const auto& t : thumbs) cell_h = std::max(cell_h, t.rows), cell_w = std::max(cell_w, t.cols);
  const int cols = std::min<int>(options.max_columns, static_cast<int>(thumbs.size()));
  const int rows = (static_cast<int>(thumbs.size()) + cols - 1) / cols;
  const int pitch_x = cell_w + kMargin, pitch_y = cell_h + kCaptionHeight + kMargin;
  cv::Mat sheet(rows * pitch_y + kMargin, cols * pitch_x + kMargin, CV_8UC3, cv::Scalar(32, 32, 32));
  for (size_t i = 0; i < thumbs.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    const int x0 = kMargin + c * pitch_x, y0 = kMargin + r * pitch_y;
    cv::putText(sheet, captions[i], cv::Point(x0 + 2, y0 + kCaptionHeight - 7), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
    thumbs[i].copyTo(sheet(cv::Rect(x0, y0 + kCaptionHeight, thumbs[i].cols, thumbs[i].rows)));
  }
  return sheet;
}

cv::Mat RenderContactSheet(const std::vector<ContactSheetCell>& cells, const ContactSheetOptions& options) {
  std::vector<cv::Mat> thumbs;
  std::vector<std::string> captions;
  for (const auto& c : cells) {
    thumbs.push_back(RenderOverlay(c.image_bgr, c.silhouette, options, c.reference));
    captions.push_back(c.caption);
  }
  return TileCells(thumbs, captions, options);
}

}  // namespace obscura
