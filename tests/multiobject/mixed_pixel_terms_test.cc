// SPDX-License-Identifier: Apache-2.0
/// @file mixed_pixel_terms_test.cc
/// @brief 𝒫_l(I) against the sensor definition Σ_S L_S d_l(S), evaluated directly.
#include "obscura/multiobject/mixed_pixel_terms.h"

#include <gtest/gtest.h>

#include <cmath>

namespace obscura::multiobject {
namespace {

TEST(MixedPixelTerms, MatchDirectSumOverSilhouetteStates) {
  const int W = 3, H = 2;
  cv::Mat bg(H, W, CV_32FC1), o1(H, W, CV_32FC1), o2(H, W, CV_32FC1);
  for (int p = 0; p < W * H; ++p) {
    bg.at<float>(p / W, p % W) = -20.f + 2.f * p;
    o1.at<float>(p / W, p % W) = -12.f - p;
    o2.at<float>(p / W, p % W) = -15.f + 0.5f * p;
  }
  const double log_u = -16.6;
  SensorOptions opt;
  opt.p_detect = 0.85;
  const MixedPixelTerms t = ComputeMixedPixelTerms(bg, {o1, o2}, log_u, cv::Rect(0, 0, W, H), opt);
  ASSERT_EQ(t.num_labels, 4);
  const double a = (1 - opt.p_detect) / 3;
  for (int p = 0; p < W * H; ++p) {
    const double L[4] = {std::exp(bg.at<float>(p / W, p % W)), std::exp(o1.at<float>(p / W, p % W)),
                         std::exp(o2.at<float>(p / W, p % W)), std::exp(log_u)};
    const double mx = *std::max_element(L, L + 4);
    for (int l = 0; l < 4; ++l) {
      double direct = 0;
      for (int s = 0; s < 4; ++s) direct += L[s] * (s == l ? opt.p_detect : a);  // Σ_S L_S d_l(S)
      EXPECT_NEAR(t.AtPixel(p)[l], direct / mx, 1e-5 * direct / mx) << "pixel " << p << " label " << l;
    }
  }
}

TEST(MixedPixelTerms, OnlyTheRegionOfInterestIsComputed) {
  cv::Mat bg(10, 10, CV_32FC1, cv::Scalar(-10.f));
  const MixedPixelTerms t = ComputeMixedPixelTerms(bg, {}, -16.6, cv::Rect(2, 3, 4, 5), SensorOptions{});
  EXPECT_EQ(t.roi, cv::Rect(2, 3, 4, 5));
  EXPECT_EQ(t.terms.size(), 4u * 5u * 2u);
}

}  // namespace
}  // namespace obscura::multiobject
