// SPDX-License-Identifier: Apache-2.0
/// @file contact_sheet.h
/// @brief The contact sheet: camera images with the reconstruction's reprojected silhouette drawn
///        over them (a tinted fill plus its contour), one cell per (frame, camera).
///
/// This is the first thing a person looks at after a run: a misplaced camera, a wrong calibration
/// convention, a background model that marks the whole floor, or a hull that is too fat all show
/// at a glance. Cells are laid out frame-major, wrapped at `max_columns`; each carries a caption
/// (frame, camera and, where known, the reprojection IoU).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace obscura {

struct ContactSheetOptions {
  /// Width of each cell's image in pixels (height follows the aspect ratio). >= 32.
  int thumbnail_width = 320;
  /// Cells per row at most; a frame with more cameras wraps to the next row. >= 1.
  int max_columns = 6;
  /// Fill colour (BGR) and opacity of the reprojected silhouette.
  cv::Scalar tint_bgr = cv::Scalar(255, 0, 255);
  double tint_alpha = 0.4;
  /// Contour colour (BGR) of the reprojected silhouette.
  cv::Scalar contour_bgr = cv::Scalar(0, 255, 255);
  /// Contour colour (BGR) of the reference silhouette the IoU is measured against (green).
  cv::Scalar reference_contour_bgr = cv::Scalar(0, 220, 0);
  bool Check(std::string* error) const;
};

struct ContactSheetCell {
  cv::Mat image_bgr;      // the camera image, 8UC3 (or 8UC1, shown as grey)
  cv::Mat silhouette;     // 8UC1 of the image size, >= 128 = reprojected reconstruction
  std::string caption;    // e.g. "frame 12  cam03  IoU 0.93"
  cv::Mat reference;      // optional 8UC1 of the image size, >= 128 = the reference silhouette
                          // (masks or the per-pixel decision): drawn as a second contour
};

/// Composes the sheet (8UC3). Cells of different sizes are allowed.
cv::Mat RenderContactSheet(const std::vector<ContactSheetCell>& cells, const ContactSheetOptions& options);

/// Tiles ready-made thumbnails (8UC3) with their captions, frame-major, wrapped at
/// options.max_columns, each cell options.thumbnail_width wide (the layout of the contact sheet).
cv::Mat TileCells(const std::vector<cv::Mat>& thumbnails, const std::vector<std::string>& captions,
                  const ContactSheetOptions& options);

/// One cell's image: the thumbnail with the tinted silhouette and its contour; where `reference` is
/// not empty, its contour too (options.reference_contour_bgr), so a low IoU shows where it comes from.
cv::Mat RenderOverlay(const cv::Mat& image_bgr, const cv::Mat& silhouette, const ContactSheetOptions& options,
                      const cv::Mat& reference = cv::Mat());

}  // namespace obscura
