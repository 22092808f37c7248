// SPDX-License-Identifier: Apache-2.0
/// @file color_gmm_test.cc
/// @brief EM on samples of two known Gaussians, the colour table against direct evaluation,
///        training from an appearance folder, save/load and rejection of bad files.
#include "obscura/appearance/color_gmm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "appearance/test_dir.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {

const cv::Vec3d kMeanA(60, 90, 200), kMeanB(180, 140, 40);
constexpr double kSigmaA = 8, kSigmaB = 12;

// N x 3 samples: 60 % from N(kMeanA, 8² I), 40 % from N(kMeanB, 12² I).
cv::Mat TwoGaussianSamples(int n, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat s(n, 3, CV_32F);
  for (int i = 0; i < n; ++i) {
    const bool a = i < 0.6 * n;
    for (int c = 0; c < 3; ++c)
      s.at<float>(i, c) = static_cast<float>((a ? kMeanA : kMeanB)[c] + rng.gaussian(a ? kSigmaA : kSigmaB));
  }
  return s;
}

ColorGmmOptions TwoComponents() {
  ColorGmmOptions o;
  o.components = 2;
  return o;
}

TEST(ColorGmm, EmRecoversTwoKnownGaussians) {
  const ColorGmm gmm = ColorGmm::Train(TwoGaussianSamples(4000, 1), {"cam0", 1}, TwoComponents());
  ASSERT_EQ(gmm.Components(), 2);
  const int ia = cv::norm(gmm.Means()[0] - kMeanA) < cv::norm(gmm.Means()[1] - kMeanA) ? 0 : 1;
  const int ib = 1 - ia;
  EXPECT_LT(cv::norm(gmm.Means()[ia] - kMeanA), 1.5);
  EXPECT_LT(cv::norm(gmm.Means()[ib] - kMeanB), 1.5);
  EXPECT_NEAR(gmm.Weights()[ia], 0.6, 0.02);
  EXPECT_NEAR(gmm.Weights()[ib], 0.4, 0.02);
  for (int c = 0; c < 3; ++c) {
    // Dequantization noise adds 1/12 to the variance.
    EXPECT_NEAR(std::sqrt(gmm.Covariances()[ia](c, c)), kSigmaA, 0.8);
    EXPECT_NEAR(std::sqrt(gmm.Covariances()[ib](c, c)), kSigmaB, 1.0);
  }
}

TEST(ColorGmm, DirectDensityMatchesClosedForm) {
  // A hand-built 2-component model: log density equals the closed form.
  const std::vector<cv::Matx33d> covs = {cv::Matx33d(64, 10, 0, 10, 81, 5, 0, 5, 49),
                                         cv::Matx33d::diag(cv::Vec3d(100, 144, 121))};
  const ColorGmm gmm({"cam0", 1}, {0.3, 0.7}, {kMeanA, kMeanB}, covs, 0);
  for (const cv::Vec3d& x : {kMeanA, kMeanB, cv::Vec3d(120, 120, 120), cv::Vec3d(0, 255, 0)}) {
    double p = 0;
    const double w[2] = {0.3, 0.7};
    const cv::Vec3d mu[2] = {kMeanA, kMeanB};
    for (int j = 0; j < 2; ++j) {
      const cv::Vec3d d = x - mu[j];
      p += w[j] * std::exp(-0.5 * d.dot(covs[j].inv() * d)) /
           std::sqrt(std::pow(2 * M_PI, 3) * cv::determinant(covs[j]));
    }
    if (p > 1e-300) EXPECT_NEAR(gmm.LogDensity(x), std::log(p), 1e-9);
  }
}

TEST(ColorGmm, TableLookupAgreesWithDirectEvaluation) {
  ColorGmmOptions options = TwoComponents();
  const ColorGmm gmm = ColorGmm::Train(TwoGaussianSamples(3000, 2), {"cam0", 1}, options);
  // Every 8-bit colour on a coarse grid plus colours near the two modes.
  cv::Mat img(1, 0, CV_8UC3);
  std::vector<cv::Vec3b> colours;
  for (int b = 0; b < 256; b += 15)
    for (int g = 0; g < 256; g += 15)
      for (int r = 0; r < 256; r += 15) colours.emplace_back(b, g, r);
  cv::RNG rng(5);
  for (int i = 0; i < 2000; ++i) {
    const cv::Vec3d& m = i % 2 ? kMeanA : kMeanB;
    colours.emplace_back(cv::saturate_cast<uchar>(m[0] + rng.gaussian(15)),
                         cv::saturate_cast<uchar>(m[1] + rng.gaussian(15)),
                         cv::saturate_cast<uchar>(m[2] + rng.gaussian(15)));
  }
  img = cv::Mat(colours, true).reshape(3, 1);
  const cv::Mat lut = gmm.LogLikelihood(img);
  // Error bound of trilinear interpolation of a quadratic: h²/8 Σ_c 1/σ_c², with σ >= 8 here.
  const double h = 255.0 / options.lut_bins;
  const double bound = h * h / 8 * 3 / (kSigmaA * kSigmaA) + 1e-3;
  int near_modes = 0;
  for (size_t i = 0; i < colours.size(); ++i) {
    const cv::Vec3b c = colours[i];
    const double direct = gmm.LogDensity(cv::Vec3d(c[0], c[1], c[2]));
    if (direct < -40) continue;  // far tails: both are hugely below U; relative error only
    EXPECT_NEAR(lut.at<float>(0, static_cast<int>(i)), direct, bound) << "colour " << c;
    ++near_modes;
  }
  EXPECT_GT(near_modes, 1000);
  // With the table off, LogLikelihood is the direct evaluation.
  const ColorGmm direct_gmm({"cam0", 1}, gmm.Weights(), gmm.Means(), gmm.Covariances(), 0);
  const cv::Mat direct_map = direct_gmm.LogLikelihood(img);
  EXPECT_NEAR(direct_map.at<float>(0, 0), gmm.LogDensity(cv::Vec3d(0, 0, 0)), 1e-3);
}

TEST(ColorGmm, CovarianceFloorBoundsEigenvalues) {
  // A nearly flat colour: every eigenvalue of the trained covariance is >= the floor.
  cv::Mat s(500, 3, CV_32F, cv::Scalar(100));
  ColorGmmOptions options;
  options.components = 1;
  options.covariance_floor = 25;
  const ColorGmm gmm = ColorGmm::Train(s, {"cam0", 1}, options);
  cv::Mat evals;
  cv::eigen(cv::Mat(gmm.Covariances()[0]), evals);
  for (int i = 0; i < 3; ++i) EXPECT_GE(evals.at<double>(i), 25 - 1e-9);
  EXPECT_LT(evals.at<double>(0), 25.5);
}

TEST(ColorGmm, TooFewSamplesIsInputError) {
  EXPECT_THROW(ColorGmm::Train(TwoGaussianSamples(8, 1), {"cam0", 1}, ColorGmmOptions{}), TooFewSamplesError);
}

TEST(ColorGmm, EmptyModelExplainsNothing) {
  const ColorGmm empty;
  EXPECT_EQ(empty.LogDensity({1, 2, 3}), -INFINITY);
  EXPECT_EQ(empty.LogDensityUpperBound(), -INFINITY);
  const cv::Mat map = empty.LogLikelihood(cv::Mat(2, 3, CV_8UC3, cv::Scalar::all(9)));
  EXPECT_EQ(map.at<float>(1, 2), -INFINITY);
}

TEST(ColorGmm, TrainsFromAppearanceFolderOnlyUnderTheMask) {
  testing::TempDir dir;
  const auto cam_dir = dir.path() / "appearance" / "1" / "cam0";
  std::filesystem::create_directories(cam_dir);
  for (int i = 0; i < 2; ++i) {
    // Blue-ish object in a disc, green background elsewhere (never under the mask).
    cv::Mat img(60, 80, CV_8UC3, cv::Scalar(0, 255, 0));
    cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(0));
    cv::circle(mask, {40, 30}, 20, cv::Scalar(255), cv::FILLED);
    cv::Mat noise(60, 80, CV_8UC3);
    cv::RNG(i).fill(noise, cv::RNG::NORMAL, cv::Scalar(200, 60, 40), cv::Scalar(6, 6, 6));
    noise.copyTo(img, mask);
    cv::imwrite((cam_dir / ("img" + std::to_string(i) + ".png")).string(), img);
    cv::imwrite((cam_dir / ("img" + std::to_string(i) + ".mask.png")).string(), mask);
  }
  ColorGmmOptions options;
  options.components = 2;
  const ColorGmm gmm = ColorGmm::TrainFromAppearanceDir(cam_dir, {"cam0", 1}, options);
  for (const cv::Vec3d& m : gmm.Means()) EXPECT_LT(cv::norm(m - cv::Vec3d(200, 60, 40)), 10);
  EXPECT_GT(gmm.LogDensity({200, 60, 40}), gmm.LogDensity({0, 255, 0}) + 50);
  EXPECT_FALSE(gmm.Source().training_source.empty());
  EXPECT_EQ(gmm.Source().options_summary, SummarizeColorGmmOptions(options));

  std::filesystem::remove(cam_dir / "img1.mask.png");
  EXPECT_THROW(ColorGmm::TrainFromAppearanceDir(cam_dir, {"cam0", 1}, options), InputError);
  EXPECT_THROW(ColorGmm::TrainFromAppearanceDir(dir.path() / "nope", {"cam0", 1}, options), InputError);
}

TEST(ColorGmm, SaveLoadRoundTripAndMismatches) {
  testing::TempDir dir;
  const ColorGmm gmm = ColorGmm::Train(TwoGaussianSamples(1000, 3), {"camX", 2, "src", "opts"}, TwoComponents());
  const auto path = dir.path() / "objects" / "2" / "camX.yml.gz";
  gmm.Save(path);
  const ColorGmm loaded = ColorGmm::Load(path, "camX", 2);
  ASSERT_EQ(loaded.Components(), gmm.Components());
  EXPECT_EQ(loaded.Source().training_source, "src");
  EXPECT_EQ(loaded.Source().options_summary, SummarizeColorGmmOptions(TwoComponents()));
  for (const cv::Vec3d& x : {kMeanA, kMeanB, cv::Vec3d(10, 20, 30)})
    EXPECT_NEAR(loaded.LogDensity(x), gmm.LogDensity(x), 1e-9);
  EXPECT_THROW(ColorGmm::Load(path, "camY", 2), InputError);
  EXPECT_THROW(ColorGmm::Load(path, "camX", 3), InputError);
  const auto garbage = dir.path() / "garbage.yml";
  std::ofstream(garbage) << "%YAML:1.0\n---\nformat: obscura_color_gmm\nversion: 1\nweights: 3\n";
  EXPECT_THROW(ColorGmm::Load(garbage), InputError);
  std::ofstream(dir.path() / "broken.yml") << "{{{{ not yaml";
  EXPECT_THROW(ColorGmm::Load(dir.path() / "broken.yml"), InputError);
}

}  // namespace
}  // namespace obscura
