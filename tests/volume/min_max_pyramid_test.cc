// SPDX-License-Identifier: Apache-2.0
/// @file min_max_pyramid_test.cc
/// @brief The min/max pyramid's rectangle bounds against brute-force minima and maxima.
#include "volume/min_max_pyramid.h"

#include <gtest/gtest.h>

#include <random>

namespace obscura::volume_internal {
namespace {

TEST(MinMaxPyramid, RandomRectanglesAreBoundedAndSmallOnesExact) {
  // Odd sizes exercise the clipped border cells of every level.
  cv::Mat e(77, 131, CV_32FC1);
  cv::RNG rng(7);
  rng.fill(e, cv::RNG::UNIFORM, -5.0, 5.0);
  const MinMaxPyramid pyr(e);
  double global_min, global_max;
  cv::minMaxLoc(e, &global_min, &global_max);
  EXPECT_FLOAT_EQ(pyr.global_min(), static_cast<float>(global_min));
  EXPECT_FLOAT_EQ(pyr.global_max(), static_cast<float>(global_max));
  std::mt19937 gen(3);
  for (int trial = 0; trial < 2000; ++trial) {
    int x0 = std::uniform_int_distribution<int>(0, e.cols - 1)(gen), x1 = std::uniform_int_distribution<int>(0, e.cols - 1)(gen);
    int y0 = std::uniform_int_distribution<int>(0, e.rows - 1)(gen), y1 = std::uniform_int_distribution<int>(0, e.rows - 1)(gen);
    if (trial % 2) {  // half of them small
      x1 = std::min(e.cols - 1, x0 + (x1 % 4));
      y1 = std::min(e.rows - 1, y0 + (y1 % 4));
    }
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    double mn, mx;
    cv::minMaxLoc(e(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)), &mn, &mx);
    float lo, hi;
    pyr.Query(x0, y0, x1, y1, &lo, &hi);
    ASSERT_LE(lo, mn) << x0 << "," << y0 << " " << x1 << "," << y1;
    ASSERT_GE(hi, mx) << x0 << "," << y0 << " " << x1 << "," << y1;
    if (x1 - x0 <= 3 && y1 - y0 <= 3) {  // served from level 0: exact
      EXPECT_FLOAT_EQ(lo, static_cast<float>(mn));
      EXPECT_FLOAT_EQ(hi, static_cast<float>(mx));
    }
  }
}

TEST(MinMaxPyramid, QueryIsTheExactBoundOfTheRectangleGrownToItsLevelsCells) {
  // Brute force: the rectangle grown to the 2^L cell grid of its query level (clipped to the image),
  // and exactness at level 0 (rectangles up to kCellsPerAxis pixels per axis). Odd sizes: clipped
  // border cells. Widths 1-3 (scalar rows), 4 (one load), 5-16 (overlapping loads) and coarser levels.
  cv::Mat e(93, 157, CV_32FC1);
  cv::RNG rng(11);
  rng.fill(e, cv::RNG::UNIFORM, -5.0, 5.0);
  const MinMaxPyramid pyr(e);
  std::mt19937 gen(5);
  int per_level[8] = {0};
  for (int trial = 0; trial < 4000; ++trial) {
    const int max_w = (trial % 4 == 0) ? e.cols : 2 + trial % 40;  // mostly footprint-sized
    const int w = std::uniform_int_distribution<int>(1, std::min(max_w, e.cols))(gen);
    const int h = std::uniform_int_distribution<int>(1, std::min(max_w, e.rows))(gen);
    const int x0 = std::uniform_int_distribution<int>(0, e.cols - w)(gen);
    const int y0 = std::uniform_int_distribution<int>(0, e.rows - h)(gen);
    const int x1 = x0 + w - 1, y1 = y0 + h - 1;
    const int level = MinMaxPyramid::QueryLevel(x0, y0, x1, y1);
    ASSERT_LE((x1 >> level) - (x0 >> level), MinMaxPyramid::kCellsPerAxis - 1);
    ASSERT_LE((y1 >> level) - (y0 >> level), MinMaxPyramid::kCellsPerAxis - 1);
    if (level > 0) {  // the finest such level
      ASSERT_TRUE(((x1 >> (level - 1)) - (x0 >> (level - 1))) >= MinMaxPyramid::kCellsPerAxis ||
                  ((y1 >> (level - 1)) - (y0 >> (level - 1))) >= MinMaxPyramid::kCellsPerAxis);
    }
    ++per_level[std::min(level, 7)];
    const int gx0 = (x0 >> level) << level, gy0 = (y0 >> level) << level;
    const int gx1 = std::min(e.cols - 1, (((x1 >> level) + 1) << level) - 1);
    const int gy1 = std::min(e.rows - 1, (((y1 >> level) + 1) << level) - 1);
    double mn, mx;
    cv::minMaxLoc(e(cv::Rect(gx0, gy0, gx1 - gx0 + 1, gy1 - gy0 + 1)), &mn, &mx);
    float lo, hi;
    pyr.Query(x0, y0, x1, y1, &lo, &hi);
    ASSERT_EQ(lo, static_cast<float>(mn)) << x0 << "," << y0 << " " << x1 << "," << y1 << " level " << level;
    ASSERT_EQ(hi, static_cast<float>(mx)) << x0 << "," << y0 << " " << x1 << "," << y1 << " level " << level;
    if (w <= MinMaxPyramid::kCellsPerAxis && h <= MinMaxPyramid::kCellsPerAxis) {
      ASSERT_EQ(level, 0);
    }
  }
  // Every path was exercised: level 0 (scalar rows < 4 and 4-wide rows) and coarser levels.
  EXPECT_GT(per_level[0], 100);
  EXPECT_GT(per_level[1], 100);
  EXPECT_GT(per_level[2], 50);
}

TEST(MinMaxPyramid, QueryOfAColumnRangeViewUsesItsRowStride) {
  // The occlusion maps are column ranges of a wider buffer (ProjectedView): rows are step1() apart.
  cv::Mat wide(40, 64, CV_32FC1, cv::Scalar(100.0f));
  cv::Mat view = wide.colRange(0, 50);
  cv::RNG rng(2);
  rng.fill(view, cv::RNG::UNIFORM, -1.0, 1.0);
  const MinMaxPyramid pyr(view);
  EXPECT_LE(pyr.global_max(), 1.0f);
  for (int y0 = 0; y0 < 40; y0 += 7) {
    for (int x0 = 0; x0 < 50; x0 += 5) {
      const int x1 = std::min(49, x0 + 6), y1 = std::min(39, y0 + 5);
      double mn, mx;
      cv::minMaxLoc(view(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)), &mn, &mx);
      float lo, hi;
      pyr.Query(x0, y0, x1, y1, &lo, &hi);
      EXPECT_EQ(lo, static_cast<float>(mn));
      EXPECT_EQ(hi, static_cast<float>(mx));
    }
  }
}

TEST(MinMaxPyramid, UniformRegionGivesTightBoundsAtCoarseLevels) {
  cv::Mat e(64, 64, CV_32FC1, cv::Scalar(-2.0f));
  e(cv::Rect(40, 40, 24, 24)).setTo(3.0f);
  const MinMaxPyramid pyr(e);
  float lo, hi;
  pyr.Query(0, 0, 31, 31, &lo, &hi);  // aligned 32 x 32 block in the uniform part
  EXPECT_EQ(lo, -2.0f);
  EXPECT_EQ(hi, -2.0f);
  pyr.Query(30, 30, 50, 50, &lo, &hi);  // straddles the square
  EXPECT_EQ(lo, -2.0f);
  EXPECT_EQ(hi, 3.0f);
}

}  // namespace
}  // namespace obscura::volume_internal
