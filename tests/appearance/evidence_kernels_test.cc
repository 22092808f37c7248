// SPDX-License-Identifier: Apache-2.0
/// @file evidence_kernels_test.cc
/// @brief The vectorized exp / log and evidence row kernels against double-precision references.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "appearance/evidence_kernels.h"
#include "obscura/appearance/fast_math.h"
#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/appearance/view_miss_estimation.h"

namespace obscura {
namespace {

using namespace appearance_internal;
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(FastMath, ExpAndLogWithinTheirBoundsOverTheWholeRange) {
  double worst_exp = 0, worst_log = 0;
  for (double x = -87.0; x <= 88.0; x += 1.7e-3) {
    const float xf = static_cast<float>(x);
    const double ref = std::exp(static_cast<double>(xf));
    worst_exp = std::max(worst_exp, std::abs(FastExp(xf) - ref) / ref);
  }
  for (float x = 1.2e-38f; x < 3e38f; x *= 1.0007f) {
    const double ref = std::log(static_cast<double>(x));
    worst_log = std::max(worst_log, std::abs(FastLog(x) - ref) / (1.0 + std::abs(ref)));
  }
  EXPECT_LT(worst_exp, 4e-7);
  EXPECT_LT(worst_log, 2e-7);
  EXPECT_EQ(FastExp(-kInf), 0.0f);
  EXPECT_EQ(FastExp(-100.0f), 0.0f);
  EXPECT_TRUE(std::isfinite(FastExp(1000.0f)));
  EXPECT_EQ(FastExp(0.0f), 1.0f);
  EXPECT_EQ(FastLog(1.0f), 0.0f);
  EXPECT_EQ(FastLog(0.0f), -kInf);
  EXPECT_EQ(FastLog(-1.0f), -kInf);
  EXPECT_EQ(FastLog(kInf), kInf);
}

// Reference sensor evidence in double: log(P_d + (1-P_d) e^t) - log((1-P_d) + P_d e^t).
double ReferenceEvidence(double lb, double lo, double pd) {
  if (!std::isfinite(lb) && !std::isfinite(lo)) return 0.0;
  const double sat = std::log(pd / (1 - pd));
  if (!std::isfinite(lb)) return sat;
  if (!std::isfinite(lo)) return -sat;
  const double t = lb - lo;
  if (t > 30) return -sat;
  if (t < -30) return sat;
  return std::log(pd + (1 - pd) * std::exp(t)) - std::log((1 - pd) + pd * std::exp(t));
}

// Log-likelihood pairs sweeping t over [-40, 40] plus the -inf cases.
void SweepInputs(std::vector<float>* lb, std::vector<float>* lo) {
  for (double t = -40; t <= 40; t += 0.013) {
    lb->push_back(static_cast<float>(-9.0 + 0.5 * t));
    lo->push_back(static_cast<float>(-9.0 - 0.5 * t));
  }
  for (float b : {-kInf, -7.0f})
    for (float o : {-kInf, -16.6f}) {
      lb->push_back(b);
      lo->push_back(o);
    }
}

TEST(EvidenceKernels, SensorEvidenceMatchesDoubleReferenceIncludingSaturationAndInfinities) {
  std::vector<float> lb, lo;
  SweepInputs(&lb, &lo);
  const int n = static_cast<int>(lb.size());
  for (double pd : {0.6, 0.9, 0.99}) {
    const float offset = static_cast<float>(std::log(pd / (1 - pd)));
    std::vector<float> out(n);
    EvidenceRow(lb.data(), lo.data(), static_cast<float>(pd), kEvidenceSaturationMargin, offset, out.data(), n);
    double worst = 0;
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(out[i] - (ReferenceEvidence(lb[i], lo[i], pd) - offset)));
    EXPECT_LT(worst, 2e-6) << pd;
    EXPECT_EQ(out[n - 4] + offset, 0.0f);  // both impossible: no evidence
  }
}

TEST(EvidenceKernels, RobustEvidenceWithPerPixelMissMatchesTwoPassReference) {
  std::vector<float> lb, lo;
  SweepInputs(&lb, &lo);
  const int n = static_cast<int>(lb.size());
  std::vector<float> eps(n);
  for (int i = 0; i < n; ++i) eps[i] = 0.02f + 0.78f * static_cast<float>((i * 37) % 101) / 100.0f;
  const double pd = 0.9, c = std::log(pd / (1 - pd));
  std::vector<float> out(n);
  RobustEvidenceRow(lb.data(), lo.data(), eps.data(), static_cast<float>(pd), kEvidenceSaturationMargin, out.data(), n);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double ref = std::log(eps[i] + (1 - eps[i]) * std::exp(ReferenceEvidence(lb[i], lo[i], pd) - c));
    worst = std::max(worst, std::abs(out[i] - ref));
  }
  EXPECT_LT(worst, 2e-6);

  // The public one-pass map equals the independent map followed by RobustEvidenceWithViewMiss.
  cv::Mat mb(1, n, CV_32FC1, lb.data()), mo(1, n, CV_32FC1, lo.data()), me(1, n, CV_32FC1, eps.data());
  SilhouetteSensorOptions independent;
  independent.p_detect = pd;
  independent.fusion = ViewFusion::kIndependent;
  const cv::Mat two_pass = RobustEvidenceWithViewMiss(EvidenceFromLogLikelihoods(mb, mo, independent), me, pd);
  const cv::Mat one_pass = RobustEvidenceFromLogLikelihoods(mb, mo, me, pd);
  EXPECT_LT(cv::norm(two_pass, one_pass, cv::NORM_INF), 2e-6);
}

TEST(EvidenceKernels, ShadowMixtureMatchesLogSumExpAndKeepsSkippedPixelsExact) {
  const float log_keep = std::log1p(-0.05f), log_ps = std::log(0.05f);
  std::vector<float> g, sh;
  for (double a = -60; a <= 0; a += 0.37)
    for (double b = -60; b <= 0; b += 0.53) {
      g.push_back(static_cast<float>(a));
      sh.push_back(static_cast<float>(b));
    }
  g.push_back(-8.0f);
  sh.push_back(-kInf);
  const int n = static_cast<int>(g.size());
  std::vector<float> out = g;
  AddShadowRow(sh.data(), log_keep, log_ps, out.data(), n);
  double worst = 0;
  for (int i = 0; i + 1 < n; ++i) {
    const double a = log_keep + static_cast<double>(g[i]), b = log_ps + static_cast<double>(sh[i]);
    const double ref = std::max(a, b) + std::log1p(std::exp(-std::abs(a - b)));
    worst = std::max(worst, std::abs(out[i] - ref) / (1.0 + std::abs(ref)));
  }
  EXPECT_LT(worst, 4e-7);
  EXPECT_EQ(out[n - 1], log_keep + g[n - 1]);
}

TEST(EvidenceKernels, ObjectMixtureMatchesLogSumExpAndSkipsOnlyWhereSaturated) {
  const int m = 3, n = 4000;
  std::vector<std::vector<float>> objects(m, std::vector<float>(n));
  std::vector<float> lb(n);
  cv::RNG rng(4);
  for (int x = 0; x < n; ++x) {
    for (int k = 0; k < m; ++k) objects[k][x] = x % 97 == k ? -kInf : static_cast<float>(rng.uniform(-60.0, -5.0));
    lb[x] = static_cast<float>(rng.uniform(-30.0, 10.0));
  }
  const float log_wu = std::log(0.5f) - 16.636f, log_wk = std::log(0.5f / m);
  const float skip = kEvidenceSaturationMargin + std::log(static_cast<float>(m + 1));
  std::vector<const float*> src;
  for (auto& o : objects) src.push_back(o.data());
  std::vector<float> scratch(2 * n), out(n);
  MixtureLogForegroundRow(src.data(), m, lb.data(), log_wu, log_wk, skip, scratch.data(), out.data(), n);
  double worst = 0;
  int skipped = 0;
  for (int x = 0; x < n; ++x) {
    double best = log_wu;
    for (int k = 0; k < m; ++k) best = std::max(best, static_cast<double>(log_wk + objects[k][x]));
    double sum = std::exp(log_wu - best);
    for (int k = 0; k < m; ++k) sum += std::exp(log_wk + objects[k][x] - best);
    if (lb[x] - best > skip) {
      ++skipped;
      EXPECT_FLOAT_EQ(out[x], static_cast<float>(best));
      continue;
    }
    worst = std::max(worst, std::abs(out[x] - (best + std::log(sum))) / (1.0 + std::abs(best)));
  }
  EXPECT_LT(worst, 4e-7);
  EXPECT_GT(skipped, 0);
  EXPECT_LT(skipped, n);
}

}  // namespace
}  // namespace obscura
