// SPDX-License-Identifier: Apache-2.0
/// @file occluder_model_test.cc
/// @brief Eqs. (7)-(11) against a brute-force marginalization of the generative model (1)-(9):
///        every configuration of (H, G, O) at X and (Ô, Ĥ, Ĝ, Ǒ, Ȟ, Ǧ, S) per view is enumerated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "obscura/occluder/occluder_model.h"

namespace obscura {
namespace {

struct PixelLikelihood {
  double l_background;  // p(I | S = 0, B), any positive scale
  double l_object;      // p(I | S = 1)
};

// p(S = 1 | first non-empty of (ô, ĝ), (o, g), (ǒ, ǧ)), eq. (7)-(9), written from the text.
double SensorS1(const OccluderModelOptions& m, int oh, int gh, int o, int g, int oc, int gc) {
  int fo = 0, fg = 0;
  if (oh || gh) { fo = oh; fg = gh; }
  else if (o || g) { fo = o; fg = g; }
  else if (oc || gc) { fo = oc; fg = gc; }
  if (!fg) return m.p_false_alarm;   // nothing, or an occluder first (eq. 8)
  return fo ? 0.5 : m.p_detect;      // eq. (9)
}

// p(G = g | H = h, O = o), eqs. (3)-(5).
double PGgivenHO(const OccluderModelOptions& m, int g, int h, int o, double p_dyn) {
  const double p1 = (h == 1 && o == 1) ? m.p_dynamic_given_occluder : p_dyn;
  return g ? p1 : 1 - p1;
}

// Σ over (O', H', G') of one line component: p(O') p(H') p(G' | H', O') f(o', g').
template <typename F>
double SumComponent(const OccluderModelOptions& m, double p_dyn, F f) {
  double s = 0;
  for (int o = 0; o < 2; ++o)
    for (int h = 0; h < 2; ++h)
      for (int g = 0; g < 2; ++g) {
        const double w = (o ? m.p_occluder_prior : 1 - m.p_occluder_prior) *
                         (h ? m.p_correlation : 1 - m.p_correlation) * PGgivenHO(m, g, h, o, p_dyn);
        s += w * f(o, g);
      }
  return s;
}

struct BruteView {
  double p_front, p_back;
  PixelLikelihood pix;
};

// p(O = 1 | I) over several frames by full enumeration of the joint (1).
double BruteForcePosterior(const OccluderModelOptions& m,
                           const std::vector<std::pair<double, std::vector<BruteView>>>& frames) {
  double joint[2];
  for (int o = 0; o < 2; ++o) {
    double prod_t = o ? m.p_occluder_prior : 1 - m.p_occluder_prior;
    for (const auto& [p_here, views] : frames) {
      double sum_hg = 0;
      for (int h = 0; h < 2; ++h)
        for (int g = 0; g < 2; ++g) {
          double w = (h ? m.p_correlation : 1 - m.p_correlation) * PGgivenHO(m, g, h, o, p_here);
          for (const BruteView& v : views) {
            const double term = SumComponent(m, v.p_front, [&](int oh, int gh) {
              return SumComponent(m, v.p_back, [&](int oc, int gc) {
                const double s1 = SensorS1(m, oh, gh, o, g, oc, gc);
                return (1 - s1) * v.pix.l_background + s1 * v.pix.l_object;  // Σ_S, eq. (6)
              });
            });
            w *= term;
          }
          sum_hg += w;
        }
      prod_t *= sum_hg;
    }
    joint[o] = prod_t;
  }
  return joint[1] / (joint[0] + joint[1]);
}

TEST(FrameEvidence, MatchesBruteForceMarginalizationOnRandomViewingLines) {
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    OccluderModelOptions m;
    m.p_occluder_prior = 0.02 + 0.5 * u01(rng);
    m.p_detect = 0.7 + 0.29 * u01(rng);
    m.p_false_alarm = 0.01 + 0.2 * u01(rng);
    m.p_correlation = u01(rng);
    m.p_dynamic_given_occluder = 0.001 + 0.1 * u01(rng);
    const int num_frames = 1 + trial % 3;
    std::vector<std::pair<double, std::vector<BruteView>>> frames;
    double evidence_sum = 0;
    for (int t = 0; t < num_frames; ++t) {
      const int num_views = 1 + (trial + t) % 4;
      std::vector<BruteView> views;
      std::vector<ViewObservation> obs;
      for (int i = 0; i < num_views; ++i) {
        BruteView v{u01(rng), u01(rng), {0.01 + 3 * u01(rng), 0.01 + 3 * u01(rng)}};
        if (u01(rng) < 0.3) v.p_front = 0;
        if (u01(rng) < 0.3) v.p_back = 1;
        views.push_back(v);
        obs.push_back({v.p_front, v.p_back, v.pix.l_object / (v.pix.l_object + v.pix.l_background)});
      }
      const double p_here = u01(rng) < 0.3 ? 0.0 : u01(rng);
      frames.emplace_back(p_here, views);
      evidence_sum += FrameEvidence(m, p_here, obs);
    }
    const double expected = BruteForcePosterior(m, frames);
    const double got = Sigmoid(Logit(m.p_occluder_prior) + evidence_sum);
    ASSERT_NEAR(got, expected, 1e-9 * std::max(1.0, expected)) << "trial " << trial;
  }
}

TEST(PerViewTerm, ScaleOfPixelLikelihoodsCancelsInEvidence) {
  const OccluderModelOptions m;
  const std::vector<ViewObservation> a = {{0.1, 0.9, 0.2}, {0.0, 0.0, 0.7}, {0.5, 0.3, 0.05}};
  const double e = FrameEvidence(m, 0.2, a);
  EXPECT_TRUE(std::isfinite(e));
  // Exact 0 / 1 shares (hard masks) stay finite.
  const std::vector<ViewObservation> hard = {{0.0, 1.0, 0.0}, {0.0, 1.0, 1.0}, {1.0, 0.0, 1.0}};
  EXPECT_TRUE(std::isfinite(FrameEvidence(m, 0.0, hard)));
}

TEST(FrameEvidence, PersonBehindButBackgroundSeenRaisesOccluderBelief) {
  const OccluderModelOptions m;
  // One view: a dynamic object behind X, nothing in front, the pixel shows background.
  EXPECT_GT(FrameEvidence(m, 0.0, {{0.0, 1.0, 0.0}}), 1.0);
  // Same, but the silhouette is seen: X is free space.
  EXPECT_LT(FrameEvidence(m, 0.0, {{0.0, 1.0, 1.0}}), -1.0);
  // Dynamic object in front of X: the view cannot tell (the front component decides, eq. 7).
  EXPECT_NEAR(FrameEvidence(m, 0.0, {{1.0, 1.0, 1.0}}), 0.0, 0.02);
  // X inside the visual hull: the occluder is unlikely there (eq. 5).
  EXPECT_LT(FrameEvidence(m, 1.0, {{0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}}), -1.0);
}

TEST(FrameEvidence, NothingDynamicOnAnyLineGivesOnlyTheBoundedCorrelationTerm) {
  // With P_G = P_Ĝ = P_Ǧ = 0 in every view, eq. (10) reduces to
  // log(1 - P_c P_Go + P_c P_Go Π_i 𝒫_i(1,1)/𝒫_i(0,0)): in [log(1 - P_c P_Go), +small]. The
  // integrator adds nothing there (docs/occluder.md); this bounds what that skips per frame.
  const OccluderModelOptions m;
  const double bound = -std::log(1 - m.p_correlation * m.p_dynamic_given_occluder);
  for (double share : {0.0, 0.02, 0.1}) {
    const std::vector<ViewObservation> empty(9, {0.0, 0.0, share});
    const double e = FrameEvidence(m, 0.0, empty);
    EXPECT_LE(std::abs(e), bound * 1.001) << share;
  }
}

TEST(OccluderModelOptions, RejectsOutOfRangeValues) {
  OccluderModelOptions m;
  std::string error;
  EXPECT_TRUE(m.Check(&error)) << error;
  m.p_occluder_prior = 1.0;
  EXPECT_FALSE(m.Check(&error));
  m = {};
  m.p_detect = 0.01;  // below P_fa
  EXPECT_FALSE(m.Check(&error));
}

TEST(Reliability, ACueSeenByTheInferableMinimumOfViewsNeedsAConfirmingView) {
  // R (eq. 12) from per-view maxima: fully corroborated, unobstructed observations (ρ = P_d) count
  // as 1; views that never observed X (ρ = 0) do not count; fewer than kReliabilityMinViews
  // observing views are divided by the floor, so the inferable minimum of three perfect views is
  // not reliable (R = 3/4 < 0.8) and a fourth confirming view makes it so.
  const double pd = 0.9;
  const uint8_t full = static_cast<uint8_t>(255.0 * pd + 0.5);
  ASSERT_EQ(kReliabilityMinViews, kInferableMinViews + 1);
  for (int observing = 1; observing <= 9; ++observing) {
    std::vector<uint8_t> q(9, 0);
    for (int i = 0; i < observing; ++i) q[(2 * i) % 9] = full;  // any views, not the first ones
    const double r = ReliabilityFromViewMaxima(q.data(), 9, pd);
    const double expected = std::min(1.0, full / (255.0 * pd)) * observing /
                            std::max(observing, kReliabilityMinViews);
    EXPECT_NEAR(r, expected, 1e-12) << observing << " observing views";
    EXPECT_EQ(r > 0.8, observing > kInferableMinViews) << observing << " observing views";
  }
  // Weak views (a person behind X contradicted by one other view: q_-i = 0.65, counting 0.72):
  // a four-view cue stays reliable with one or two of them, not with three.
  const uint8_t weak = static_cast<uint8_t>(255.0 * 0.65 + 0.5);
  const uint8_t two_weak[5] = {full, full, weak, weak, 0};
  EXPECT_GT(ReliabilityFromViewMaxima(two_weak, 5, pd), 0.8);
  const uint8_t three_weak[5] = {full, weak, weak, weak, 0};
  EXPECT_LT(ReliabilityFromViewMaxima(three_weak, 5, pd), 0.8);
}

TEST(Reliability, AViewThatSawThePersonThroughXNoLongerConfirmsIt) {
  // Five views observed X fully corroborated with a person behind it (ρ = P_d). A static
  // occluder is never seen through; a view whose pixel showed the person (m = 1) through X did see
  // X free, and its σ = (1 - P_Ĝ) P_Ǧ m = P_d removes its contribution; m = 1/2 halves it.
  const double pd = 0.9;
  const uint8_t full = static_cast<uint8_t>(255.0 * pd + 0.5);
  const ViewObservation seen_through{0.0, pd, 1.0}, half{0.0, pd, 0.5}, hidden{0.0, pd, 0.0};
  EXPECT_NEAR(SeeThroughTerm(seen_through), pd, 1e-12);
  EXPECT_NEAR(SeeThroughTerm(half), pd / 2, 1e-12);
  EXPECT_EQ(SeeThroughTerm(hidden), 0.0);
  EXPECT_EQ(SeeThroughTerm({1.0, pd, 1.0}), 0.0);  // something in front: X was not observed
  const uint8_t rho[5] = {full, full, full, full, full};
  const uint8_t none[5] = {0, 0, 0, 0, 0};
  const uint8_t one[5] = {full, 0, 0, 0, 0};
  const uint8_t one_half[5] = {static_cast<uint8_t>(255.0 * pd / 2 + 0.5), 0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(ReliabilityFromViewMaxima(rho, none, 5, pd), ReliabilityFromViewMaxima(rho, 5, pd));
  EXPECT_DOUBLE_EQ(ReliabilityFromViewMaxima(rho, nullptr, 5, pd), 1.0);
  EXPECT_NEAR(ReliabilityFromViewMaxima(rho, one, 5, pd), 4.0 / 5.0, 1e-12);  // n_obs stays 5
  EXPECT_LE(ReliabilityFromViewMaxima(rho, one, 5, pd), 0.8);                   // not reliable
  EXPECT_NEAR(ReliabilityFromViewMaxima(rho, one_half, 5, pd), (4.0 + 0.5) / 5.0, 3e-3);
  // Brute force over random maxima: each view's term is min(1, ρ/P_d) (1 - min(1, σ/P_d)),
  // averaged over the views with ρ > 0, at least 4 of them; never above the form without σ.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> q(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    uint8_t r[9], sig[9];
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 9; ++i) {
      r[i] = static_cast<uint8_t>(trial % 3 == 0 && i % 2 ? 0 : q(rng));
      sig[i] = static_cast<uint8_t>(std::min<int>(r[i], q(rng) / 4));
      if (r[i] == 0) continue;
      ++n;
      sum += std::min(1.0, r[i] / (255.0 * pd)) * (1.0 - std::min(1.0, sig[i] / (255.0 * pd)));
    }
    const double expected = sum / std::max(n, kReliabilityMinViews);
    EXPECT_NEAR(ReliabilityFromViewMaxima(r, sig, 9, pd), expected, 1e-12);
    EXPECT_LE(ReliabilityFromViewMaxima(r, sig, 9, pd), ReliabilityFromViewMaxima(r, 9, pd) + 1e-12);
  }
}

}  // namespace
}  // namespace obscura
