// SPDX-License-Identifier: Apache-2.0
/// @file refined_inference_test.cc
/// @brief Inter-occlusion on analytic scenes: label precision and ghost removal of the refined
///        inference, and agreement of the buffered inference with its brute-force references.
#include "obscura/multiobject/refined_inference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "multiobject/two_person_fixture.h"
#include "obscura/multiobject/coarse_inference.h"
#include "obscura/multiobject/dominant_voxels.h"
#include "obscura/multiobject/localization.h"
#include "obscura/multiobject/soft_prior.h"

namespace obscura::multiobject {
namespace {

using testing::ArgmaxLabel;
using testing::BuildScene;

std::vector<AnalyticPerson> TwoPeopleSideBySide() {
  AnalyticPerson a, b;
  a.label = 1;
  a.center_xy_m = {-0.28, 0.0};
  a.bgr = cv::Vec3b(40, 40, 200);  // red
  b.label = 2;
  b.center_xy_m = {0.28, 0.05};
  b.bgr = cv::Vec3b(200, 60, 30);  // blue
  return {a, b};
}

/// Metrics as `obscura eval` defines them (include/obscura/eval/evaluate.h), with labels known to
/// match (object index k is person k).
struct Scores {
  double precision = 0;  // labelled voxels (any non-empty label) carrying the true label
  double ghost_m3 = 0;   // labelled voxels farther than 10 cm from every true object voxel
  double recall = 0;     // true voxels labelled with their own label / true voxels
};

/// Distance from p to the nearest person (0 inside).
double DistanceToPersons(const std::vector<AnalyticPerson>& persons, const Eigen::Vector3d& p) {
  double d = 1e9;
  for (const AnalyticPerson& q : persons) {
    const double radial = std::max(0.0, (p.head<2>() - q.center_xy_m).norm() - q.radius_m);
    const double vertical = std::max({0.0, -p.z(), p.z() - q.height_m});
    d = std::min(d, std::hypot(radial, vertical));
  }
  return d;
}

/// Label of a person within `radius` of p, 0 if none.
int NearestPerson(const std::vector<AnalyticPerson>& persons, const Eigen::Vector3d& p, double radius) {
  for (const AnalyticPerson& q : persons)
    if (DistanceToPersons({q}, p) <= radius) return q.label;
  return 0;
}

Scores Score(const testing::SceneInputs& s, const LabelDistributions& p) {
  Scores out;
  long labelled = 0, right = 0, ghost = 0, truth = 0, found = 0;
  for (size_t v = 0; v < s.active.size(); ++v) {
    const int l = ArgmaxLabel(p.Row(v), p.num_labels);
    const Eigen::Vector3d x = s.active.Center(v);
    const int t = TrueLabelAt(s.persons, x);
    truth += t > 0;
    if (l >= 1) {
      ++labelled;
      // At voxel resolution a voxel is right if its label is that of a person it overlaps (its
      // centre within half a voxel of the person): partial-volume voxels on the surface are right.
      right += l == t || (t == 0 && l == NearestPerson(s.persons, x, s.active.voxel_size_m / 2));
      ghost += DistanceToPersons(s.persons, x) > 0.1;
    }
    found += t > 0 && l == t;
  }
  const double vox = std::pow(s.active.voxel_size_m, 3);
  out.precision = labelled ? static_cast<double>(right) / labelled : 0;
  out.ghost_m3 = ghost * vox;
  out.recall = truth ? static_cast<double>(found) / truth : 0;
  return out;
}

TEST(RefinedInference, TwoPeopleSideBySideGetTheirLabelsAndLoseTheGhost) {
  // Eight cameras still leave ghost regions in the single-label hull between and beside the people.
  const testing::SceneInputs s = BuildScene(TwoPeopleSideBySide(), 12, 0.04, 320, 240, 200);
  double hull_ghost_m3 = 0;
  for (size_t v = 0; v < s.active.size(); ++v)
    if (s.hull.Row(v)[1] >= 0.5f && DistanceToPersons(s.persons, s.active.Center(v)) > 0.1)
      hull_ghost_m3 += std::pow(s.active.voxel_size_m, 3);
  ASSERT_GT(hull_ghost_m3, 0.01) << "the scene must have a ghost for the test to mean something";

  const LabelDistributions coarse = ComputeCoarsePosteriors(s.projections, s.terms, s.uniform_priors);
  // Sect. 4.1-4.2: the coarse result is localized, and the locations give the refined prior p(G).
  std::vector<ObjectPriorState> located;
  for (int k = 1; k <= 2; ++k) {
    const Localization loc = LocalizeLabel(s.active, coarse, k, LocalizationOptions{});
    located.push_back({loc.present, loc.xy_m});
  }
  const LabelDistributions priors = ComputeLabelPriors(s.active, located, SoftPriorOptions{});
  const LabelDistributions refined = ComputeRefinedPosteriorsIterated(
      s.cameras, s.active, s.projections, s.terms, coarse, priors, RefinedInferenceOptions{}, {});
  RefinedInferenceOptions one_pass;
  one_pass.passes = 1;
  const Scores first = Score(s, ComputeRefinedPosteriorsIterated(s.cameras, s.active, s.projections, s.terms,
                                                                coarse, priors, one_pass, {}));
  const Scores c = Score(s, coarse), r = Score(s, refined);
  RecordProperty("hull_ghost_m3", std::to_string(hull_ghost_m3));
  RecordProperty("coarse_ghost_m3", std::to_string(c.ghost_m3));
  RecordProperty("refined_ghost_m3", std::to_string(r.ghost_m3));
  std::printf("one refinement pass: precision %.3f recall %.3f ghost %.4f m3\n", first.precision, first.recall,
              first.ghost_m3);
  std::printf("hull ghost %.4f m3, coarse ghost %.4f, refined ghost %.4f; precision coarse %.3f refined %.3f;"
              " recall coarse %.3f refined %.3f\n",
              hull_ghost_m3, c.ghost_m3, r.ghost_m3, c.precision, r.precision, c.recall, r.recall);
  EXPECT_GE(r.precision, 0.95);
  EXPECT_LE(r.ghost_m3, 0.2 * hull_ghost_m3);
  EXPECT_GE(r.recall, 0.7);
}

TEST(RefinedInference, BufferedDominantVoxelsEqualTheBruteForceOnes) {
  const testing::SceneInputs s = BuildScene(TwoPeopleSideBySide(), 4, 0.1, 64, 48, 60);
  const LabelDistributions coarse = ComputeCoarsePosteriors(s.projections, s.terms, s.uniform_priors);
  for (const double p_cap : {1.0, RefinedInferenceOptions{}.dominant_p_max}) {
  DominantBufferOptions dopt;
  dopt.p_cap = p_cap;
  const auto buffers = BuildDominantBuffers(s.cameras, s.active, s.projections, coarse, dopt);
  for (size_t i = 0; i < s.cameras.size(); ++i) {
    const DominantBuffer brute = BuildDominantBufferBruteForce(s.cameras[i], static_cast<int>(i), s.active,
                                                               s.projections, coarse, dopt);
    ASSERT_EQ(brute.entries.size(), buffers[i].entries.size());
    for (size_t e = 0; e < brute.entries.size(); ++e) {
      EXPECT_EQ(brute.entries[e].p, buffers[i].entries[e].p);
      EXPECT_EQ(brute.entries[e].depth_m, buffers[i].entries[e].depth_m);
    }
  }
  const RefinedInferenceOptions ropt;
  const LabelDistributions fast =
      ComputeRefinedPosteriors(s.projections, s.terms, buffers, s.uniform_priors, ropt, s.active.voxel_size_m);
  const LabelDistributions brute = ComputeRefinedPosteriorsBruteForce(
      s.cameras, s.active, s.projections, s.terms, coarse, s.uniform_priors, ropt, dopt);
  ASSERT_EQ(fast.p.size(), brute.p.size());
  for (size_t k = 0; k < fast.p.size(); ++k) EXPECT_NEAR(fast.p[k], brute.p[k], 1e-6);
  }
}

TEST(RefinedInference, RayMarchedReferenceAgreesOnLabels) {
  const testing::SceneInputs s = BuildScene(TwoPeopleSideBySide(), 4, 0.1, 64, 48, 60);
  const LabelDistributions coarse = ComputeCoarsePosteriors(s.projections, s.terms, s.uniform_priors);
  const auto buffers = BuildDominantBuffers(s.cameras, s.active, s.projections, coarse, {});
  const LabelDistributions fast = ComputeRefinedPosteriors(s.projections, s.terms, buffers, s.uniform_priors,
                                                           {}, s.active.voxel_size_m);
  const LabelDistributions march = ComputeRefinedPosteriorsRayMarch(
      s.cameras, s.active, s.projections, s.terms, coarse, s.uniform_priors, {}, {}, 0.05, 8.0);
  long agree = 0;
  for (size_t v = 0; v < s.active.size(); ++v)
    agree += ArgmaxLabel(fast.Row(v), fast.num_labels) == ArgmaxLabel(march.Row(v), march.num_labels);
  EXPECT_GE(static_cast<double>(agree) / s.active.size(), 0.9);
}

TEST(RefinedInference, OccludedViewIsUninformativeAndVisibleViewDecides) {
  // One pixel, labels {∅, 1, 2, U}: object 1's dominant voxel in front of X with P = 0.8.
  const float T[4] = {0.01f, 1.0f, 0.02f, 0.05f};  // the pixel shows object 1's colour
  DominantVoxel d[3] = {{0.99f, 2.0f}, {0.f, 0.f}, {0.f, 0.f}};
  double behind[4] = {0, 0, 0, 0};
  AccumulateViewTerms(d, 4, 3.0f, T, 0.8, 0.05, 0.01, behind);  // X behind object 1
  // Hypotheses 2 and ∅ are explained by the occluder: f = 0.8 T1 + 0.2 T_l.
  EXPECT_NEAR(std::exp(behind[2]), 0.8 * 1.0 + 0.2 * 0.02, 1e-6);
  EXPECT_NEAR(std::exp(behind[0]), 0.8 * 1.0 + 0.2 * 0.01, 1e-6);
  EXPECT_NEAR(std::exp(behind[1]), 1.0, 1e-6);  // label 1 skips itself (eq. 15)
  double front[4] = {0, 0, 0, 0};
  AccumulateViewTerms(d, 4, 1.0f, T, 0.8, 0.05, 0.01, front);  // X in front of object 1
  EXPECT_NEAR(std::exp(front[2]), 0.02, 1e-6);                // X of label 2 would be seen
  EXPECT_NEAR(std::exp(front[0]), 0.8 * 1.0 + 0.2 * 0.01, 1e-6);  // empty X: object 1 behind is seen
}

/// Eqs. (15)-(23) for one view written out directly (the reference of ViewTerms): the dominant
/// voxels kept (p >= p_min, outside the exclusion band), sorted by depth; ∅ walks all of them, a
/// label l walks those in front of X without l itself, then X's own term.
std::vector<double> ReferenceViewTerms(const std::vector<DominantVoxel>& d, float depth, const std::vector<float>& T,
                                       double p_max, double excl, double p_min) {
  const int L = static_cast<int>(T.size());
  std::vector<std::pair<float, int>> line;  // (depth, label)
  for (int k = 1; k < L; ++k)
    if (d[k - 1].p >= p_min && d[k - 1].p > 0.f && std::abs(d[k - 1].depth_m - depth) > excl)
      line.emplace_back(d[k - 1].depth_m, k);
  std::stable_sort(line.begin(), line.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto walk = [&](int skip, bool front_only, int own) {
    double acc = 0, trans = 1;
    for (const auto& [z, k] : line) {
      if (front_only && !(z < depth)) break;
      if (k == skip) continue;
      const double p = std::min<double>(d[k - 1].p, p_max);
      acc += trans * p * T[k];
      trans *= 1.0 - p;
    }
    return acc + trans * T[own];
  };
  std::vector<double> f(L);
  f[0] = walk(-1, false, 0);
  for (int l = 1; l < L; ++l) f[l] = walk(l, true, l);
  return f;
}

TEST(RefinedInference, ViewTermsEqualTheWalkWrittenOutForZeroToFourDominantVoxels) {
  // Random lines with 0..4 dominant voxels of 5 labels (+ U), in front of and behind X, some
  // inside the exclusion band or below p_min: the fast paths (none, one) and the general walk
  // give the reference's terms to rounding.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.f, 1.f);
  const int L = 7;
  int cases_by_count[5] = {0, 0, 0, 0, 0};
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<float> T(L);
    for (float& t : T) t = 0.02f + u01(rng);
    const float depth = 4.f;
    std::vector<DominantVoxel> d(L - 1);
    const int count = trial % 5;
    for (int j = 0; j < count; ++j) {
      const int k = 1 + static_cast<int>(u01(rng) * (L - 1)) % (L - 1);
      d[k - 1].p = trial % 13 == 0 ? 0.005f : u01(rng);
      d[k - 1].depth_m = depth + (u01(rng) - 0.5f) * 2.f;  // front or behind, sometimes within 0.05
    }
    int kept = 0;
    for (const DominantVoxel& e : d) kept += e.p >= 0.01f && e.p > 0.f && std::abs(e.depth_m - depth) > 0.05f;
    ++cases_by_count[std::min(kept, 4)];
    double f[L];
    ViewTerms(d.data(), L, depth, T.data(), 0.95, 0.05, 0.01, f);
    const std::vector<double> ref = ReferenceViewTerms(d, depth, T, 0.95, 0.05, 0.01);
    for (int l = 0; l < L; ++l) ASSERT_NEAR(f[l], ref[l], 1e-12 * ref[l]) << "trial " << trial << " label " << l;
  }
  for (int c = 0; c <= 2; ++c) EXPECT_GT(cases_by_count[c], 200) << c << " dominant voxels";
}

}  // namespace
}  // namespace obscura::multiobject
