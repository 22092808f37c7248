// SPDX-License-Identifier: Apache-2.0
/// @file shadow_texture_test.cc
/// @brief The texture gate of the shadow model: a textured cast shadow stays background while a
/// flat grey object whose colour is a darker copy of the background's (the achromatic-clothes
/// case of issue #21) becomes foreground; without the gate the shadow model eats the object.
#include "obscura/appearance/shadow_texture.h"

#include <gtest/gtest.h>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/appearance/shadow_model.h"

namespace obscura {
namespace {

// A grey-ish paving: colour (120, 130, 140) times a per-pixel tone in [0.75, 1.25) (texture in
// brightness only, as a shadow would keep it), learned with variance 9.
BackgroundModel GreyPaving(cv::RNG* rng) {
  cv::Mat tone(80, 120, CV_32FC1);
  rng->fill(tone, cv::RNG::UNIFORM, 0.75, 1.25);
  cv::Mat mean(tone.size(), CV_32FC3);
  for (int y = 0; y < tone.rows; ++y)
    for (int x = 0; x < tone.cols; ++x) mean.at<cv::Vec3f>(y, x) = tone.at<float>(y, x) * cv::Vec3f(120, 130, 140);
  return BackgroundModel({"cam0", "", 0, 9, 1}, mean, cv::Mat(mean.size(), CV_32FC3, cv::Scalar::all(9)), 10, 16);
}

cv::Mat Noisy(const cv::Mat& f, cv::RNG* rng) {
  cv::Mat noise(f.size(), CV_32FC3);
  rng->fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat frame;
  cv::Mat(f + noise).convertTo(frame, CV_8UC3);
  return frame;
}

double FractionPositive(const cv::Mat& evidence) {
  return cv::countNonZero(evidence > 0) / static_cast<double>(evidence.total());
}

TEST(ShadowTexture, TexturedShadowStaysBackgroundButFlatGreyObjectIsForeground) {
  cv::RNG rng(7);
  const BackgroundModel model = GreyPaving(&rng);
  cv::Mat f = model.Mean().clone();
  const cv::Rect shadow(0, 0, 50, 80), object(75, 20, 30, 40);
  f(shadow) *= 0.6;                               // a cast shadow: the texture stays
  f(object).setTo(cv::Scalar(72, 78, 84));         // 0.6 x the paving's colour, flat (a grey shirt)
  const cv::Mat frame = Noisy(f, &rng);
  const cv::Rect shadow_inside(0, 0, 50 - 3, 80);  // away from the shadow's edge (the known band)

  ForegroundEvidenceOptions options;
  options.compensation.enabled = false;
  options.shadow.texture_gate = false;
  const cv::Mat without = ComputeForegroundEvidence(frame, model, options).evidence;
  options.shadow.texture_gate = true;
  const cv::Mat with = ComputeForegroundEvidence(frame, model, options).evidence;
  EXPECT_LT(FractionPositive(without(object)), 0.2) << "without the gate the grey object reads as shadow";
  EXPECT_GT(FractionPositive(with(object)), 0.9);
  EXPECT_LT(FractionPositive(without(shadow_inside)), 0.02);
  EXPECT_LT(FractionPositive(with(shadow_inside)), 0.02);
}

TEST(ShadowTexture, FlatBackgroundIsNeverAMismatch) {
  // No texture to compare: the gate leaves the shadow model as it is.
  const BackgroundModel flat({"cam0", "", 0, 9, 1}, cv::Mat(40, 40, CV_32FC3, cv::Scalar(100, 110, 120)),
                             cv::Mat(40, 40, CV_32FC3, cv::Scalar::all(16)), 10, 16);
  cv::RNG rng(3);
  const cv::Mat frame = Noisy(cv::Mat(40, 40, CV_32FC3, cv::Scalar(60, 66, 72)), &rng);
  EXPECT_EQ(cv::countNonZero(ShadowTextureMismatch(frame, flat, ShadowModelOptions())), 0);
}

}  // namespace
}  // namespace obscura
