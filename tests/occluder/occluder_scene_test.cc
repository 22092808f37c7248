// SPDX-License-Identifier: Apache-2.0
/// @file occluder_scene_test.cc
/// @brief The analytic scene: one pillar, one person walking around it, 8 cameras on a ring,
///        exact silhouettes. Occluder recovery (precision / recall of the reliable occluder
///        against the revealed part of the pillar) and occluder-aware dynamic inference.
///
/// Precision is reported twice: "strict" counts a voxel as correct when its cell overlaps the
/// pillar; "within one voxel" when its centre is at most one voxel (4 cm) outside the pillar.
/// Without corroboration (the literal eq. 11 inputs) the pillar recovered from the probabilistic
/// hull is dilated by about one voxel: rays through the hull's overestimate (the >= 5-of-8 region)
/// that end on background give positive evidence in front. Corroborated viewing-line modes remove
/// most of it; what remained (session 6) were free voxels hugging the pillar that only tangent
/// rays carve. Those rays saw the person through them: the map keeps that per view (see-through
/// maxima, session 7) and R discounts such views (docs/occluder.md, "Reliability R"). With the
/// exact dynamic occupancy the strict precision is the model's own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/appearance/view_miss_estimation.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"
#include "obscura/volume/probabilistic_hull.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

using testing::PillarWalk;
using testing::SharedPillarWalk;

OccluderMap AccumulateWalk(const PillarWalk& walk, const std::vector<std::vector<float>>& dynamic,
                           OccluderIntegrator* integrator) {
  OccluderMapOptions options;
  options.resolution_m = walk.scene.volume.voxel_size_m;
  OccluderMap map(options, walk.scene.num_cameras);
  for (size_t f = 0; f < dynamic.size(); ++f)
    integrator->IntegrateLattice(dynamic[f], walk.foreground_share[f], static_cast<int>(f), &map);
  return map;
}

const OccluderIntegrator& Lattice() {
  static const OccluderIntegrator integrator(SharedPillarWalk().scene.cameras,
                                             SharedPillarWalk().scene.volume,
                                             SharedPillarWalk().scene.volume.voxel_size_m);
  return integrator;
}

/// The maps accumulated over the walk from the probabilistic hull and from the exact shape.
const OccluderMap& HullMap() {
  static const OccluderMap map = [] {
    OccluderIntegrator integrator(SharedPillarWalk().scene.cameras, SharedPillarWalk().scene.volume,
                                  SharedPillarWalk().scene.volume.voxel_size_m);
    return AccumulateWalk(SharedPillarWalk(), SharedPillarWalk().hull, &integrator);
  }();
  return map;
}
const OccluderMap& ExactShapeMap() {
  static const OccluderMap map = [] {
    OccluderIntegrator integrator(SharedPillarWalk().scene.cameras, SharedPillarWalk().scene.volume,
                                  SharedPillarWalk().scene.volume.voxel_size_m);
    return AccumulateWalk(SharedPillarWalk(), SharedPillarWalk().exact_occupancy, &integrator);
  }();
  return map;
}

struct RecoveryScore {
  long predicted = 0, revealed = 0;
  double precision_strict = 0, precision_one_voxel = 0, recall = 0;
};

/// Precision / recall of the voxels with p(O) > 0.5 and R > reliability_min (the reliable
/// occluder at the paper's 0.8; reliability_min < 0: the raw occupied map).
RecoveryScore ScoreReliableOccluder(const PillarWalk& walk, const OccluderIntegrator& lattice,
                                    const OccluderMap& map, double reliability_min = 0.8) {
  const testing::PillarScene& scene = walk.scene;
  const double res = scene.volume.voxel_size_m;
  long strict_ok = 0, tolerant_ok = 0, found = 0;
  RecoveryScore score;
  for (long idx = 0; idx < lattice.NumVoxels(); ++idx) {
    const Eigen::Vector3i ijk = lattice.IjkOf(idx);
    const Eigen::Vector3d x = ijk.cast<double>() * res;
    const auto state = map.Find(ijk);
    const bool reliable_occluder =
        state && state->p_occluder > 0.5 && (reliability_min < 0 || state->reliability > reliability_min);
    if (reliable_occluder) {
      ++score.predicted;
      strict_ok += scene.InsidePillar(x, res * std::sqrt(2.0) / 2);  // the cell overlaps the pillar
      tolerant_ok += scene.InsidePillar(x, res);
    }
    if (!scene.InsidePillar(x)) continue;
    // Revealed: at some frame some camera's ray through X hits the person behind X.
    bool revealed = false;
    for (size_t f = 0; f < walk.person.size() && !revealed; ++f)
      for (const Camera& cam : scene.cameras) {
        const Eigen::Vector3d c = cam.CenterInWorld();
        const double t = scene.HitPerson(c, (x - c).normalized(), walk.person[f]);
        if (std::isfinite(t) && t > (x - c).norm()) {
          revealed = true;
          break;
        }
      }
    if (!revealed) continue;
    ++score.revealed;
    found += reliable_occluder;
  }
  if (score.predicted) {
    score.precision_strict = double(strict_ok) / score.predicted;
    score.precision_one_voxel = double(tolerant_ok) / score.predicted;
  }
  if (score.revealed) score.recall = double(found) / score.revealed;
  return score;
}

TEST(OccluderScene, ReliableOccluderFromTheProbabilisticHullRecoversTheRevealedPillar) {
  const PillarWalk& walk = SharedPillarWalk();
  const RecoveryScore s = ScoreReliableOccluder(walk, Lattice(), HullMap());
  std::printf("[occluder scene, probabilistic hull] %ld reliable voxels: precision %.3f strict, "
              "%.3f within one voxel; recall %.3f of %ld revealed pillar voxels\n",
              s.predicted, s.precision_strict, s.precision_one_voxel, s.recall, s.revealed);
  EXPECT_GT(s.revealed, 3000);
  EXPECT_GE(s.recall, 0.7);  // measured 0.896 (session 7; 0.901 without the see-through discount)
  // Measured 0.995 strict / 0.996 within one voxel with corroborated viewing-line modes and the
  // see-through discount of R (session 7; 0.878 / 0.915 without it: a hug of the pillar seen by all
  // 8 views, which tangent rays saw the person through; docs/occluder.md, "Reliability R").
  EXPECT_GE(s.precision_one_voxel, 0.95);
  EXPECT_GE(s.precision_strict, 0.95);
}

TEST(OccluderScene, WithoutCorroborationTheHullSurplusDilatesThePillar) {
  // The paper's literal form (P_Ĝ, P_Ǧ from the hull posterior, which contains the explained view
  // and is a majority vote): rays through the hull surplus that end on background add a shell of
  // false occluder voxels. Corroboration must remove most of it at a similar recall.
  const PillarWalk& walk = SharedPillarWalk();
  OccluderIntegratorOptions literal;
  literal.corroborate = false;
  OccluderIntegrator integrator(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m,
                                literal);
  const OccluderMap map = AccumulateWalk(walk, walk.hull, &integrator);
  const RecoveryScore lit = ScoreReliableOccluder(walk, Lattice(), map);
  const RecoveryScore cor = ScoreReliableOccluder(walk, Lattice(), HullMap());
  const RecoveryScore lit_raw = ScoreReliableOccluder(walk, Lattice(), map, -1);
  const RecoveryScore cor_raw = ScoreReliableOccluder(walk, Lattice(), HullMap(), -1);
  std::printf("[occluder scene, probabilistic hull, literal eq. 11 inputs] %ld reliable voxels: "
              "precision %.3f strict, %.3f within one voxel; recall %.3f\n",
              lit.predicted, lit.precision_strict, lit.precision_one_voxel, lit.recall);
  std::printf("[occluder scene, raw map p > 0.5] literal: %ld voxels, precision %.3f strict, recall %.3f; "
              "corroborated: %ld voxels, precision %.3f strict, recall %.3f\n",
              lit_raw.predicted, lit_raw.precision_strict, lit_raw.recall, cor_raw.predicted,
              cor_raw.precision_strict, cor_raw.recall);
  // The shell is in the accumulated p(O) of the literal map. Session 7: the see-through discount
  // of R (a view that saw the person through a shell voxel no longer confirms it) removes most of
  // it from the *reliable* literal map too (0.701 -> 0.983 strict), so the comparison is on the
  // raw map, where only corroboration acts, and the reliable literal map must not beat the
  // corroborated one.
  EXPECT_LT(lit_raw.precision_strict, cor_raw.precision_strict - 0.08);
  EXPECT_GT(lit_raw.predicted, cor_raw.predicted);
  EXPECT_LE(lit.precision_strict, cor.precision_strict);
  EXPECT_GT(lit.predicted, cor.predicted);
  EXPECT_GE(cor.recall, lit.recall - 0.06);  // measured 0.896 vs 0.947 (session 7)
}

TEST(OccluderScene, ReliableOccluderFromTheExactDynamicShapeIsPrecise) {
  const PillarWalk& walk = SharedPillarWalk();
  const RecoveryScore s = ScoreReliableOccluder(walk, Lattice(), ExactShapeMap());
  std::printf("[occluder scene, exact dynamic shape] %ld reliable voxels: precision %.3f strict, "
              "%.3f within one voxel; recall %.3f of %ld revealed pillar voxels\n",
              s.predicted, s.precision_strict, s.precision_one_voxel, s.recall, s.revealed);
  EXPECT_GE(s.recall, 0.7);               // measured 0.952 (session 7; 0.958 without see-through)
  EXPECT_GE(s.precision_strict, 0.95);     // measured 0.998 (0.904 without see-through)
  EXPECT_GE(s.precision_one_voxel, 0.95);  // measured 0.998 (0.929)
}

// Expected person volume Σ_X p(X) v over voxels within 0.5 m of the person's axis, m^3.
double PersonVolume(const std::vector<float>& p, const OccluderIntegrator& lattice,
                    const Eigen::Vector3d& person) {
  const double res = lattice.lattice().voxel_size_m;
  double sum = 0;
  for (long idx = 0; idx < lattice.NumVoxels(); ++idx) {
    const Eigen::Vector3d x = lattice.IjkOf(idx).cast<double>() * res;
    if ((x - person).head<2>().norm() < 0.5) sum += p[idx];
  }
  return sum * res * res * res;
}

TEST(OcclusionAwareInference, PersonBehindThePillarKeepsItsVolume) {
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  const OccluderIntegrator& integrator = Lattice();
  const OccluderMap& map = HullMap();
  const auto buffers = FrontOccluderBuffer::Build(map, scene.cameras);
  ASSERT_GT(buffers[0].num_cells(), 0);
  const SilhouetteSensorOptions sensor;
  // Directly behind the pillar as seen from camera 0 (cameras sit at angles 2 pi (c + 0.5) / n),
  // and a quarter camera step off that line.
  for (double offset : {0.0, 0.25}) {
    const double a = 2 * M_PI * (offset + 0.5) / scene.num_cameras + M_PI;
    const Eigen::Vector3d person(scene.orbit_radius_m * std::cos(a), scene.orbit_radius_m * std::sin(a), 0);
    std::vector<cv::Mat> occluded, unoccluded;
    for (int i = 0; i < scene.num_cameras; ++i) {
      occluded.push_back(EvidenceFromMask(scene.RenderMask(i, person, true), sensor));
      unoccluded.push_back(EvidenceFromMask(scene.RenderMask(i, person, false), sensor));
    }
    const double v_clear = PersonVolume(testing::DenseHull(scene.cameras, unoccluded, scene.volume),
                                        integrator, person);
    const double v_without = PersonVolume(testing::DenseHull(scene.cameras, occluded, scene.volume),
                                          integrator, person);
    const double v_with = PersonVolume(
        testing::DenseHull(scene.cameras, occluded, scene.volume,
                           [&](int view, int pixel, float depth, float e) {
                             return OcclusionAwareEvidence(e, buffers[view].PFront(pixel, depth));
                           }),
        integrator, person);
    std::printf("[occlusion-aware, offset %.2f] expected person volume: unoccluded %.4f m^3, "
                "without reasoning %.4f (%.1f%%), with reasoning %.4f (%.1f%%)\n", offset, v_clear,
                v_without, 100 * v_without / v_clear, v_with, 100 * v_with / v_clear);
    // Measured: without 83 % / 80 %, with 118 % / 106 % of the unoccluded volume (120 % / 118 % before
    // the see-through discount of session 7). The overshoot is the soft hull's: the silenced view no
    // longer carves the region it cannot see, so there the hull is the majority of 7 views instead of
    // 8 (an oracle pillar map gives 116 % / 105 %). The pipeline's occlusion-aware hull adds the p(O)
    // factor at the voxel and the hidden-view rule (OcclusionAwareHull test below: within 5 %).
    EXPECT_LT(v_without, 0.9 * v_clear) << "the pillar should cut the hull without reasoning";
    EXPECT_GE(v_with, 0.95 * v_clear) << "the hidden part should be kept";
    EXPECT_LE(v_with, 1.25 * v_clear);
  }
}

// Expected person volume of a hull FloatGrid (tiles counted voxel by voxel), same region.
double PersonVolume(const openvdb::FloatGrid& p, const Eigen::Vector3d& person) {
  const double res = p.voxelSize()[0];
  double sum = 0;
  for (auto it = p.cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    for (auto c = box.begin(); c; ++c) {
      const openvdb::Vec3d x = p.indexToWorld(*c);
      if (Eigen::Vector2d(x.x() - person.x(), x.y() - person.y()).norm() < 0.5) sum += *it;
    }
  }
  return sum * res * res * res;
}

/// The person on the orbit `offset` camera steps past the point behind the pillar from camera 0,
/// its silhouettes with and without the pillar as consistent-fusion evidence, the hull options of
/// the occlusion-aware hull tests, and its volume in the unoccluded hull.
struct PersonOnTheOrbit {
  Eigen::Vector3d person;
  std::vector<cv::Mat> occluded, unoccluded;
  HullOptions hull;
  double v_clear = 0;
};

PersonOnTheOrbit PersonAt(const testing::PillarScene& scene, double offset) {
  PersonOnTheOrbit p;
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kConsistent;
  p.hull.coarsest_voxel_size_m = 0.32;
  p.hull.logit_offset = sensor.PriorLogitOffset();
  const double a = 2 * M_PI * (offset + 0.5) / scene.num_cameras + M_PI;
  p.person = Eigen::Vector3d(scene.orbit_radius_m * std::cos(a), scene.orbit_radius_m * std::sin(a), 0);
  for (int i = 0; i < scene.num_cameras; ++i) {
    p.occluded.push_back(EvidenceFromMask(scene.RenderMask(i, p.person, true), sensor));
    p.unoccluded.push_back(EvidenceFromMask(scene.RenderMask(i, p.person, false), sensor));
  }
  p.v_clear = PersonVolume(*ComputeProbabilisticHull(scene.cameras, p.unoccluded, scene.volume, p.hull).p_object,
                           p.person);
  return p;
}

TEST(OcclusionAwareHull, PersonBehindThePillarKeepsItsVolumeWithTheLearnedMap) {
  // The map accumulated over the walk (probabilistic hull input, 24 frames) feeds the hull's Sect. 3.1.6
  // view terms through BuildViewOcclusion; the person stands directly behind the pillar as seen
  // from camera 0, and a quarter camera step off that line.
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  const std::vector<ViewOcclusion> occlusion = BuildViewOcclusion(HullMap(), scene.cameras);
  ASSERT_FALSE(occlusion[0].Empty());
  // Consistent fusion (every view that sees a voxel must explain it): the hull is the visual hull,
  // and a silenced view is exactly "no constraint". (Independent fusion is a majority vote whose
  // overestimate grows when a view is silenced: 117-120 %; robust fusion already tolerates one
  // contradicting view, so with one silenced view it tolerates one of the remaining seven:
  // 137-138 %. docs/occluder.md, "Known limits".)
  for (double offset : {0.0, 0.25}) {
    const PersonOnTheOrbit p = PersonAt(scene, offset);
    const double v_clear = p.v_clear;
    const double v_without =
        PersonVolume(*ComputeProbabilisticHull(scene.cameras, p.occluded, scene.volume, p.hull).p_object, p.person);
    const double v_with = PersonVolume(
        *ComputeProbabilisticHull(scene.cameras, p.occluded, scene.volume, p.hull, occlusion).p_object, p.person);
    std::printf("[occlusion-aware hull, offset %.2f] expected person volume: unoccluded %.4f m^3, "
                "without reasoning %.4f (%.1f%%), with the learned map %.4f (%.1f%%)\n", offset,
                v_clear, v_without, 100 * v_without / v_clear, v_with, 100 * v_with / v_clear);
    EXPECT_LT(v_without, 0.9 * v_clear) << "the pillar should cut the hull without reasoning";
    EXPECT_NEAR(v_with, v_clear, 0.15 * v_clear) << "within 15 % of the unoccluded volume";
  }
}

TEST(OcclusionAwareHull, SoftReliabilityWeightsTheFrontOccluderAndKeepsThePersonBehindThePillar) {
  // soft_reliability: p(Ô) = p(O) (R - 0.8) / 0.2. Same covered pixels and depths as the hard cut,
  // p_front never larger, much smaller on some pixels (voxels just past R = 0.8) but not on all
  // (most pillar voxels have R ~ 1), and on the learned
  // pillar map (R ~ 1 on the pillar) the person behind it still keeps its volume within 15 %.
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  OcclusionPriorOptions soft;
  soft.soft_reliability = true;
  const std::vector<ViewOcclusion> hard_occ = BuildViewOcclusion(HullMap(), scene.cameras);
  const std::vector<ViewOcclusion> soft_occ = BuildViewOcclusion(HullMap(), scene.cameras, soft);
  long smaller = 0, covered = 0;
  for (int i = 0; i < scene.num_cameras; ++i) {
    ASSERT_FALSE(soft_occ[i].Empty());
    for (int pix = 0; pix < soft_occ[i].p_front.rows * soft_occ[i].p_front.cols; ++pix) {
      const float dh = hard_occ[i].front_depth_m.ptr<float>()[pix], ds = soft_occ[i].front_depth_m.ptr<float>()[pix];
      const float ph = hard_occ[i].p_front.ptr<float>()[pix], ps = soft_occ[i].p_front.ptr<float>()[pix];
      ASSERT_EQ(std::isfinite(dh), std::isfinite(ds));
      if (!std::isfinite(dh)) continue;
      ++covered;
      EXPECT_FLOAT_EQ(dh, ds);
      EXPECT_LE(ps, ph + 1e-6f);
      smaller += ps < 0.9f * ph;  // weakened by more than 10 %: R < 0.98 in the first layer
    }
  }
  EXPECT_GT(smaller, 0);
  EXPECT_LT(smaller, covered);
  const PersonOnTheOrbit p = PersonAt(scene, 0.0);  // behind the pillar from camera 0
  const double v_clear = p.v_clear;
  const double v_soft = PersonVolume(
      *ComputeProbabilisticHull(scene.cameras, p.occluded, scene.volume, p.hull, soft_occ).p_object, p.person);
  std::printf("[occlusion-aware hull, soft reliability] person volume %.1f%% of unoccluded; p_front < 0.9 hard on "
              "%ld of %ld covered pixels\n", 100 * v_soft / v_clear, smaller, covered);
  EXPECT_NEAR(v_soft, v_clear, 0.15 * v_clear);
}

/// One orbit with the visible masks as the pipeline sees them: the hull of the masks under `fusion`
/// (adaptive: the masks' miss probabilities per view and region estimated from the walk, robust
/// fusion; consistent: the masks' visual hull), each frame integrated into a new map with the
/// corroboration of the pipeline (adaptive: the hull's ε and the reliable map before the frame).
/// Returns the map and the reliable voxel counts after every frame.
struct MaskWalkMap {
  OccluderMap map;
  std::vector<long> reliable_after;
};

MaskWalkMap AccumulateMaskWalk(bool adaptive) {
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  const int frames = static_cast<int>(walk.person.size());
  SilhouetteSensorOptions independent;
  independent.fusion = ViewFusion::kIndependent;
  std::vector<std::vector<cv::Mat>> evidence(frames);
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < scene.num_cameras; ++i)
      evidence[f].push_back(EvidenceFromMask(scene.RenderMask(i, walk.person[f], /*with_pillar=*/true), independent));
  SilhouetteSensorOptions sensor;
  sensor.fusion = adaptive ? ViewFusion::kRobust : ViewFusion::kConsistent;
  OccluderIntegrator integrator(scene.cameras, scene.volume, scene.volume.voxel_size_m);
  if (adaptive) {
    const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor);
    std::vector<cv::Mat> eps;
    for (int i = 0; i < scene.num_cameras; ++i)
      eps.push_back(ViewMissPixelMap(est.p_view_miss_cells[i], est.cell_size_px,
                                     cv::Size(scene.cameras[i].image_width, scene.cameras[i].image_height)));
    for (int f = 0; f < frames; ++f)
      for (int i = 0; i < scene.num_cameras; ++i) evidence[f][i] = RobustEvidenceWithViewMiss(evidence[f][i], eps[i], 0.9);
    integrator.SetCorroborationViewMiss(eps);
  } else {
    for (auto& views : evidence)
      for (cv::Mat& e : views) e = e - static_cast<float>(sensor.ViewEvidenceOffset());
  }
  HullOptions hull;
  hull.coarsest_voxel_size_m = 0.32;
  hull.logit_offset = sensor.PriorLogitOffset();
  OccluderMapOptions options;
  options.resolution_m = scene.volume.voxel_size_m;
  MaskWalkMap out{OccluderMap(options, scene.num_cameras), {}};
  for (int f = 0; f < frames; ++f) {
    const HullResult h = ComputeProbabilisticHull(scene.cameras, evidence[f], scene.volume, hull);
    if (adaptive) integrator.SetCorroborationOcclusion(BuildViewOcclusion(out.map, scene.cameras));
    integrator.Integrate(*h.p_object, walk.foreground_share[f], f, &out.map);
    out.reliable_after.push_back(out.map.CountVolumes(OccluderThresholds{}).reliable);
  }
  return out;
}

// Issue #20: with the masks cut by the pillar as a sensor (adaptive fusion), the person behind the
// pillar stays in the hull, its vanishing is occlusion evidence, and the reliable occluder grows
// over the walk as the person passes behind the pillar from more views; with the masks' visual
// hull (a veto) the person vanishes wherever the pillar cuts a mask and no reliable occluder arises.
TEST(OccluderGrowth, MasksCutByThePillarGrowAReliableOccluderAsThePersonWalksBehindIt) {
  const PillarWalk& walk = SharedPillarWalk();
  const MaskWalkMap adaptive = AccumulateMaskWalk(/*adaptive=*/true);
  const MaskWalkMap veto = AccumulateMaskWalk(/*adaptive=*/false);
  const RecoveryScore s = ScoreReliableOccluder(walk, Lattice(), adaptive.map);
  const RecoveryScore v = ScoreReliableOccluder(walk, Lattice(), veto.map);
  const size_t n = adaptive.reliable_after.size();
  std::printf("[occluder growth, masks] reliable voxels after 1/3, 2/3, all of the walk: %ld, %ld, %ld; "
              "precision %.3f strict, recall %.3f (masks' visual hull: %ld voxels, recall %.3f)\n",
              adaptive.reliable_after[n / 3 - 1], adaptive.reliable_after[2 * n / 3 - 1], adaptive.reliable_after[n - 1],
              s.precision_strict, s.recall, veto.reliable_after[n - 1], v.recall);
  EXPECT_LT(adaptive.reliable_after[n / 3 - 1], adaptive.reliable_after[2 * n / 3 - 1]);
  EXPECT_LT(adaptive.reliable_after[2 * n / 3 - 1], adaptive.reliable_after[n - 1]);
  EXPECT_GE(s.recall, 0.6);
  EXPECT_GE(s.precision_strict, 0.95);
  EXPECT_LT(v.recall, 0.5 * s.recall);
}

TEST(OcclusionAwareEvidence, ReliableOccluderInFrontSilencesTheView) {
  EXPECT_FLOAT_EQ(OcclusionAwareEvidence(-2.2f, 0.0f), -2.2f);
  EXPECT_NEAR(OcclusionAwareEvidence(-2.2f, 1.0f), 0.0f, 1e-6);
  EXPECT_NEAR(OcclusionAwareEvidence(2.2f, 1.0f), 0.0f, 1e-6);
  // Matches the general Sect. 3.1.6 form when P_fa = 1 - P_d and X is not an occluder.
  OccluderModelOptions model;
  model.p_false_alarm = 1 - model.p_detect;
  const OcclusionPriorOptions prior;
  for (double m : {0.0, 0.3, 1.0})
    for (double q : {0.0, 0.4, 0.95}) {
      const double pd = model.p_detect;
      const double e = std::log((pd * m + (1 - pd) * (1 - m)) / ((1 - pd) * m + pd * (1 - m)));
      const double general = OcclusionAwareLogOdds(model, prior, 0.0, {{m, q}, {m, q}});
      EXPECT_NEAR(general, 2 * OcclusionAwareEvidence(static_cast<float>(e), static_cast<float>(q)), 1e-5);
    }
  // A reliable occluder at X itself makes the dynamic label unlikely there (p(G | O = 1) = P_go).
  EXPECT_LT(OcclusionAwareLogOdds(model, prior, 1.0, {{1.0, 0.0}}), 0.0);
}

}  // namespace
}  // namespace obscura
