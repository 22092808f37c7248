// SPDX-License-Identifier: Apache-2.0
/// @file background_variance_prior_test.cc
/// @brief The predictive variance of a 10-frame background: shrinks noisy per-pixel estimates
/// towards the camera's noise level and covers a new frame's deviation from the 10-frame mean.
#include "obscura/appearance/background_variance_prior.h"

#include <gtest/gtest.h>

#include <cmath>

#include "obscura/appearance/background_model.h"

namespace obscura {
namespace {

TEST(PredictiveBackgroundVariance, TenNoisyFramesGiveTheNoiseOfANewFrame) {
  // A flat scene with sensor noise σ = 5: learn from 10 frames, then measure how many pixels of
  // an 11th frame are beyond 3 standard deviations of the model (0.27 % for a correct variance).
  const int n = 10;
  const double sigma = 5.0;
  cv::RNG rng(11);
  BackgroundAccumulator acc;
  cv::Mat base(100, 100, CV_32FC3, cv::Scalar(100, 120, 140));
  auto frame = [&] {
    cv::Mat noise(base.size(), CV_32FC3), out;
    rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
    cv::Mat(base + noise).convertTo(out, CV_8UC3);
    return out;
  };
  for (int i = 0; i < n; ++i) acc.Add(frame());
  const cv::Mat plain = acc.Variance(), shrunk = PredictiveBackgroundVariance(plain, n, 10.0);
  const cv::Mat mean = acc.Mean(), next = frame();
  auto outside_3_sigma = [&](const cv::Mat& var) {
    long out = 0, total = 0;
    for (int y = 0; y < next.rows; ++y)
      for (int x = 0; x < next.cols; ++x)
        for (int c = 0; c < 3; ++c, ++total) {
          const double d = next.at<cv::Vec3b>(y, x)[c] - mean.at<cv::Vec3f>(y, x)[c];
          out += d * d > 9.0 * var.at<cv::Vec3f>(y, x)[c];
        }
    return static_cast<double>(out) / total;
  };
  EXPECT_GT(outside_3_sigma(plain), 0.015);  // the plain 10-frame variance is too small in the tails (t_9: 2.4 %)
  EXPECT_LT(outside_3_sigma(shrunk), 0.008);  // the predictive one is close to a normal tail (0.27 %)
  // Shrinkage: the spread of the per-pixel variances is much smaller, the level ~ σ²(1 + 1/n).
  cv::Scalar m_plain, sd_plain, m_shrunk, sd_shrunk;
  cv::meanStdDev(plain.reshape(1), m_plain, sd_plain);
  cv::meanStdDev(shrunk.reshape(1), m_shrunk, sd_shrunk);
  EXPECT_LT(sd_shrunk[0], 0.6 * sd_plain[0]);
  EXPECT_NEAR(m_shrunk[0], sigma * sigma * 1.1, 0.15 * sigma * sigma);
}

TEST(PredictiveBackgroundVariance, EdgePixelKeepsMostOfItsOwnVariance) {
  // One pixel with a large variance (an edge that flickers) among quiet ones: with ν = n it keeps
  // about half of its excess over the median.
  cv::Mat var(10, 10, CV_32FC3, cv::Scalar::all(9));
  var.at<cv::Vec3f>(5, 5) = cv::Vec3f(400, 400, 400);
  const cv::Mat out = PredictiveBackgroundVariance(var, 10, 10.0);
  const double v0 = 9 * 10.0 / 9;  // the median, unbiased
  const double expected = (10 * 400 + 10 * v0) / 19 * 1.1;
  EXPECT_NEAR(out.at<cv::Vec3f>(5, 5)[0], expected, 1e-3 * expected);
  EXPECT_NEAR(out.at<cv::Vec3f>(0, 0)[0], (10 * 9 + 10 * v0) / 19 * 1.1, 1e-3);
}

}  // namespace
}  // namespace obscura
