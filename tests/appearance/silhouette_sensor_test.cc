// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_sensor_test.cc
/// @brief The mixed pixel term of method part A against its closed form, for masks and for
///        colour log-likelihoods, including its saturation at log(P_d / (1 - P_d)).
#include "obscura/appearance/silhouette_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace obscura {
namespace {

// 𝒫_1 / 𝒫_∅ with 𝒫_l = Σ_S L_S d_l(S), d_l(l) = P_d, d_l(other) = 1 - P_d (two labels).
double ClosedForm(double l_object, double l_background, double pd) {
  return std::log(pd * l_object + (1 - pd) * l_background) -
         std::log((1 - pd) * l_object + pd * l_background);
}

TEST(EvidenceFromMask, MatchesMixedPixelTermAtEveryMaskValue) {
  SilhouetteSensorOptions options;
  options.fusion = ViewFusion::kIndependent;
  options.p_detect = 0.85;
  cv::Mat mask(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) mask.at<uint8_t>(v) = static_cast<uint8_t>(v);
  const cv::Mat ev = EvidenceFromMask(mask, options);
  ASSERT_EQ(ev.type(), CV_32FC1);
  for (int v = 0; v < 256; ++v)
    EXPECT_NEAR(ev.at<float>(v), ClosedForm(v / 255.0, 1 - v / 255.0, 0.85), 1e-5) << v;
  EXPECT_NEAR(ev.at<float>(255), std::log(0.85 / 0.15), 1e-5);
  EXPECT_NEAR(ev.at<float>(0), -std::log(0.85 / 0.15), 1e-5);
}

TEST(EvidenceFromLogLikelihoods, MatchesClosedFormAndSaturates) {
  SilhouetteSensorOptions options;  // P_d = 0.9
  options.fusion = ViewFusion::kIndependent;
  const double lb[] = {-5, -16.6, -40, -3, -700};
  const double lo[] = {-16.6, -5, -16.6, -3, -16.6};
  cv::Mat b(1, 5, CV_32FC1), o(1, 5, CV_32FC1);
  for (int i = 0; i < 5; ++i) {
    b.at<float>(i) = static_cast<float>(lb[i]);
    o.at<float>(i) = static_cast<float>(lo[i]);
  }
  const cv::Mat ev = EvidenceFromLogLikelihoods(b, o, options);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(ev.at<float>(i), ClosedForm(std::exp(lo[i]), std::exp(lb[i]), 0.9), 1e-5) << i;
  EXPECT_NEAR(ev.at<float>(3), 0.0, 1e-6);                  // equal likelihoods: no evidence
  EXPECT_NEAR(ev.at<float>(4), std::log(0.9 / 0.1), 1e-5);  // saturates (exp(-700) underflows)
  for (int i = 0; i < 5; ++i) EXPECT_LE(std::abs(ev.at<float>(i)), std::log(9.0) + 1e-5);
}

TEST(EvidenceFromLogLikelihoods, MinusInfinityIsHandled) {
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat b = (cv::Mat_<float>(1, 3) << -inf, -10, -inf);
  cv::Mat o = (cv::Mat_<float>(1, 3) << -10, -inf, -inf);
  SilhouetteSensorOptions independent;
  independent.fusion = ViewFusion::kIndependent;
  const cv::Mat ev = EvidenceFromLogLikelihoods(b, o, independent);
  EXPECT_NEAR(ev.at<float>(0), std::log(9.0), 1e-5);
  EXPECT_NEAR(ev.at<float>(1), -std::log(9.0), 1e-5);
  EXPECT_EQ(ev.at<float>(2), 0.0f);
}

TEST(SilhouetteSensorOptions, CheckRejectsOutOfRange) {
  std::string error;
  SilhouetteSensorOptions o;
  EXPECT_TRUE(o.Check(&error));
  o.p_detect = 0.5;
  EXPECT_FALSE(o.Check(&error));
  o = {};
  o.p_object_prior = 1.0;
  EXPECT_FALSE(o.Check(&error));
  for (double eps : {0.0, 1.0, -0.1}) {
    o = {};
    o.p_view_miss = eps;
    EXPECT_FALSE(o.Check(&error)) << eps;
  }
}

// Robust fusion: E' = log(ε + (1 - ε) exp(E - c)) of the consistent term, for masks and for
// likelihoods, against the closed form; bounded below by log(ε + (1 - ε) e^{-2c}), 0 at certain
// foreground.
// The report's per-pixel foreground decision (evidence > level) must not depend on the fusion rule:
// a pixel whose object likelihood is a little above the background's is foreground in all three.
TEST(PixelDecisionLevel, SeparatesForegroundFromBackgroundPixelsForEveryFusion) {
  for (ViewFusion fusion : {ViewFusion::kIndependent, ViewFusion::kConsistent, ViewFusion::kRobust}) {
    SilhouetteSensorOptions options;
    options.fusion = fusion;
    const cv::Mat log_bg(1, 2, CV_32FC1, cv::Scalar(-10.0f));
    cv::Mat log_obj(1, 2, CV_32FC1);
    log_obj.at<float>(0, 0) = -9.5f;   // object explains the pixel better: foreground
    log_obj.at<float>(0, 1) = -10.5f;  // background explains it better
    const cv::Mat e = EvidenceFromLogLikelihoods(log_bg, log_obj, options);
    const double level = options.PixelDecisionLevel();
    EXPECT_GT(e.at<float>(0, 0), level) << ToString(fusion);
    EXPECT_LT(e.at<float>(0, 1), level) << ToString(fusion);
  }
  SilhouetteSensorOptions independent;
  EXPECT_EQ(independent.PixelDecisionLevel(), 0.0);
}

TEST(IndependentEvidence, UndoesEveryFusionTransform) {
  const cv::Mat log_bg(1, 5, CV_32FC1, cv::Scalar(-10.0f));
  cv::Mat log_obj(1, 5, CV_32FC1);
  const float deltas[5] = {-3.0f, -0.7f, 0.0f, 0.4f, 2.5f};
  for (int i = 0; i < 5; ++i) log_obj.at<float>(0, i) = -10.0f + deltas[i];
  SilhouetteSensorOptions independent;
  const cv::Mat reference = EvidenceFromLogLikelihoods(log_bg, log_obj, independent);
  for (ViewFusion fusion : {ViewFusion::kConsistent, ViewFusion::kRobust}) {
    SilhouetteSensorOptions options;
    options.fusion = fusion;
    const cv::Mat e = EvidenceFromLogLikelihoods(log_bg, log_obj, options);
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(options.IndependentEvidence(e.at<float>(0, i)), reference.at<float>(0, i), 1e-4)
          << ToString(fusion) << " delta " << deltas[i];
  }
}

TEST(RobustFusion, IsTheOutlierMixtureOfTheConsistentTerm) {
  SilhouetteSensorOptions robust;
  robust.fusion = ViewFusion::kRobust;
  robust.p_view_miss = 0.25;
  const double c = std::log(0.9 / 0.1);
  auto expected = [&](double e_independent) { return std::log(0.25 + 0.75 * std::exp(e_independent - c)); };
  cv::Mat mask(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) mask.at<uint8_t>(v) = static_cast<uint8_t>(v);
  const cv::Mat ev = EvidenceFromMask(mask, robust);
  for (int v = 0; v < 256; ++v)
    EXPECT_NEAR(ev.at<float>(v), expected(ClosedForm(v / 255.0, 1 - v / 255.0, 0.9)), 1e-5) << v;
  EXPECT_NEAR(ev.at<float>(255), 0.0, 1e-6);
  EXPECT_NEAR(ev.at<float>(0), std::log(0.25 + 0.75 / 81.0), 1e-5);
  const double lb[] = {-5, -16.6, -40, -3, -700};
  const double lo[] = {-16.6, -5, -16.6, -3, -16.6};
  cv::Mat b(1, 5, CV_32FC1), o(1, 5, CV_32FC1);
  for (int i = 0; i < 5; ++i) {
    b.at<float>(i) = static_cast<float>(lb[i]);
    o.at<float>(i) = static_cast<float>(lo[i]);
  }
  const cv::Mat el = EvidenceFromLogLikelihoods(b, o, robust);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(el.at<float>(i), expected(ClosedForm(std::exp(lo[i]), std::exp(lb[i]), 0.9)), 1e-5) << i;
  EXPECT_NEAR(el.at<float>(4), 0.0, 1e-6);  // saturated foreground
  EXPECT_DOUBLE_EQ(robust.PriorLogitOffset(), c);
  // One certain "background" view against c: with ε > 1 - P_d the voxel keeps p > 0.5, two such
  // views remove it while ε < 1/3 (the documented range of the default).
  for (double eps : {0.15, 0.2, 0.3}) {
    robust.p_view_miss = eps;
    const double one = RobustViewTerm(-2 * c, eps);
    EXPECT_GT(c + one, 0.0) << eps;
    EXPECT_LT(c + 2 * one, 0.0) << eps;
  }
  ViewFusion f;
  ASSERT_TRUE(ParseViewFusion("robust", &f));
  EXPECT_EQ(f, ViewFusion::kRobust);
  EXPECT_STREQ(ToString(ViewFusion::kRobust), "robust");
}

}  // namespace
}  // namespace obscura
