// SPDX-License-Identifier: Apache-2.0
/// @file localization_test.cc
/// @brief Ground-plane localization of known cylinders, and the shape of the soft prior.
#include "obscura/multiobject/localization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "obscura/multiobject/analytic_scene.h"
#include "obscura/multiobject/soft_prior.h"

namespace obscura::multiobject {
namespace {

/// Active box with label 1 (p = 0.9) inside cylinder a, label 2 (p = 0.8) inside b, ∅ elsewhere.
void CylinderPosteriors(const AnalyticPerson& a, const AnalyticPerson& b, double s, ActiveVoxels* active,
                        LabelDistributions* p) {
  *active = ActiveVoxelsInBox(Eigen::Vector3i(-40, -40, 0), Eigen::Vector3i(40, 40, 45), s);
  p->Resize(active->size(), 4);
  for (size_t v = 0; v < active->size(); ++v) {
    float* r = p->Row(v);
    const Eigen::Vector3d x = active->Center(v);
    if (a.Contains(x)) r[1] = 0.9f, r[0] = 0.1f;
    else if (b.Contains(x)) r[2] = 0.8f, r[0] = 0.2f;
    else r[0] = 1.f;
  }
}

TEST(LocalizeLabel, RecoversCylinderCentresWithinAVoxel) {
  const double s = 0.04;
  AnalyticPerson a, b;
  a.center_xy_m = {0.33, -0.21};
  b.center_xy_m = {-0.62, 0.48};
  b.radius_m = 0.25;
  ActiveVoxels active;
  LabelDistributions p;
  CylinderPosteriors(a, b, s, &active, &p);
  const LocalizationOptions opt;
  const Localization la = LocalizeLabel(active, p, 1, opt), lb = LocalizeLabel(active, p, 2, opt);
  EXPECT_TRUE(la.present);
  EXPECT_TRUE(lb.present);
  EXPECT_LE((la.xy_m - a.center_xy_m).norm(), s);
  EXPECT_LE((lb.xy_m - b.center_xy_m).norm(), s);
  const double va = M_PI * 0.2 * 0.2 * 1.7, vb = M_PI * 0.25 * 0.25 * 1.7;
  EXPECT_NEAR(la.volume_m3, va, 0.1 * va);
  EXPECT_NEAR(lb.volume_m3, vb, 0.1 * vb);
  EXPECT_NEAR(la.z_m, 0.85, 0.05);
  EXPECT_FALSE(LocalizeLabel(active, p, 3, opt).present);  // U: nothing
}

TEST(GroundPlaneMap, IsTheColumnMaximum) {
  ActiveVoxels active = ActiveVoxelsInBox(Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(1, 0, 3), 0.1);
  LabelDistributions p;
  p.Resize(active.size(), 3);
  for (size_t v = 0; v < active.size(); ++v) p.Row(v)[1] = 0.1f * active.ijk[v].z() + 0.01f * active.ijk[v].x();
  const GroundPlaneMap m = ComputeGroundPlaneMap(active, p, 1);
  EXPECT_FLOAT_EQ(m.At(0, 0), 0.3f);
  EXPECT_FLOAT_EQ(m.At(1, 0), 0.31f);
}

TEST(GroundPlaneVolumeMap, IsTheColumnSum) {
  ActiveVoxels active = ActiveVoxelsInBox(Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(1, 0, 3), 0.1);
  LabelDistributions p;
  p.Resize(active.size(), 3);
  for (size_t v = 0; v < active.size(); ++v) p.Row(v)[1] = 0.1f * active.ijk[v].z() + 0.01f * active.ijk[v].x();
  const GroundPlaneMap m = ComputeGroundPlaneVolumeMap(active, p, 1);
  EXPECT_FLOAT_EQ(m.At(0, 0), 0.6f);
  EXPECT_FLOAT_EQ(m.At(1, 0), 0.64f);
}

TEST(LocalizeLabel, StrayVoxelsSpreadOverANeighbourDoNotPullTheWindowAway) {
  // Label 1: a partly labelled person (a 0.3 m square, 10 voxels high, p = 0.9) and, 1 m away,
  // one stray voxel of p = 0.9 in each column of a 0.5 m square (a neighbour in similar clothes).
  // Column maxima favour the larger stray square; the expected volume per column does not.
  const double s = 0.05;
  ActiveVoxels active;
  active.voxel_size_m = s;
  LabelDistributions p;
  p.num_labels = 3;
  auto add = [&](int i, int j, int k, float p1) {
    active.ijk.emplace_back(i, j, k);
    p.p.insert(p.p.end(), {1.f - p1, p1, 0.f});
  };
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 10; k < 20; ++k) add(i, j, k, 0.9f);
  for (int i = 20; i < 30; ++i)
    for (int j = 0; j < 10; ++j) add(i, j, 15, 0.9f);
  LocalizationOptions opt;
  ASSERT_TRUE(opt.column_sum) << "documented default";
  const Localization sum = LocalizeLabel(active, p, 1, opt);
  EXPECT_LE((sum.xy_m - Eigen::Vector2d(2.5 * s, 2.5 * s)).norm(), s);
  opt.column_sum = false;
  const Localization max = LocalizeLabel(active, p, 1, opt);
  EXPECT_GT(max.xy_m.x(), 0.9) << "the paper's column maximum follows the strays";
}

TEST(SoftPrior, CylinderWeightHasTheDocumentedShape) {
  SoftPriorOptions o;
  EXPECT_DOUBLE_EQ(CylinderWeight(0.0, o), o.peak_weight);
  EXPECT_DOUBLE_EQ(CylinderWeight(o.radius_m, o), o.peak_weight);
  EXPECT_NEAR(CylinderWeight(o.radius_m + o.sigma_m, o),
              o.floor_weight + (o.peak_weight - o.floor_weight) * std::exp(-0.5), 1e-12);
  EXPECT_NEAR(CylinderWeight(o.radius_m + 10 * o.sigma_m, o), o.floor_weight, 1e-9);
  for (double d = 0; d < 2.0; d += 0.05) EXPECT_GE(CylinderWeight(d, o), CylinderWeight(d + 0.05, o));
}

TEST(SoftPrior, PriorsSplitTheDynamicMassByTheWeights) {
  SoftPriorOptions o;
  const ActiveVoxels active = ActiveVoxelsInBox(Eigen::Vector3i(-60, 0, 0), Eigen::Vector3i(60, 0, 0), 0.05);
  std::vector<ObjectPriorState> objects = {{true, Eigen::Vector2d(0, 0)}, {false, Eigen::Vector2d(0, 0)}};
  const LabelDistributions p = ComputeLabelPriors(active, objects, o);
  for (size_t v = 0; v < active.size(); ++v) {
    const float* r = p.Row(v);
    EXPECT_NEAR(r[0] + r[1] + r[2] + r[3], 1.0, 1e-6);
    const double d = std::abs(active.Center(v).x());
    const double p_dyn = o.p_dynamic + (o.p_dynamic_inside - o.p_dynamic) * CylinderProfile(d, o);
    EXPECT_NEAR(r[0], 1 - p_dyn, 1e-6);
    if (d <= o.radius_m) EXPECT_NEAR(r[0], 1 - o.p_dynamic_inside, 1e-6);
    if (d > 2.0) EXPECT_NEAR(r[0], 1 - o.p_dynamic, 1e-4);
    const double w1 = CylinderWeight(d, o), sum = w1 + o.unlocalized_weight + o.unknown_weight;
    EXPECT_NEAR(r[1], p_dyn * w1 / sum, 1e-6);
    EXPECT_NEAR(r[2], p_dyn * o.unlocalized_weight / sum, 1e-6);
  }
}

TEST(SoftPriorOptions, RejectsInvalidValues) {
  SoftPriorOptions o;
  std::string err;
  EXPECT_TRUE(o.Check(&err));
  o.floor_weight = 5;  // above the peak
  EXPECT_FALSE(o.Check(&err));
  EXPECT_FALSE(err.empty());
}

}  // namespace
}  // namespace obscura::multiobject
