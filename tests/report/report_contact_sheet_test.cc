// SPDX-License-Identifier: Apache-2.0
// The contact sheet cell: tinted reprojected silhouette with its contour, plus the reference
// silhouette's contour in its own colour, at thumbnail scale.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "obscura/report/contact_sheet.h"

namespace obscura {
namespace {

bool NearColour(const cv::Vec3b& pixel, const cv::Scalar& bgr, int tolerance) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(pixel[k] - static_cast<int>(bgr[k])) > tolerance) return false;
  return true;
}

// Pixels of `thumb` within `radius` of (x, y) that have colour `bgr`.
int CountColourNear(const cv::Mat& thumb, int x, int y, int radius, const cv::Scalar& bgr) {
  int n = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u >= 0 && v >= 0 && u < thumb.cols && v < thumb.rows && NearColour(thumb.at<cv::Vec3b>(v, u), bgr, 40)) ++n;
    }
  return n;
}

struct Cell {
  cv::Mat image = cv::Mat(200, 400, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat silhouette = cv::Mat::zeros(200, 400, CV_8UC1);
  cv::Mat reference = cv::Mat::zeros(200, 400, CV_8UC1);
  Cell() {
    cv::rectangle(silhouette, cv::Rect(100, 50, 80, 100), cv::Scalar(255), cv::FILLED);  // x 100..179
    cv::rectangle(reference, cv::Rect(240, 50, 80, 100), cv::Scalar(255), cv::FILLED);   // x 240..319
  }
};

TEST(ContactSheetCell, ReferenceContourIsDrawnWhereTheReferenceBoundaryIs) {
  Cell c;
  ContactSheetOptions options;
  options.thumbnail_width = 200;  // half scale
  const cv::Mat thumb = RenderOverlay(c.image, c.silhouette, options, c.reference);
  ASSERT_EQ(thumb.size(), cv::Size(200, 100));
  // Reference's left edge x = 240 -> 120 in the thumbnail, at mid height y = 100 -> 50.
  EXPECT_GT(CountColourNear(thumb, 120, 50, 1, options.reference_contour_bgr), 0);
  // Silhouette's left edge x = 100 -> 50: the yellow contour, no green there.
  EXPECT_GT(CountColourNear(thumb, 50, 50, 1, options.contour_bgr), 0);
  EXPECT_EQ(CountColourNear(thumb, 50, 50, 1, options.reference_contour_bgr), 0);
  // The inside of the reference is not tinted (only the reconstruction is filled).
  EXPECT_TRUE(NearColour(thumb.at<cv::Vec3b>(50, 140), cv::Scalar(90, 90, 90), 3));
  // The inside of the silhouette is tinted.
  EXPECT_FALSE(NearColour(thumb.at<cv::Vec3b>(50, 70), cv::Scalar(90, 90, 90), 3));
}

TEST(ContactSheetCell, WithoutAReferenceNoSecondContourIsDrawn) {
  Cell c;
  ContactSheetOptions options;
  options.thumbnail_width = 200;
  const cv::Mat thumb = RenderOverlay(c.image, c.silhouette, options);
  int green = 0;
  for (int y = 0; y < thumb.rows; ++y)
    for (int x = 0; x < thumb.cols; ++x)
      green += NearColour(thumb.at<cv::Vec3b>(y, x), options.reference_contour_bgr, 40) ? 1 : 0;
  EXPECT_EQ(green, 0);
}

TEST(ContactSheetCell, ReferenceOfTheWrongSizeIsRejected) {
  Cell c;
  ContactSheetOptions options;
  EXPECT_THROW(RenderOverlay(c.image, c.silhouette, options, cv::Mat::zeros(10, 10, CV_8UC1)), cv::Exception);
}

TEST(ContactSheet, CellsCarryTheirReferenceIntoTheSheet) {
  Cell c;
  ContactSheetOptions options;
  options.thumbnail_width = 200;
  ContactSheetCell cell{c.image, c.silhouette, "frame 0  cam00", c.reference};
  const cv::Mat sheet = RenderContactSheet({cell}, options);
  int green = 0;
  for (int y = 0; y < sheet.rows; ++y)
    for (int x = 0; x < sheet.cols; ++x)
      green += NearColour(sheet.at<cv::Vec3b>(y, x), options.reference_contour_bgr, 40) ? 1 : 0;
  EXPECT_GT(green, 100);  // the reference rectangle's outline: ~2 * (40 + 50) thumbnail pixels
}

}  // namespace
}  // namespace obscura
