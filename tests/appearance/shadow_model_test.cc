// SPDX-License-Identifier: Apache-2.0
/// @file shadow_model_test.cc
/// @brief The shadow density against numerical integration over the attenuation, and a synthetic
///        cast shadow (and a relit static shadow) that stops being foreground while a differently
///        coloured object stays.
#include "obscura/appearance/shadow_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "obscura/appearance/foreground_evidence.h"

namespace obscura {
namespace {

BackgroundModel FlatModel(cv::Size size, cv::Scalar colour, double variance) {
  return BackgroundModel({"cam0", "", 0, 9, 1}, cv::Mat(size, CV_32FC3, colour),
                         cv::Mat(size, CV_32FC3, cv::Scalar::all(variance)), 10, variance);
}

// (1/Δα) ∫ N(I; α m, α² Σ + s² 1) dα by the midpoint rule.
double NumericShadowDensity(const cv::Vec3b& v, const cv::Vec3f& m, double var, const ShadowModelOptions& o) {
  const int n = 20000;
  const double da = (o.max_attenuation - o.min_attenuation) / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double a = o.min_attenuation + (i + 0.5) * da;
    double log_p = 0;
    for (int c = 0; c < 3; ++c) {
      const double vs = a * a * var + o.extra_sigma * o.extra_sigma;
      log_p += -0.5 * std::pow(v[c] - a * m[c], 2) / vs - 0.5 * std::log(2 * M_PI * vs);
    }
    sum += std::exp(log_p) * da;
  }
  return std::log(sum / (o.max_attenuation - o.min_attenuation));
}

// A textured 120x80 background, each channel uniform in [lo, hi) (seed), learned with variance 9.
BackgroundModel TexturedBackground(int seed, int lo, int hi, cv::RNG* rng) {
  cv::Mat tex(80, 120, CV_8UC3);
  *rng = cv::RNG(seed);
  rng->fill(tex, cv::RNG::UNIFORM, lo, hi);
  cv::Mat mean;
  tex.convertTo(mean, CV_32FC3);
  return BackgroundModel({"cam0", "", 0, 9, 1}, mean, cv::Mat(mean.size(), CV_32FC3, cv::Scalar::all(9)), 10, 16);
}

// The 8-bit frame of `f` (CV_32FC3) plus Gaussian sensor noise of σ = 2.
cv::Mat NoisyFrame(const cv::Mat& f, cv::RNG* rng) {
  cv::Mat noise(f.size(), CV_32FC3);
  rng->fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat frame;
  cv::Mat(f + noise).convertTo(frame, CV_8UC3);
  return frame;
}

double FractionPositive(const cv::Mat& evidence) {
  return cv::countNonZero(evidence > 0) / static_cast<double>(evidence.total());
}

TEST(ShadowLogLikelihood, LaplaceApproximationMatchesNumericalIntegral) {
  const cv::Scalar colour(80, 150, 200);
  const BackgroundModel model = FlatModel(cv::Size(4, 1), colour, 16);
  const ShadowModelOptions options;
  // Attenuations inside the range (0.55, 0.7, 0.85), and one with a colour shift of a few levels.
  cv::Mat frame(1, 4, CV_8UC3);
  const double alphas[4] = {0.55, 0.7, 0.85, 0.7};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c)
      frame.at<cv::Vec3b>(0, i)[c] = cv::saturate_cast<uchar>(alphas[i] * colour[c] + (i == 3 ? 4 * (c - 1) : 0));
  const cv::Mat ll = ShadowLogLikelihood(frame, model, {1, 1, 1}, options);
  for (int i = 0; i < 4; ++i) {
    const double numeric = NumericShadowDensity(frame.at<cv::Vec3b>(0, i),
                                                cv::Vec3f(80, 150, 200), 16, options);
    EXPECT_NEAR(ll.at<float>(0, i), numeric, 0.15) << "pixel " << i;
  }
}

TEST(ShadowModel, CastShadowIsBackgroundButColouredObjectIsForeground) {
  // Textured background, a shadow (α = 0.6) on the left half of the image, an object of another
  // chromaticity on the right. Sensor noise σ = 2.
  cv::RNG rng;
  const BackgroundModel model = TexturedBackground(3, 60, 220, &rng);
  cv::Mat f = model.Mean().clone();
  const cv::Rect shadow(0, 0, 60, 80), object(80, 20, 30, 40);
  f(shadow) *= 0.6;
  f(object).setTo(cv::Scalar(20, 40, 230));
  const cv::Mat frame = NoisyFrame(f, &rng);

  ForegroundEvidenceOptions options;
  options.compensation.enabled = false;
  options.shadow.enabled = true;
  const cv::Mat with = ComputeForegroundEvidence(frame, model, options).evidence;
  options.shadow.enabled = false;
  const cv::Mat without = ComputeForegroundEvidence(frame, model, options).evidence;
  EXPECT_LT(FractionPositive(with(shadow)), 0.01);
  EXPECT_GT(FractionPositive(without(shadow)), 0.95);
  EXPECT_GT(FractionPositive(with(object)), 0.99);
  EXPECT_GT(FractionPositive(without(object)), 0.99);
}

// (1/Δβ) ∫ N(I; β m, β² Σ + s² 1) dβ over the relit range [1/max_attenuation, 1/min_attenuation].
double NumericRelitDensity(const cv::Vec3b& v, const cv::Vec3f& m, double var, const ShadowModelOptions& o) {
  const int n = 20000;
  const double b0 = 1.0 / o.max_attenuation, b1 = 1.0 / o.min_attenuation, db = (b1 - b0) / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double b = b0 + (i + 0.5) * db;
    double log_p = 0;
    for (int c = 0; c < 3; ++c) {
      const double vs = b * b * var + o.extra_sigma * o.extra_sigma;
      log_p += -0.5 * std::pow(v[c] - b * m[c], 2) / vs - 0.5 * std::log(2 * M_PI * vs);
    }
    sum += std::exp(log_p) * db;
  }
  return std::log(sum / (b1 - b0));
}

TEST(ShadowLogLikelihood, RelitBranchMatchesNumericalIntegral) {
  const cv::Scalar colour(50, 90, 120);
  const BackgroundModel model = FlatModel(cv::Size(3, 1), colour, 16);
  const ShadowModelOptions options;  // relit on by default
  cv::Mat frame(1, 3, CV_8UC3);
  const double betas[3] = {1.2, 1.5, 1.9};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) frame.at<cv::Vec3b>(0, i)[c] = cv::saturate_cast<uchar>(betas[i] * colour[c]);
  const cv::Mat ll = ShadowLogLikelihood(frame, model, {1, 1, 1}, options);
  ShadowModelOptions off = options;
  off.relit = false;
  const cv::Mat ll_off = ShadowLogLikelihood(frame, model, {1, 1, 1}, off);
  for (int i = 0; i < 3; ++i) {
    const double numeric = NumericRelitDensity(frame.at<cv::Vec3b>(0, i), cv::Vec3f(50, 90, 120), 16, options);
    EXPECT_NEAR(ll.at<float>(0, i), numeric, 0.15) << "pixel " << i;
    EXPECT_LT(ll_off.at<float>(0, i), numeric - 20) << "pixel " << i << ": without relit it is no shadow";
  }
}

TEST(ShadowModel, RelitFloorIsBackgroundButObjectOfOtherColourIsForeground) {
  // The background was learned with a static shadow over the left part (its mean is dark there);
  // in the frame the sun has left it: that part is 1.6x brighter, same chromaticity. An object of
  // another chromaticity on the right, brighter than the background too. Sensor noise σ = 2.
  cv::RNG rng;
  const BackgroundModel model = TexturedBackground(5, 40, 140, &rng);
  cv::Mat f = model.Mean().clone();
  const cv::Rect relit(0, 0, 60, 80), object(80, 20, 30, 40);
  f(relit) *= 1.6;
  f(object).setTo(cv::Scalar(230, 200, 40));
  const cv::Mat frame = NoisyFrame(f, &rng);

  ForegroundEvidenceOptions options;
  options.compensation.enabled = false;
  const cv::Mat with = ComputeForegroundEvidence(frame, model, options).evidence;
  options.shadow.relit = false;
  const cv::Mat without = ComputeForegroundEvidence(frame, model, options).evidence;
  EXPECT_LT(FractionPositive(with(relit)), 0.01);
  EXPECT_GT(FractionPositive(without(relit)), 0.95);
  EXPECT_GT(FractionPositive(with(object)), 0.99);
  EXPECT_GT(FractionPositive(without(object)), 0.99);
}

TEST(ShadowLogLikelihood, RelitChannelClippedAt255AgreesWithABrighterPrediction) {
  // Background (100, 150, 200) lit 1.5x: red 300 reads 255 (clipped). It must score like an
  // unclipped 1.5x copy of (100, 150, 170), and well above a real colour change in red.
  const BackgroundModel clipped_model = FlatModel(cv::Size(2, 1), cv::Scalar(100, 150, 200), 16);
  const BackgroundModel exact_model = FlatModel(cv::Size(2, 1), cv::Scalar(100, 150, 170), 16);
  cv::Mat frame(1, 2, CV_8UC3);
  frame.at<cv::Vec3b>(0, 0) = cv::Vec3b(150, 225, 255);
  frame.at<cv::Vec3b>(0, 1) = cv::Vec3b(150, 225, 230);
  const cv::Mat clipped = ShadowLogLikelihood(frame, clipped_model, {1, 1, 1}, {});
  const cv::Mat exact = ShadowLogLikelihood(frame, exact_model, {1, 1, 1}, {});
  EXPECT_NEAR(clipped.at<float>(0, 0), exact.at<float>(0, 0), 1.0);
  EXPECT_GT(clipped.at<float>(0, 0), clipped.at<float>(0, 1) + 5);
}

TEST(ShadowLogLikelihood, SkipMapLeavesOtherPixelsUnchanged) {
  const BackgroundModel model = FlatModel(cv::Size(3, 1), cv::Scalar(100, 120, 140), 16);
  cv::Mat frame(1, 3, CV_8UC3, cv::Scalar(60, 72, 84));
  const cv::Mat full = ShadowLogLikelihood(frame, model, {1, 1, 1}, {});
  const cv::Mat skip = (cv::Mat_<float>(1, 3) << 0.f, -50.f, 5.f);
  const cv::Mat part = ShadowLogLikelihood(frame, model, {1, 1, 1}, {}, skip, 0.f);
  EXPECT_EQ(part.at<float>(0, 0), -INFINITY);
  EXPECT_EQ(part.at<float>(0, 1), full.at<float>(0, 1));
  EXPECT_EQ(part.at<float>(0, 2), -INFINITY);
}

TEST(ShadowModelOptions, CheckRejectsBadRange) {
  std::string error;
  ShadowModelOptions o;
  EXPECT_TRUE(o.Check(&error));
  o.min_attenuation = 0.95;
  EXPECT_FALSE(o.Check(&error));
  o = {};
  o.prior = 0;
  EXPECT_FALSE(o.Check(&error));
}

}  // namespace
}  // namespace obscura
