// SPDX-License-Identifier: Apache-2.0
/// @file color_compensation_test.cc
/// @brief An analytic per-channel gain on a synthetic background, with foreground outliers.
#include "obscura/appearance/color_compensation.h"

#include <gtest/gtest.h>

#include "obscura/appearance/background_model.h"

namespace obscura {
namespace {

// A background model whose mean is a random texture in [20, 200] and whose variance is 16.
BackgroundModel TexturedModel(cv::Size size, cv::Mat* mean_out) {
  cv::Mat mean8(size, CV_8UC3);
  cv::RNG(9).fill(mean8, cv::RNG::UNIFORM, 20, 201);
  cv::Mat mean;
  mean8.convertTo(mean, CV_32FC3);
  *mean_out = mean;
  return BackgroundModel({"cam0", "", 0, 9, 1}, mean, cv::Mat(size, CV_32FC3, cv::Scalar::all(16)),
                         10, 16.0);
}

// frame = gain ⊙ mean + N(0, σ = 2), with a block of random foreground colours covering
// `foreground_fraction` of the rows.
cv::Mat GainFrame(const cv::Mat& mean, cv::Vec3f gain, double foreground_fraction, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat f(mean.size(), CV_32FC3);
  for (int y = 0; y < mean.rows; ++y)
    for (int x = 0; x < mean.cols; ++x)
      for (int c = 0; c < 3; ++c)
        f.at<cv::Vec3f>(y, x)[c] = gain[c] * mean.at<cv::Vec3f>(y, x)[c] + rng.gaussian(2.0);
  cv::Mat out;
  f.convertTo(out, CV_8UC3);  // rounds and saturates
  const int fg_rows = static_cast<int>(foreground_fraction * mean.rows);
  if (fg_rows > 0) {
    cv::Mat block = out.rowRange(0, fg_rows);
    rng.fill(block, cv::RNG::UNIFORM, 0, 256);
  }
  return out;
}

TEST(ColorCompensation, RecoversAnalyticGainWithinOnePercentDespiteForeground) {
  cv::Mat mean;
  const BackgroundModel model = TexturedModel(cv::Size(160, 120), &mean);
  const cv::Vec3f gain(1.2f, 0.9f, 1.1f);
  const cv::Mat frame = GainFrame(mean, gain, 0.3, 1);
  const ColorCompensation est = EstimateColorCompensation(frame, model, {});
  ASSERT_TRUE(est.valid);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(est.gain_bgr[c], gain[c], 0.01 * gain[c]) << "channel " << c;
  EXPECT_GT(est.pixels_used, 0.5 * est.pixels_usable);
  EXPECT_LT(est.pixels_used, 0.8 * est.pixels_usable);  // the foreground block was rejected
}

TEST(ColorCompensation, IdentityGainWhenLightIsUnchanged) {
  cv::Mat mean;
  const BackgroundModel model = TexturedModel(cv::Size(120, 90), &mean);
  const ColorCompensation est = EstimateColorCompensation(GainFrame(mean, {1, 1, 1}, 0.2, 2), model, {});
  ASSERT_TRUE(est.valid);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(est.gain_bgr[c], 1.0, 0.005);
}

TEST(ColorCompensation, DisabledGivesIdentity) {
  cv::Mat mean;
  const BackgroundModel model = TexturedModel(cv::Size(40, 30), &mean);
  ColorCompensationOptions options;
  options.enabled = false;
  const ColorCompensation est = EstimateColorCompensation(GainFrame(mean, {1.3f, 1.3f, 1.3f}, 0, 3), model, options);
  EXPECT_FALSE(est.valid);
  EXPECT_EQ(est.gain_bgr, cv::Vec3f(1, 1, 1));
}

TEST(ColorCompensation, ImplausibleGainIsRejected) {
  cv::Mat mean;
  const BackgroundModel model = TexturedModel(cv::Size(40, 30), &mean);
  ColorCompensationOptions options;
  options.max_gain = 1.1;  // the true gain 1.2 is outside the accepted range
  const ColorCompensation est = EstimateColorCompensation(GainFrame(mean, {1.2f, 1.0f, 1.0f}, 0, 4), model, options);
  EXPECT_FALSE(est.valid);
  EXPECT_EQ(est.gain_bgr, cv::Vec3f(1, 1, 1));
}

TEST(ColorCompensationOptions, CheckRejectsBadValues) {
  std::string error;
  EXPECT_TRUE(ColorCompensationOptions{}.Check(&error));
  ColorCompensationOptions bad;
  bad.min_level = 250;
  bad.max_level = 240;
  EXPECT_FALSE(bad.Check(&error));
  bad = {};
  bad.sample_stride = 0;
  EXPECT_FALSE(bad.Check(&error));
}

}  // namespace
}  // namespace obscura
