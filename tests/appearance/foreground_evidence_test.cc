// SPDX-License-Identifier: Apache-2.0
/// @file foreground_evidence_test.cc
/// @brief Background subtraction on a synthetic scene: a textured background, a painted square of
///        another colour and sensor noise; with and without a light change, with and without an
///        object colour model.
#include "obscura/appearance/foreground_evidence.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace obscura {
namespace {

constexpr int kW = 160, kH = 120;
const cv::Rect kSquare(50, 30, 40, 40);
const cv::Scalar kSquareColour(230, 30, 120);

struct SyntheticScene {
  cv::Mat background;  // CV_32FC3 noise-free background
  BackgroundModel model;
};

cv::Mat Noisy(const cv::Mat& clean, cv::Vec3f gain, double sigma, cv::RNG& rng) {
  cv::Mat f(clean.size(), CV_32FC3), noise(clean.size(), CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::multiply(clean, cv::Scalar(gain[0], gain[1], gain[2]), f);
  f += noise;
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

SyntheticScene MakeScene() {
  SyntheticScene s;
  cv::Mat tex(kH, kW, CV_8UC3);
  cv::RNG rng(17);
  rng.fill(tex, cv::RNG::UNIFORM, 40, 201);
  cv::GaussianBlur(tex, tex, cv::Size(5, 5), 1.0);  // a smooth-ish texture
  tex.convertTo(s.background, CV_32FC3);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 20; ++i) frames.push_back(Noisy(s.background, {1, 1, 1}, 3.0, rng));
  s.model = LearnBackgroundModel([&](int f) { return frames.at(f); }, {"cam0", "", 0, 19, 1}, {});
  return s;
}

cv::Mat FrameWithSquare(const SyntheticScene& s, cv::Vec3f gain, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat frame = Noisy(s.background, gain, 3.0, rng);
  cv::Mat square(kSquare.size(), CV_8UC3);
  rng.fill(square, cv::RNG::NORMAL, kSquareColour, cv::Scalar::all(3));
  square.copyTo(frame(kSquare));
  return frame;
}

// Fractions of correct signs inside (evidence > 0) and outside (evidence < 0) the square.
std::pair<double, double> SignAccuracy(const cv::Mat& evidence) {
  long in_ok = 0, in_n = 0, out_ok = 0, out_n = 0;
  for (int y = 0; y < evidence.rows; ++y)
    for (int x = 0; x < evidence.cols; ++x) {
      const float e = evidence.at<float>(y, x);
      if (kSquare.contains({x, y})) {
        ++in_n;
        in_ok += e > 0;
      } else {
        ++out_n;
        out_ok += e < 0;
      }
    }
  return {static_cast<double>(in_ok) / in_n, static_cast<double>(out_ok) / out_n};
}

TEST(ForegroundEvidence, PaintedSquareIsForegroundAndRestIsBackground) {
  const SyntheticScene s = MakeScene();
  const cv::Mat ev = ForegroundEvidence(FrameWithSquare(s, {1, 1, 1}, 5), s.model, SilhouetteSensorOptions{});
  ASSERT_EQ(ev.type(), CV_32FC1);
  ASSERT_EQ(ev.size(), cv::Size(kW, kH));
  const auto [inside, outside] = SignAccuracy(ev);
  EXPECT_GT(inside, 0.99);
  EXPECT_GT(outside, 0.99);
}

TEST(ForegroundEvidence, LightChangeIsUndoneByCompensation) {
  const SyntheticScene s = MakeScene();
  const cv::Vec3f gain(1.15f, 0.9f, 1.1f);
  const cv::Mat frame = FrameWithSquare(s, gain, 6);
  ForegroundEvidenceOptions options;
  const ForegroundEvidenceResult with = ComputeForegroundEvidence(frame, s.model, options);
  ASSERT_TRUE(with.compensation.valid);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(with.compensation.gain_bgr[c], gain[c], 0.01 * gain[c]);
  const auto [in_with, out_with] = SignAccuracy(with.evidence);
  EXPECT_GT(in_with, 0.99);
  EXPECT_GT(out_with, 0.99);

  options.compensation.enabled = false;
  const ForegroundEvidenceResult without = ComputeForegroundEvidence(frame, s.model, options);
  EXPECT_FALSE(without.compensation.valid);
  const auto [in_without, out_without] = SignAccuracy(without.evidence);
  EXPECT_LT(out_without, 0.5);  // a 10-15 % light change turns most of the background foreground
  // The brief's convenience form with the estimated gain gives the same map.
  const cv::Mat same = ForegroundEvidence(frame, s.model, options.sensor, &with.compensation);
  EXPECT_LT(cv::norm(same, with.evidence, cv::NORM_INF), 1e-5);
}

TEST(ForegroundEvidence, ObjectColourModelRaisesEvidenceOfItsColoursOnly) {
  const SyntheticScene s = MakeScene();
  const cv::Mat frame = FrameWithSquare(s, {1, 1, 1}, 7);
  cv::Mat samples(2000, 1, CV_8UC3);
  cv::RNG(8).fill(samples, cv::RNG::NORMAL, kSquareColour, cv::Scalar::all(4));
  ColorGmmOptions gmm_options;
  gmm_options.components = 2;
  const ColorGmm gmm = ColorGmm::Train(samples, {"cam0", 1}, gmm_options);
  ForegroundEvidenceOptions options;
  options.compensation.enabled = false;
  const cv::Mat with_u = ComputeForegroundEvidence(frame, s.model, options).evidence;
  const cv::Mat with_gmm = ComputeForegroundEvidence(frame, s.model, options, {&gmm}).evidence;
  // Inside the square the known colour is much likelier than U: evidence increases (it is
  // saturated near log 9 already, so compare the likelihood ratio margin through the mean).
  EXPECT_GE(cv::mean(with_gmm(kSquare))[0], cv::mean(with_u(kSquare))[0] - 1e-6);
  const auto [inside, outside] = SignAccuracy(with_gmm);
  EXPECT_GT(inside, 0.99);
  EXPECT_GT(outside, 0.99);
  // An unknown colour (not the object's, not the background's) stays foreground thanks to U.
  cv::Mat odd = frame.clone();
  odd(kSquare).setTo(cv::Scalar(10, 250, 10));
  const cv::Mat ev_odd = ComputeForegroundEvidence(odd, s.model, options, {&gmm}).evidence;
  EXPECT_GT(SignAccuracy(ev_odd).first, 0.99);

  // Direct check of the mixture at one pixel: L_1 = w_U L_U + (1 - w_U) L_k.
  PixelLikelihoods pl = ComputePixelLikelihoods(frame, s.model, {&gmm}, options.Likelihood());
  const cv::Point p(kSquare.x + 3, kSquare.y + 4);
  const double lk = pl.log_objects[0].at<float>(p), lb = pl.log_background.at<float>(p);
  const double l1 = std::log(0.5 * std::exp(kLogUniformColorDensity) + 0.5 * std::exp(lk));
  cv::Mat b1(1, 1, CV_32FC1, cv::Scalar(lb)), o1(1, 1, CV_32FC1, cv::Scalar(l1));
  EXPECT_NEAR(ForegroundEvidence(pl, options.sensor, 0.5).at<float>(p),
              EvidenceFromLogLikelihoods(b1, o1, options.sensor).at<float>(0), 1e-4);
}

// The object mixture L_1 = w_U L_U + (1 - w_U)/m Σ_k L_k against a per-pixel brute force, over
// likelihood maps that span saturated background, ambiguous and saturated foreground pixels (the
// log-sum-exp is skipped where the evidence saturates anyway), for every fusion rule.
TEST(ForegroundEvidence, ObjectMixtureMatchesBruteForceAcrossSaturation) {
  PixelLikelihoods pl;
  const int n = 400;
  cv::RNG rng(5);
  pl.log_background.create(1, n, CV_32FC1);
  for (int x = 0; x < n; ++x) pl.log_background.at<float>(x) = static_cast<float>(rng.uniform(-80.0, 10.0));
  for (int k = 0; k < 3; ++k) {
    cv::Mat lk(1, n, CV_32FC1);
    for (int x = 0; x < n; ++x) lk.at<float>(x) = static_cast<float>(rng.uniform(-90.0, -5.0));
    pl.log_objects.push_back(lk);
  }
  for (const ViewFusion fusion : {ViewFusion::kIndependent, ViewFusion::kConsistent, ViewFusion::kRobust}) {
    SilhouetteSensorOptions sensor;
    sensor.fusion = fusion;
    const cv::Mat ev = ForegroundEvidence(pl, sensor, 0.3);
    cv::Mat l1(1, n, CV_32FC1);
    for (int x = 0; x < n; ++x) {
      double sum = 0.3 * std::exp(static_cast<double>(pl.log_uniform));
      for (const cv::Mat& lk : pl.log_objects) sum += 0.7 / 3.0 * std::exp(static_cast<double>(lk.at<float>(x)));
      l1.at<float>(x) = static_cast<float>(std::log(sum));
    }
    const cv::Mat reference = EvidenceFromLogLikelihoods(pl.log_background, l1, sensor);
    double max_diff = 0;
    for (int x = 0; x < n; ++x)
      max_diff = std::max(max_diff, static_cast<double>(std::abs(ev.at<float>(x) - reference.at<float>(x))));
    EXPECT_LT(max_diff, 1e-4) << ToString(fusion);
  }
}

TEST(ForegroundEvidenceOptions, CheckRejectsBadUniformWeight) {
  std::string error;
  ForegroundEvidenceOptions o;
  EXPECT_TRUE(o.Check(&error));
  o.uniform_weight = 0;
  EXPECT_FALSE(o.Check(&error));
}

}  // namespace
}  // namespace obscura
