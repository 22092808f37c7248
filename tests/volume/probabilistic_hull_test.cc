// SPDX-License-Identifier: Apache-2.0
/// @file probabilistic_hull_test.cc
/// @brief The probabilistic visual hull on analytic sphere scenes: exact visual hull with binary
///        masks, containment and volume bounds, sparse == dense within tolerance (soft edges, noisy
///        evidence, lens distortion), views that do not see a voxel, and input validation.
#include "obscura/volume/probabilistic_hull.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/options_error.h"
#include "obscura/core/scene.h"
#include "volume/sphere_scene.h"

namespace obscura {
namespace {

using testing::CountViews;
using testing::ForEachVoxel;
using testing::MakeSphereScene;
using testing::RenderSphereMask;
using testing::SphereScene;

std::vector<cv::Mat> Masks(const SphereScene& s, bool soft) {
  std::vector<cv::Mat> masks;
  for (const Camera& c : s.cameras) masks.push_back(RenderSphereMask(c, s.centre_in_world, s.radius_m, soft));
  return masks;
}

std::vector<cv::Mat> Evidence(const std::vector<cv::Mat>& masks, double p_detect = 0.9) {
  SilhouetteSensorOptions sensor;
  sensor.p_detect = p_detect;
  return testing::EvidenceFromMasks(masks, sensor);
}

struct Agreement {
  double iou = 0;            // of the p >= 0.5 sets
  double max_abs_dp = 0;     // over the volume
  long mismatched_inside = 0;
};

Agreement Compare(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, const VolumeSpec& v) {
  Agreement r;
  long inter = 0, uni = 0;
  auto acc_a = a.getConstAccessor();
  auto acc_b = b.getConstAccessor();
  ForEachVoxel(v, [&](const Eigen::Vector3i& ijk) {
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    const float pa = acc_a.getValue(c), pb = acc_b.getValue(c);
    r.max_abs_dp = std::max(r.max_abs_dp, static_cast<double>(std::abs(pa - pb)));
    const bool ia = pa >= 0.5f, ib = pb >= 0.5f;
    inter += ia && ib;
    uni += ia || ib;
    r.mismatched_inside += ia != ib;
  });
  r.iou = uni ? static_cast<double>(inter) / uni : 1.0;
  return r;
}

TEST(ProbabilisticHull, BinaryMasksGiveExactlyTheBruteForceVisualHull) {
  const SphereScene s = MakeSphereScene();
  const auto masks = Masks(s, /*soft=*/false);
  const auto ev = Evidence(masks);
  const int n = static_cast<int>(s.cameras.size());
  // Binary masks give E = +-c, c = log(P_d / (1 - P_d)); logit p = logit prior + (2 k - n) c for a
  // voxel inside k of the n silhouettes. With logit prior = -(n - 1) c the threshold p = 0.5 lies
  // between k = n - 1 (p = sigmoid(-c)) and k = n (p = sigmoid(c)): the classical visual hull.
  const double c = std::log(0.9 / 0.1);
  HullOptions options;
  options.p_object_prior = 1.0 / (1.0 + std::exp((n - 1) * c));
  HullOptions dense_options = options;
  dense_options.dense = true;
  const HullResult sparse = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  const HullResult dense = ComputeProbabilisticHull(s.cameras, ev, s.volume, dense_options);
  auto sa = sparse.p_object->getConstAccessor();
  auto da = dense.p_object->getConstAccessor();
  long hull_voxels = 0, mismatches = 0;
  ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
    int inside, seen;
    CountViews(s.cameras, masks, s.volume, ijk, &inside, &seen);
    ASSERT_EQ(seen, n) << "the test volume must be inside every image";
    const bool in_hull = inside == n;
    hull_voxels += in_hull;
    const openvdb::Coord cc(ijk.x(), ijk.y(), ijk.z());
    mismatches += (sa.getValue(cc) >= 0.5f) != in_hull;
    mismatches += (da.getValue(cc) >= 0.5f) != in_hull;
  });
  EXPECT_GT(hull_voxels, 15000);  // a 0.35 m sphere at 2 cm: ~22,000 voxels, the hull a bit more
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(sparse.p_object->getName(), "p_object_1");
  EXPECT_EQ(sparse.p_object->background(), 0.0f);
  // At 64^3 the fixed cost of VDB's internal nodes dominates memory; compare the leaves.
  EXPECT_LT(sparse.stats.leaf_nodes, dense.stats.leaf_nodes / 2);
}

TEST(ProbabilisticHull, SphereHullContainsTheSphereAndIsWithinTheSteinmetzBound) {
  const SphereScene s = MakeSphereScene();
  const auto masks = Masks(s, false);
  const int n = static_cast<int>(s.cameras.size());
  HullOptions options;
  options.p_object_prior = 1.0 / (1.0 + std::exp((n - 1) * std::log(9.0)));
  const HullResult hull = ComputeProbabilisticHull(s.cameras, Evidence(masks), s.volume, options);
  // Nearest-pixel sampling moves a projection by up to sqrt(2)/2 px: delta metres at the far side.
  const double delta = std::sqrt(0.5) * (s.camera_distance_m + s.radius_m) / s.focal_px;
  auto acc = hull.p_object->getConstAccessor();
  long count = 0, missed = 0;
  ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
    const bool in = acc.getValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z())) >= 0.5f;
    count += in;
    if ((s.volume.VoxelCenter(ijk) - s.centre_in_world).norm() < s.radius_m - delta) missed += !in;
  });
  EXPECT_EQ(missed, 0) << "every voxel well inside the sphere is in its visual hull";
  const double v3 = std::pow(s.volume.voxel_size_m, 3);
  const double volume_m3 = count * v3;
  const double r_in = s.radius_m - delta - std::sqrt(3.0) / 2 * s.volume.voxel_size_m;
  EXPECT_GE(volume_m3, 4.0 / 3.0 * M_PI * std::pow(r_in, 3));
  // The hull is inside the cones of the +-x, +-y, +-z cameras; inside the volume's box (half size
  // 0.64 m) each cone is inside a cylinder of radius (d + 0.64) tan(asin(r'/d)), r' = r + delta; the
  // three orthogonal cylinders intersect in a Steinmetz solid of volume 8 (2 - sqrt 2) rc^3
  // (rc grown by half a voxel diagonal for centre sampling).
  const double d = s.camera_distance_m, r_out = s.radius_m + delta + s.centre_in_world.norm();
  const double rc = (d + 0.64) * r_out / std::sqrt(d * d - r_out * r_out) + std::sqrt(3.0) / 2 * s.volume.voxel_size_m;
  EXPECT_LE(volume_m3, 8.0 * (2.0 - std::sqrt(2.0)) * rc * rc * rc);
}

void ExpectSparseMatchesDense(const std::vector<Camera>& cams, const std::vector<cv::Mat>& ev, const VolumeSpec& vol,
                              HullOptions options, bool expect_exact_set, bool expect_savings = true) {
  options.dense = false;
  const HullResult sparse = ComputeProbabilisticHull(cams, ev, vol, options);
  options.threaded = false;
  const HullResult serial = ComputeProbabilisticHull(cams, ev, vol, options);
  options.dense = true;
  options.threaded = true;
  const HullResult dense = ComputeProbabilisticHull(cams, ev, vol, options);
  const Agreement a = Compare(*sparse.p_object, *dense.p_object, vol);
  EXPECT_GE(a.iou, 0.99);
  EXPECT_LE(a.max_abs_dp, 0.05);
  EXPECT_LE(a.max_abs_dp, std::max(options.max_tile_error_p, options.p_min_stored) + 1e-5);
  if (expect_exact_set) EXPECT_EQ(a.mismatched_inside, 0);
  const Agreement t = Compare(*sparse.p_object, *serial.p_object, vol);
  EXPECT_EQ(t.max_abs_dp, 0.0) << "threaded and serial results must be identical";
  // The point of the sparse path: fewer exact evaluations and fewer leaves (at 64^3 the fixed cost
  // of VDB's internal nodes dominates memUsage, so leaves are the honest measure here).
  if (expect_savings) {
    EXPECT_LT(sparse.stats.voxels_evaluated_per_level.back(), dense.stats.voxels_evaluated_per_level.back() / 2);
    EXPECT_LT(sparse.stats.leaf_nodes, dense.stats.leaf_nodes);
  }
  EXPECT_EQ(dense.stats.active_voxels, vol.VoxelCount());
}

TEST(ProbabilisticHull, SparseMatchesDenseWithSoftEdgedMasks) {
  const SphereScene s = MakeSphereScene();
  ExpectSparseMatchesDense(s.cameras, Evidence(Masks(s, /*soft=*/true)), s.volume, HullOptions(), true);
}

TEST(ProbabilisticHull, SparseMatchesDenseWithNoisyEvidence) {
  const SphereScene s = MakeSphereScene();
  auto ev = Evidence(Masks(s, true));
  cv::RNG rng(42);
  for (cv::Mat& e : ev) {
    cv::Mat noise(e.size(), CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.7);
    e += noise;
  }
  HullOptions options;
  options.p_object_prior = 0.3;
  // Pixel noise makes every footprint non-uniform: correctness only, no savings expected.
  ExpectSparseMatchesDense(s.cameras, ev, s.volume, options, true, /*expect_savings=*/false);
}

TEST(ProbabilisticHull, SparseMatchesDenseWithLensDistortion) {
  SphereScene s = MakeSphereScene();
  for (Camera& c : s.cameras) c.dist << -0.22, 0.06, 0.001, -0.0015, 0.0;
  // The footprint of a distorted cube is only approximately its corners' box: agreement within the
  // tolerance, not necessarily exact.
  ExpectSparseMatchesDense(s.cameras, Evidence(Masks(s, true)), s.volume, HullOptions(), false);
}

TEST(ProbabilisticHull, VoxelsOutsideEveryViewKeepThePrior) {
  // Telephoto cameras see only the middle of a larger volume; one more camera looks away.
  SphereScene s = MakeSphereScene();
  for (Camera& c : s.cameras) c.K(0, 0) = c.K(1, 1) = 600.0;
  s.volume.min_m = Eigen::Vector3d(-1.0, -1.0, -0.4);
  s.volume.max_m = Eigen::Vector3d(1.0, 1.0, 0.4);
  const std::vector<Camera> ring = s.cameras;
  const auto masks = Masks(s, true);
  auto ev = Evidence(masks);
  Camera away = testing::LookAtCamera("away", Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(10, 0, 0), 140, 160, 120);
  s.cameras.push_back(away);
  ev.push_back(cv::Mat(120, 160, CV_32FC1, cv::Scalar(5.0f)));  // strong evidence that must not count
  HullOptions options;
  options.p_object_prior = 0.3;
  options.min_views = 0;  // keep unseen space at the prior (the default empties it, see below)
  const HullResult hull = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  options.dense = true;
  const HullResult dense = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  auto acc = hull.p_object->getConstAccessor();
  long unseen = 0;
  ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
    int inside, seen;
    CountViews(ring, masks, s.volume, ijk, &inside, &seen);
    if (seen == 0) {
      ++unseen;
      ASSERT_NEAR(acc.getValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z())), 0.3f, 1e-5);
    }
  });
  EXPECT_GT(unseen, 10000);
  const Agreement a = Compare(*hull.p_object, *dense.p_object, s.volume);
  EXPECT_EQ(a.mismatched_inside, 0);
  EXPECT_LE(a.max_abs_dp, 0.05);
  EXPECT_GT(hull.stats.active_tiles, 0) << "unseen space at the prior is stored as tiles";
}

void CheckVoxelsSeenByTooFewViewsAreEmpty(bool dense) {
  SphereScene s = MakeSphereScene();
  for (Camera& c : s.cameras) c.K(0, 0) = c.K(1, 1) = 600.0;  // narrow views: partial coverage
  s.volume.min_m = Eigen::Vector3d(-1.0, -1.0, -0.4);
  s.volume.max_m = Eigen::Vector3d(1.0, 1.0, 0.4);
  const auto masks = Masks(s, true);
  const auto ev = Evidence(masks);
  HullOptions all;
  all.p_object_prior = 0.3;
  all.min_views = 0;
  all.dense = dense;
  HullOptions restricted = all;
  restricted.min_views = 3;
  const HullResult a = ComputeProbabilisticHull(s.cameras, ev, s.volume, all);
  const HullResult r = ComputeProbabilisticHull(s.cameras, ev, s.volume, restricted);
  auto acc_a = a.p_object->getConstAccessor();
  auto acc_r = r.p_object->getConstAccessor();
  long few = 0, enough = 0, wrong_few = 0, wrong_enough = 0;
  ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
    int inside, seen;
    CountViews(s.cameras, masks, s.volume, ijk, &inside, &seen);
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    if (seen < 3) {
      ++few;
      wrong_few += acc_r.getValue(c) != 0.0f || acc_r.isValueOn(c);
    } else {
      ++enough;
      wrong_enough += acc_r.getValue(c) != acc_a.getValue(c);
    }
  });
  EXPECT_GT(few, 1000);
  EXPECT_GT(enough, 1000);
  // The reference counts views with Camera::Project on world coordinates, the hull with its
  // index-space projection: a voxel whose projection ties with an image border (these cameras'
  // principal points are pixel corners) may fall on either side. The sparse hull empties those
  // few voxels anyway (their evidence is low); the dense oracle keeps every voxel active, so a
  // handful of ties show (2 in this scene).
  if (dense) {
    EXPECT_LE(wrong_few, few / 10000);
  } else {
    EXPECT_EQ(wrong_few, 0);
  }
  EXPECT_EQ(wrong_enough, 0);
}

TEST(ProbabilisticHull, VoxelsSeenByTooFewViewsAreEmptyAndTheRestUnchanged) { CheckVoxelsSeenByTooFewViewsAreEmpty(false); }

// The dense oracle stores every voxel active; its seen-voxel restriction must still empty the
// voxels seen by too few views (the mask is built by the sparse path in both cases).
TEST(ProbabilisticHull, DenseVoxelsSeenByTooFewViewsAreEmptyAndTheRestUnchanged) {
  CheckVoxelsSeenByTooFewViewsAreEmpty(true);
}

TEST(ProbabilisticHull, ConsistentFusionOfBinaryMasksIsExactlyTheVisualHull) {
  const SphereScene s = MakeSphereScene();
  const auto masks = Masks(s, /*soft=*/false);
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kConsistent;
  std::vector<cv::Mat> ev;
  for (const cv::Mat& m : masks) ev.push_back(EvidenceFromMask(m, sensor));
  HullOptions options;  // uninformative prior 0.5: no view-count-dependent tuning
  options.logit_offset = sensor.PriorLogitOffset();
  for (bool dense : {false, true}) {
    options.dense = dense;
    const HullResult hull = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
    auto acc = hull.p_object->getConstAccessor();
    long in_hull = 0, mismatches = 0;
    ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
      int inside, seen;
      CountViews(s.cameras, masks, s.volume, ijk, &inside, &seen);
      const bool hull_voxel = inside == seen && seen >= 2;
      in_hull += hull_voxel;
      const float p = acc.getValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z()));
      mismatches += (p >= 0.5f) != hull_voxel;
      if (hull_voxel) mismatches += std::abs(p - 0.9f) > (dense ? 1e-5f : 0.026f);  // p = P_d (tiles: within their error)
    });
    EXPECT_GT(in_hull, 15000);
    EXPECT_EQ(mismatches, 0) << (dense ? "dense" : "sparse");
  }
}

// Robust fusion (ViewFusion::kRobust): views whose masks miss the sphere entirely (segmentation
// failures) remove it under consistent fusion; under robust fusion it survives up to k such views,
// k the largest integer with c + k log(ε + (1 - ε) e^{-2c}) > 0 (silhouette_sensor.h), and no voxel
// outside more than k true silhouettes is kept. Sparse and dense alike.
TEST(ProbabilisticHull, RobustFusionSurvivesUpToKViewsThatMissTheObject) {
  const SphereScene s = MakeSphereScene();
  const auto masks = Masks(s, /*soft=*/false);
  const double c = std::log(0.9 / 0.1);
  auto fraction_kept = [&](ViewFusion fusion, double eps, int missing_views, int tolerated, bool dense) {
    SilhouetteSensorOptions sensor;
    sensor.fusion = fusion;
    sensor.p_view_miss = eps;
    std::vector<cv::Mat> ev;
    for (size_t c = 0; c < masks.size(); ++c) {
      const cv::Mat m = static_cast<int>(c) < missing_views ? cv::Mat::zeros(masks[c].size(), CV_8UC1) : masks[c];
      ev.push_back(EvidenceFromMask(m, sensor));
    }
    HullOptions options;
    options.logit_offset = sensor.PriorLogitOffset();
    options.dense = dense;
    const HullResult hull = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
    auto acc = hull.p_object->getConstAccessor();
    long in_hull = 0, kept = 0, outside_kept = 0;
    ForEachVoxel(s.volume, [&](const Eigen::Vector3i& ijk) {
      int inside, seen;
      CountViews(s.cameras, masks, s.volume, ijk, &inside, &seen);
      const bool p_high = acc.getValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z())) >= 0.5f;
      if (inside == seen) {
        ++in_hull;
        kept += p_high;
      } else if (inside < seen - tolerated) {
        outside_kept += p_high;  // outside more true silhouettes than tolerated: never kept
      }
    });
    EXPECT_EQ(outside_kept, 0) << ToString(fusion) << " eps " << eps << " missing " << missing_views;
    return static_cast<double>(kept) / std::max(1L, in_hull);
  };
  for (bool dense : {false, true}) {
    EXPECT_EQ(fraction_kept(ViewFusion::kConsistent, 0.4, 1, 0, dense), 0.0);
    for (const double eps : dense ? std::vector<double>{0.4} : std::vector<double>{0.2, 0.4}) {  // 0.4: default
      int k = 0;
      while (c + (k + 1) * RobustViewTerm(-2 * c, eps) > 0) ++k;
      ASSERT_EQ(k, eps < 0.3 ? 1 : 2);
      for (int missing = 0; missing <= k; ++missing)
        EXPECT_EQ(fraction_kept(ViewFusion::kRobust, eps, missing, k, dense), 1.0) << eps << " " << missing;
      EXPECT_EQ(fraction_kept(ViewFusion::kRobust, eps, k + 1, k, dense), 0.0) << eps;
    }
  }
}

// Evidence of the sphere scene's soft masks plus Gaussian noise (sigma 0.05 in log-odds), so that
// footprints are not uniform.
std::vector<cv::Mat> NoisySoftMaskEvidence(const SphereScene& s, const SilhouetteSensorOptions& sensor, int seed) {
  std::vector<cv::Mat> ev;
  cv::RNG rng(seed);
  for (const cv::Mat& m : Masks(s, /*soft=*/true)) {
    cv::Mat e = EvidenceFromMask(m, sensor), noise(m.size(), CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.05);
    ev.push_back(e + noise);
  }
  return ev;
}

TEST(ProbabilisticHull, LeafCollapseSavesLeavesWithinTheStatedErrorAndKeepsTheHalfSet) {
  // Robust fusion with noisy soft masks: the outer shell's partial leaves (posteriors around
  // p_min_stored) are the ones that collapse to tiles.
  const SphereScene s = MakeSphereScene();
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  const std::vector<cv::Mat> ev = NoisySoftMaskEvidence(s, sensor, /*seed=*/7);
  HullOptions options;
  options.logit_offset = sensor.PriorLogitOffset();
  ASSERT_DOUBLE_EQ(options.LeafTileErrorP(), 0.05);
  const HullResult collapsed = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  options.collapse_leaves = false;
  ASSERT_DOUBLE_EQ(options.LeafTileErrorP(), options.max_tile_error_p);
  const HullResult kept = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  options.dense = true;
  const HullResult dense = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  EXPECT_LT(collapsed.stats.leaf_nodes, kept.stats.leaf_nodes);
  EXPECT_GT(collapsed.stats.active_tiles, kept.stats.active_tiles);
  EXPECT_LT(collapsed.stats.memory_bytes, kept.stats.memory_bytes);
  const Agreement with_dense = Compare(*collapsed.p_object, *dense.p_object, s.volume);
  EXPECT_EQ(with_dense.mismatched_inside, 0);
  EXPECT_LE(with_dense.max_abs_dp, 0.05);
  const Agreement with_kept = Compare(*collapsed.p_object, *kept.p_object, s.volume);
  EXPECT_EQ(with_kept.mismatched_inside, 0) << "collapse never moves a voxel across p = 0.5";
  EXPECT_LE(with_kept.max_abs_dp, 2 * 0.05 + 1e-6);
}

// Voxels that the dense oracle stores (p >= p_min_stored) but `sparse` leaves inactive: a cell
// emptied by a wrong bound shows up here, whatever its posterior.
long StoredByDenseMissingInSparse(const openvdb::FloatGrid& sparse, const openvdb::FloatGrid& dense,
                                  const VolumeSpec& v, double p_min_stored) {
  long missing = 0;
  auto acc_s = sparse.getConstAccessor();
  auto acc_d = dense.getConstAccessor();
  ForEachVoxel(v, [&](const Eigen::Vector3i& ijk) {
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    if (acc_d.getValue(c) >= p_min_stored + 1e-6 && !acc_s.isValueOn(c)) ++missing;
  });
  return missing;
}

TEST(ProbabilisticHull, ParentBoundEmptyCellsMissNoVoxelOfTheDenseOracle) {
  // Robust fusion: every view's term is <= 0, so a child cell is usually emptied by its parent's
  // bounds after a few views (Classify's parent-bound pass). Soft masks with a little noise so that
  // footprints are not uniform and the pass projects views in its own order.
  const SphereScene s = MakeSphereScene();
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  const std::vector<cv::Mat> ev = NoisySoftMaskEvidence(s, sensor, /*seed=*/11);
  HullOptions options;
  options.logit_offset = sensor.PriorLogitOffset();
  // The noise makes most footprints non-uniform: correctness only, no savings expected.
  ExpectSparseMatchesDense(s.cameras, ev, s.volume, options, /*expect_exact_set=*/true, /*expect_savings=*/false);
  const HullResult sparse = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  options.dense = true;
  const HullResult dense = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  EXPECT_EQ(StoredByDenseMissingInSparse(*sparse.p_object, *dense.p_object, s.volume, options.p_min_stored), 0);
  // Deliberately broken variant: one wrongly emptied leaf (the one holding the largest posterior)
  // must be caught by the same check.
  openvdb::FloatGrid::Ptr broken = sparse.p_object->deepCopy();
  openvdb::Coord best;
  float best_p = -1;
  for (auto it = broken->cbeginValueOn(); it; ++it)
    if (it.isVoxelValue() && *it > best_p) {
      best_p = *it;
      best = it.getCoord();
    }
  ASSERT_GE(best_p, 0.5f);
  broken->tree().touchLeaf(best)->setValuesOff();
  EXPECT_GT(StoredByDenseMissingInSparse(*broken, *dense.p_object, s.volume, options.p_min_stored), 0);
}

TEST(ProbabilisticHull, EmptyImagesLeaveTheGridEmptyAfterTheCoarsestLevel) {
  const SphereScene s = MakeSphereScene();
  std::vector<cv::Mat> ev(s.cameras.size(), cv::Mat(120, 160, CV_32FC1, cv::Scalar(-2.0f)));
  const HullResult hull = ComputeProbabilisticHull(s.cameras, ev, s.volume, HullOptions());
  EXPECT_EQ(hull.stats.active_voxels, 0);
  EXPECT_EQ(hull.stats.voxels_evaluated_per_level.back(), 0);  // no finest evaluation at all
  ASSERT_EQ(hull.stats.voxels_evaluated_per_level.size(), hull.stats.level_voxel_size_m.size());
  EXPECT_DOUBLE_EQ(hull.stats.level_voxel_size_m.front(), HullOptions().coarsest_voxel_size_m);
  EXPECT_DOUBLE_EQ(hull.stats.level_voxel_size_m.back(), 0.02);
}

TEST(ProbabilisticHull, CoarsestLevelAtLeafSizeGivesTheSameResult) {
  const SphereScene s = MakeSphereScene();
  const auto ev = Evidence(Masks(s, true));
  HullOptions options;
  const HullResult coarse = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  options.coarsest_voxel_size_m = 0.16;  // levels 16, 8, (4), 2 cm
  const HullResult leaf = ComputeProbabilisticHull(s.cameras, ev, s.volume, options);
  EXPECT_EQ(leaf.stats.voxels_evaluated_per_level.size(), 4u);
  const Agreement a = Compare(*coarse.p_object, *leaf.p_object, s.volume);
  EXPECT_EQ(a.mismatched_inside, 0);
  EXPECT_LE(a.max_abs_dp, 0.05);
}

TEST(ProbabilisticHull, RealDinoSparseRingSparseMatchesDense) {
  // Middlebury dinoSparseRing: 16 real calibrated views with given masks, 0.86 M voxels at 1 mm.
  const std::filesystem::path file =
      std::filesystem::path(OBSCURA_SHARED_DIR) / "data/real/middlebury-dinoSparseRing/contract/scene.yaml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "real data not available: " << file;
  const Scene scene = LoadScene(file);
  ASSERT_TRUE(scene.masks.has_value());
  const FrameSource masks(scene, *scene.masks, "masks", FrameSource::Kind::kMask);
  std::vector<cv::Mat> m;
  for (size_t c = 0; c < scene.cameras.size(); ++c) m.push_back(masks.Read(static_cast<int>(c), scene.frame_range.first));
  const auto ev = Evidence(m);
  HullOptions options;
  options.coarsest_voxel_size_m = 64 * scene.volume.voxel_size_m;
  const HullResult sparse = ComputeProbabilisticHull(scene.cameras, ev, scene.volume, options);
  options.dense = true;
  const HullResult dense = ComputeProbabilisticHull(scene.cameras, ev, scene.volume, options);
  const Agreement a = Compare(*sparse.p_object, *dense.p_object, scene.volume);
  EXPECT_GE(a.iou, 0.99);
  EXPECT_LE(a.max_abs_dp, 0.05);
  EXPECT_GT(sparse.stats.active_voxels, 100000);  // the dino is there
}

// The finite check runs per view in parallel with the view's preparation: NaN, +inf and -inf
// anywhere in a map (here its last pixel) are rejected, naming the camera, threaded or not.
TEST(ProbabilisticHull, NonFiniteEvidenceIsRejectedNamingTheCameraThreadedOrNot) {
  const SphereScene s = MakeSphereScene();
  std::vector<cv::Mat> ev(s.cameras.size(), cv::Mat(120, 160, CV_32FC1, cv::Scalar(-1.0f)));
  const float bad_values[] = {std::nanf(""), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (const bool threaded : {true, false}) {
    HullOptions options;
    options.threaded = threaded;
    EXPECT_NO_THROW(ComputeProbabilisticHull(s.cameras, ev, s.volume, options));
    for (const float bad : bad_values) {
      auto maps = ev;
      maps[2] = ev[2].clone();
      maps[2].at<float>(119, 159) = bad;
      try {
        ComputeProbabilisticHull(s.cameras, maps, s.volume, options);
        ADD_FAILURE() << "expected InputError for " << bad;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("'" + s.cameras[2].name + "'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("NaN or inf"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(ProbabilisticHull, RejectsInconsistentInputsNamingTheCamera) {
  const SphereScene s = MakeSphereScene();
  std::vector<cv::Mat> ev(s.cameras.size(), cv::Mat(120, 160, CV_32FC1, cv::Scalar(0.0f)));
  const HullOptions options;
  std::vector<cv::Mat> fewer(ev.begin(), ev.end() - 1);
  EXPECT_THROW(ComputeProbabilisticHull(s.cameras, fewer, s.volume, options), InputError);
  auto wrong_size = ev;
  wrong_size[3] = cv::Mat(100, 160, CV_32FC1, cv::Scalar(0.0f));
  try {
    ComputeProbabilisticHull(s.cameras, wrong_size, s.volume, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam3"), std::string::npos) << e.what();
  }
  auto nan = ev;
  nan[1] = ev[1].clone();
  nan[1].at<float>(5, 5) = std::nanf("");
  EXPECT_THROW(ComputeProbabilisticHull(s.cameras, nan, s.volume, options), InputError);
  auto wrong_type = ev;
  wrong_type[0] = cv::Mat(120, 160, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(ComputeProbabilisticHull(s.cameras, wrong_type, s.volume, options), InputError);
  HullOptions bad;
  bad.p_object_prior = 1.0;
  EXPECT_THROW(ComputeProbabilisticHull(s.cameras, ev, s.volume, bad), OptionsError);
  std::string error;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("p_object_prior"), std::string::npos);
  EXPECT_TRUE(HullOptions().Check(&error));
}

}  // namespace
}  // namespace obscura
