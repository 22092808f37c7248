// SPDX-License-Identifier: Apache-2.0
/// @file background_model_test.cc
/// @brief Welford against a two-pass reference, the variance floor, the analytic Gaussian log
///        density, save/load round trip and rejection of bad or foreign files.
#include "obscura/appearance/background_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include "appearance/test_dir.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {

std::vector<cv::Mat> RandomFrames(int n, cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < n; ++i) {
    cv::Mat f(size, CV_8UC3);
    rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    frames.push_back(f);
  }
  return frames;
}

BackgroundModel LearnFrom(const std::vector<cv::Mat>& frames, double floor, std::string camera = "cam0") {
  BackgroundModelOptions options;
  options.variance_floor = floor;
  BackgroundModelSource source{camera, "background/{camera}/{frame:06d}.png", 0,
                               static_cast<int>(frames.size()) - 1, 1};
  return LearnBackgroundModel([&](int f) { return frames.at(f); }, source, options);
}

TEST(BackgroundAccumulator, WelfordMatchesTwoPassOnRandomFrames) {
  const auto frames = RandomFrames(17, cv::Size(13, 7), 42);
  BackgroundAccumulator acc;
  for (const auto& f : frames) acc.Add(f);
  const cv::Mat mean = acc.Mean(), var = acc.Variance();
  ASSERT_EQ(acc.Count(), 17);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (const auto& f : frames) sum += f.at<cv::Vec3b>(y, x)[c];
        const double mu = sum / frames.size();
        double ss = 0;
        for (const auto& f : frames) ss += std::pow(f.at<cv::Vec3b>(y, x)[c] - mu, 2);
        EXPECT_NEAR(mean.at<cv::Vec3f>(y, x)[c], mu, 1e-3);
        EXPECT_NEAR(var.at<cv::Vec3f>(y, x)[c], ss / frames.size(), 1e-2);
      }
}

TEST(BackgroundAccumulator, FrameOfAnotherSizeIsInputError) {
  BackgroundAccumulator acc;
  acc.Add(cv::Mat(4, 5, CV_8UC3, cv::Scalar::all(7)));
  EXPECT_THROW(acc.Add(cv::Mat(5, 5, CV_8UC3, cv::Scalar::all(7))), InputError);
  EXPECT_THROW(acc.Add(cv::Mat(4, 5, CV_8UC1, cv::Scalar::all(7))), InputError);
}

TEST(BackgroundModel, VarianceFloorAppliedToConstantPixels) {
  // Frames identical except pixel (0, 0) channel 2, which alternates 0 / 100 (variance 2500).
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat f(3, 3, CV_8UC3, cv::Scalar(10, 20, 30));
    f.at<cv::Vec3b>(0, 0)[2] = (i % 2) ? 100 : 0;
    frames.push_back(f);
  }
  const BackgroundModel model = LearnFrom(frames, 16.0);
  EXPECT_FLOAT_EQ(model.Variance().at<cv::Vec3f>(1, 1)[0], 16.0f);
  EXPECT_FLOAT_EQ(model.Variance().at<cv::Vec3f>(0, 0)[0], 16.0f);
  EXPECT_NEAR(model.Variance().at<cv::Vec3f>(0, 0)[2], 2500.0f, 1e-2);
  EXPECT_EQ(model.FramesUsed(), 4);
}

TEST(BackgroundModel, LogLikelihoodIsAnalyticGaussianDensity) {
  const auto frames = RandomFrames(9, cv::Size(11, 6), 7);
  const BackgroundModel model = LearnFrom(frames, 4.0);
  cv::Mat probe(6, 11, CV_8UC3);
  cv::RNG(3).fill(probe, cv::RNG::UNIFORM, 0, 256);
  const cv::Vec3f gain(1.1f, 0.95f, 1.0f);
  const cv::Mat ll = model.LogLikelihood(probe, gain);
  ASSERT_EQ(ll.type(), CV_32FC1);
  for (auto [x, y] : {std::pair{0, 0}, std::pair{10, 5}, std::pair{4, 3}, std::pair{7, 1}}) {
    const cv::Vec3b v = probe.at<cv::Vec3b>(y, x);
    const cv::Vec3f mu = model.Mean().at<cv::Vec3f>(y, x);
    const cv::Vec3f var = model.Variance().at<cv::Vec3f>(y, x);
    double expected = 0;  // log Π_c (2π σ²)^(-1/2) exp(-(v - g μ)² / (2σ²))
    for (int c = 0; c < 3; ++c)
      expected += std::log(1.0 / std::sqrt(2 * M_PI * var[c]) *
                           std::exp(-std::pow(v[c] - gain[c] * mu[c], 2) / (2 * var[c])));
    EXPECT_NEAR(ll.at<float>(y, x), expected, 1e-3 * std::max(1.0, std::abs(expected)));
    EXPECT_NEAR(model.LogLikelihoodAt(x, y, v, gain), expected, 1e-6 * std::max(1.0, std::abs(expected)));
  }
}

TEST(BackgroundModel, DensityAtTheMeanBeatsUniformAndFarColourDoesNot) {
  std::vector<cv::Mat> frames(3, cv::Mat(2, 2, CV_8UC3, cv::Scalar(100, 100, 100)));
  const BackgroundModel model = LearnFrom(frames, 16.0);
  const cv::Mat at_mean = model.LogLikelihood(cv::Mat(2, 2, CV_8UC3, cv::Scalar(100, 100, 100)));
  const cv::Mat far = model.LogLikelihood(cv::Mat(2, 2, CV_8UC3, cv::Scalar(160, 100, 100)));
  EXPECT_NEAR(at_mean.at<float>(0, 0), -1.5 * std::log(2 * M_PI * 16), 1e-4);
  EXPECT_GT(at_mean.at<float>(0, 0), kLogUniformColorDensity);
  EXPECT_LT(far.at<float>(0, 0), kLogUniformColorDensity);
  EXPECT_NEAR(kLogUniformColorDensity, std::log(1.0 / (256.0 * 256.0 * 256.0)), 1e-12);
}

TEST(BackgroundModel, TooFewFramesIsInputError) {
  const auto frames = RandomFrames(1, cv::Size(3, 3), 1);
  EXPECT_THROW(LearnFrom(frames, 16.0), InputError);
}

TEST(BackgroundModel, StrideSkipsFrames) {
  const auto frames = RandomFrames(7, cv::Size(3, 2), 5);
  BackgroundModelOptions options;
  options.frame_stride = 3;
  std::vector<int> read;
  const BackgroundModel model = LearnBackgroundModel(
      [&](int f) {
        read.push_back(f);
        return frames.at(f);
      },
      {"cam0", "", 0, 6, 3}, options);
  EXPECT_EQ(read, (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(model.FramesUsed(), 3);
}

TEST(BackgroundModel, SaveLoadRoundTripIsExact) {
  testing::TempDir dir;
  const auto frames = RandomFrames(5, cv::Size(64, 48), 11);
  const BackgroundModel model = LearnFrom(frames, 9.0, "camA");
  const auto path = dir.path() / "bg" / "camA.yml.gz";
  model.Save(path);
  const BackgroundModel loaded = BackgroundModel::Load(path, "camA", cv::Size(64, 48));
  EXPECT_EQ(loaded.Source().camera_name, "camA");
  EXPECT_EQ(loaded.Source().background_pattern, model.Source().background_pattern);
  EXPECT_EQ(loaded.Source().last_frame, 4);
  EXPECT_EQ(loaded.FramesUsed(), 5);
  EXPECT_DOUBLE_EQ(loaded.VarianceFloor(), 9.0);
  EXPECT_EQ(cv::norm(loaded.Mean(), model.Mean(), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.Variance(), model.Variance(), cv::NORM_INF), 0.0);
  // Metadata plus two images, no temporary left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 3);
  EXPECT_TRUE(std::filesystem::exists(BackgroundModel::MeanImagePath(path)));
  EXPECT_TRUE(std::filesystem::exists(BackgroundModel::VarianceImagePath(path)));
}

TEST(BackgroundModel, TornOrMixedFileSetIsInputError) {
  testing::TempDir dir;
  const auto a = dir.path() / "a.yml", b = dir.path() / "b.yml";
  LearnFrom(RandomFrames(3, cv::Size(8, 6), 1), 16.0).Save(a);
  LearnFrom(RandomFrames(3, cv::Size(8, 6), 2), 16.0).Save(b);
  std::filesystem::copy_file(BackgroundModel::MeanImagePath(b), BackgroundModel::MeanImagePath(a),
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_THROW(BackgroundModel::Load(a), InputError);  // checksum of the mean does not match
  std::filesystem::remove(BackgroundModel::VarianceImagePath(b));
  EXPECT_THROW(BackgroundModel::Load(b), InputError);  // image missing
}

TEST(BackgroundModel, LoadRejectsForeignCameraSizeAndGarbage) {
  testing::TempDir dir;
  const BackgroundModel model = LearnFrom(RandomFrames(3, cv::Size(8, 6), 2), 16.0, "camA");
  const auto path = dir.path() / "camA.yml.gz";
  model.Save(path);
  EXPECT_THROW(BackgroundModel::Load(path, "camB"), InputError);
  EXPECT_THROW(BackgroundModel::Load(path, "camA", cv::Size(8, 7)), InputError);
  EXPECT_THROW(BackgroundModel::Load(dir.path() / "missing.yml.gz"), InputError);
  const auto garbage = dir.path() / "garbage.yml";
  std::ofstream(garbage) << "this is: [not, a model\n";
  EXPECT_THROW(BackgroundModel::Load(garbage), InputError);
  const auto other = dir.path() / "other.yml";
  {
    cv::FileStorage fs(other.string(), cv::FileStorage::WRITE);
    fs << "format" << "obscura_background_model" << "version" << 1 << "camera" << "camA"
       << "image_width" << 8 << "image_height" << 6 << "variance_floor" << 16.0 << "mean"
       << cv::Mat(6, 8, CV_32FC3, cv::Scalar::all(1)) << "variance" << cv::Mat(5, 8, CV_32FC3);
  }
  EXPECT_THROW(BackgroundModel::Load(other), InputError);
}

TEST(BackgroundModel, NeighborhoodToleratesOnePixelShiftAndEqualsBruteForceMax) {
  // Background: vertical stripes 8 px wide alternating dark / bright; the live frame is the same
  // image shifted right by one pixel, so every stripe edge is one pixel off.
  cv::Mat stripes(20, 40, CV_8UC3);
  for (int x = 0; x < 40; ++x) stripes.col(x).setTo(cv::Scalar::all((x / 8) % 2 ? 220 : 30));
  const BackgroundModel model = LearnFrom({stripes, stripes, stripes}, 16.0);
  cv::Mat shifted = stripes.clone();
  stripes.colRange(0, 39).copyTo(shifted.colRange(1, 40));
  const cv::Mat strict = model.LogLikelihood(shifted, {1, 1, 1}, 0);
  const cv::Mat tolerant = model.LogLikelihood(shifted, {1, 1, 1}, 1);
  int strict_fg = 0, tolerant_fg = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      strict_fg += strict.at<float>(y, x) < kLogUniformColorDensity;
      tolerant_fg += tolerant.at<float>(y, x) < kLogUniformColorDensity;
      double best = -INFINITY;  // brute force: max over the clamped 3x3 window
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xm = std::clamp(x + dx, 0, 39), ym = std::clamp(y + dy, 0, 19);
          const cv::Vec3f mu = model.Mean().at<cv::Vec3f>(ym, xm);
          const cv::Vec3f var = model.Variance().at<cv::Vec3f>(ym, xm);
          double ll = 0;
          for (int c = 0; c < 3; ++c)
            ll += -0.5 * std::pow(shifted.at<cv::Vec3b>(y, x)[c] - mu[c], 2) / var[c] -
                  0.5 * std::log(2 * M_PI * var[c]);
          best = std::max(best, ll);
        }
      ASSERT_NEAR(tolerant.at<float>(y, x), best, 1e-3 * std::abs(best));
    }
  EXPECT_EQ(strict_fg, 4 * 20);  // the 4 stripe edges inside the image, every row
  EXPECT_EQ(tolerant_fg, 0);
  // Early accept: pixels whose own density reaches the threshold keep it, others search.
  const float accept = kLogUniformColorDensity + 8;
  const cv::Mat early = model.LogLikelihood(shifted, {1, 1, 1}, 1, accept);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      const float own = strict.at<float>(y, x);
      EXPECT_FLOAT_EQ(early.at<float>(y, x), own >= accept ? own : tolerant.at<float>(y, x));
    }
  // A per-pixel offset: +inf on even columns forces the exact search there.
  cv::Mat offset(20, 40, CV_32FC1, cv::Scalar(0));
  for (int x = 0; x < 40; x += 2) offset.col(x).setTo(std::numeric_limits<float>::infinity());
  const cv::Mat mixed = model.LogLikelihood(shifted, {1, 1, 1}, 1, accept, offset);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      EXPECT_FLOAT_EQ(mixed.at<float>(y, x), x % 2 == 0 ? tolerant.at<float>(y, x) : early.at<float>(y, x));
}

TEST(BackgroundModel, WrongFrameSizeForLikelihoodIsInputError) {
  const BackgroundModel model = LearnFrom(RandomFrames(3, cv::Size(8, 6), 2), 16.0);
  EXPECT_THROW(model.LogLikelihood(cv::Mat(6, 9, CV_8UC3)), InputError);
}

}  // namespace
}  // namespace obscura
