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
