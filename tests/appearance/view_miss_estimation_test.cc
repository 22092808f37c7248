// SPDX-License-Identifier: Apache-2.0
/// @file view_miss_estimation_test.cc
/// @brief Per-view miss estimation (view_miss_estimation.h) on analytic sphere scenes: known
///        per-view miss rates are recovered; a person that views miss is kept while a ghost that
///        one view carves is carved; the per-pixel robust evidence equals kRobust for a constant ε.
#include "obscura/appearance/view_miss_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../volume/sphere_scene.h"

namespace obscura {
namespace {

using testing::MakeSphereScene;
using testing::RenderSphereMask;

SilhouetteSensorOptions IndependentSensor() {
  SilhouetteSensorOptions s;
  s.fusion = ViewFusion::kIndependent;
  return s;
}

// Independent-form evidence of the union of spheres (+c inside a silhouette, -c outside).
cv::Mat SphereEvidence(const Camera& cam, const std::vector<Eigen::Vector3d>& centres, double radius) {
  cv::Mat mask(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0));
  for (const auto& c : centres) mask |= RenderSphereMask(cam, c, radius, /*soft=*/false);
  return EvidenceFromMask(mask, IndependentSensor());
}

// One sphere walking a fixed path over `frames` frames; view 0 sees background over its left half
// (u < 80 of 160: a static occluder in front of that image region) whatever is behind it.
struct OccludedWalk {
  std::vector<std::vector<cv::Mat>> evidence;  // [frame][view]
  std::vector<Eigen::Vector3d> centres;        // the sphere's centre per frame
};
OccludedWalk SphereWalkBehindAnOccluderInView0(const std::vector<Camera>& cams, int frames, double radius) {
  OccludedWalk w;
  w.evidence.assign(frames, std::vector<cv::Mat>(cams.size()));
  const cv::Rect occluder(0, 0, 80, 120);  // left half of view 0 (the volume spans u = 42..118)
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d centre(0.4 * std::sin(1.7 * f), 0.4 * std::cos(1.1 * f), 0.4 * std::sin(0.8 * f + 1));
    w.centres.push_back(centre);
    for (size_t i = 0; i < cams.size(); ++i) {
      w.evidence[f][i] = SphereEvidence(cams[i], {centre}, radius);
      if (i == 0) w.evidence[f][i](occluder).setTo(-std::log(9.0f));
    }
  }
  return w;
}

// Fused robust logit of a world point with the per-pixel ε maps (brute force over the views).
double FusedLogit(const std::vector<Camera>& cams, const std::vector<cv::Mat>& evidence,
                  const std::vector<cv::Mat>& eps_pixels, const Eigen::Vector3d& p) {
  const double c = std::log(9.0);
  double logit = c;  // p(G) = 0.5, plus c once (kRobust)
  for (size_t i = 0; i < cams.size(); ++i) {
    Eigen::Vector2d px;
    if (!cams[i].Project(p, &px)) continue;
    const int u = static_cast<int>(std::floor(px.x() + 0.5)), v = static_cast<int>(std::floor(px.y() + 0.5));
    if (u < 0 || v < 0 || u >= evidence[i].cols || v >= evidence[i].rows) continue;
    logit += RobustEvidenceWithViewMiss(evidence[i], eps_pixels[i], 0.9).at<float>(v, u);
  }
  return logit;
}

// One sphere per frame at deterministic positions; view i loses the whole silhouette in a fixed
// fraction m_i of the frames. Under the model (a missing view sees background, and the P_d = 0.9
// sensor itself errs with 1 - P_d) m_i = (1 - P_d) + (2 P_d - 1) ε_i, so ε_i = (m_i - 0.1) / 0.8.
TEST(ViewMissEstimation, RecoversKnownPerViewMissRatesAndKeepsMissedPeople) {
  const auto scene = MakeSphereScene();
  const int n = static_cast<int>(scene.cameras.size()), frames = 20;
  const std::vector<int> missed_frames = {4, 6, 8, 2, 4, 6, 8, 2};  // m_i = 0.2, 0.3, 0.4, 0.1, ...
  const std::vector<int> strides = {3, 7, 9, 11, 13, 17, 19, 21};   // coprime with 20
  std::vector<std::vector<cv::Mat>> evidence(frames, std::vector<cv::Mat>(n));
  const double radius = 0.3;  // large against the 2 cm samples: few voxels on the silhouette rims
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d centre(0.2 * std::sin(1.3 * f), 0.2 * std::cos(0.7 * f + 1), 0.2 * std::sin(0.9 * f + 2));
    for (int i = 0; i < n; ++i) {
      // View i misses frames f with (f * stride_i + 3 i) mod 20 < missed_i: spread, different per view.
      const bool missed = ((f * strides[i] + 3 * i) % frames) < missed_frames[i];
      evidence[f][i] = missed ? SphereEvidence(scene.cameras[i], {}, radius)
                              : SphereEvidence(scene.cameras[i], {centre}, radius);
    }
  }
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  ViewMissEstimationOptions options;
  options.cell_size_px = 1000;  // one cell per view: the rates are per view here
  options.sample_spacing_m = 0.025;
  const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, options);
  // Tolerance 0.15, and only upwards beyond 0.06: voxels of the visual hull's rim (inside most
  // silhouettes of the sphere, outside one) look to the voxel model exactly like a miss of that
  // view, which raises ε by up to ~0.15 in this 8-view scene (the reprojection check below, not
  // EM, is what separates the two).
  std::vector<double> mean_by_level(5, 0.0), count_by_level(5, 0.0);
  for (int i = 0; i < n; ++i) {
    const double truth = std::max((missed_frames[i] / double(frames) - 0.1) / 0.8, options.min_p_view_miss);
    EXPECT_GT(est.p_view_miss_em[i], truth - 0.06) << "view " << i;
    EXPECT_LT(est.p_view_miss_em[i], truth + 0.15) << "view " << i;
    mean_by_level[missed_frames[i] / 2] += est.p_view_miss_em[i];
    count_by_level[missed_frames[i] / 2] += 1;
  }
  for (int level = 2; level <= 4; ++level)  // a view that misses more often gets a larger ε
    EXPECT_GT(mean_by_level[level] / count_by_level[level], mean_by_level[level - 1] / count_by_level[level - 1]);
  // Keeping the voxels that some views miss explains the other views' silhouettes: full scale.
  EXPECT_DOUBLE_EQ(est.scale, 1.0);
  ASSERT_EQ(est.scale_scores.size(), 5u);
  EXPECT_GT(est.scale_scores.back(), est.scale_scores.front());
}

// Two spheres seen from +x, +y and from the top: from the two side views their cones also meet at
// two empty places (ghosts inside 2 of 3 silhouettes); the top view sees background there. A view
// that misses the person and a view that carves a ghost look the same to the voxel model; the
// reprojection check tells them apart: the ghost explains no pixel, so the estimate is scaled to
// consistent fusion and the ghost is carved while both spheres stay.
TEST(ViewMissEstimation, CarvesAGhostThatOnlyOneViewContradicts) {
  auto scene = MakeSphereScene();
  std::vector<Camera> cams = {scene.cameras[0], scene.cameras[2], scene.cameras[4]};  // +x, +y, +z
  const double radius = 0.14;
  std::vector<std::vector<cv::Mat>> evidence;
  std::vector<std::vector<Eigen::Vector3d>> people;
  for (int f = 0; f < 6; ++f) {
    const Eigen::Vector3d jitter(0.02 * std::sin(f), 0.02 * std::cos(f), 0.05 * std::sin(2.0 * f));
    people.push_back({Eigen::Vector3d(0.28, -0.28, 0) + jitter, Eigen::Vector3d(-0.28, 0.28, 0) + jitter});
    std::vector<cv::Mat> views;
    for (const Camera& cam : cams) views.push_back(SphereEvidence(cam, people.back(), radius));
    evidence.push_back(views);
  }
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  const ViewMissEstimate est = EstimateViewMiss(cams, scene.volume, evidence, sensor);
  EXPECT_DOUBLE_EQ(est.scale, 0.0);
  EXPECT_GT(est.p_view_miss_em[2], 0.2);  // the voxel model alone blames the top view
  std::vector<cv::Mat> eps(cams.size());
  for (size_t i = 0; i < cams.size(); ++i)
    eps[i] = ViewMissPixelMap(est.p_view_miss_cells[i], est.cell_size_px, cv::Size(cams[i].image_width, cams[i].image_height));
  for (size_t f = 0; f < evidence.size(); ++f) {
    const Eigen::Vector3d a = people[f][0], b = people[f][1];
    EXPECT_GT(FusedLogit(cams, evidence[f], eps, a), 0.0) << f;
    EXPECT_GT(FusedLogit(cams, evidence[f], eps, b), 0.0) << f;
    const Eigen::Vector3d ghost1(b.x(), a.y(), a.z()), ghost2(a.x(), b.y(), a.z());  // cone crossings
    EXPECT_LT(FusedLogit(cams, evidence[f], eps, ghost1), 0.0) << f;
    EXPECT_LT(FusedLogit(cams, evidence[f], eps, ghost2), 0.0) << f;
  }
}

// A view that misses a person only inside one image region (an occluder in front of it) gets a
// larger ε there than elsewhere, and the person behind the occluder is kept.
TEST(ViewMissEstimation, PerRegionRatesKeepPeopleBehindAnOccluderOnly) {
  const auto scene = MakeSphereScene();
  const int n = static_cast<int>(scene.cameras.size()), frames = 30;
  const OccludedWalk walk = SphereWalkBehindAnOccluderInView0(scene.cameras, frames, /*radius=*/0.12);
  const std::vector<std::vector<cv::Mat>>& evidence = walk.evidence;
  const std::vector<Eigen::Vector3d>& centres = walk.centres;
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  ViewMissEstimationOptions options;
  options.cell_size_px = 40;
  const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, options);
  EXPECT_DOUBLE_EQ(est.scale, 1.0);
  const cv::Mat eps0 = ViewMissPixelMap(est.p_view_miss_cells[0], est.cell_size_px, cv::Size(160, 120));
  EXPECT_GT(eps0.at<float>(60, 66), 0.5);   // behind the occluder
  EXPECT_GT(eps0.at<float>(60, 66), eps0.at<float>(60, 94) + 0.2);  // vs the clear region
  std::vector<cv::Mat> eps(n);
  for (int i = 0; i < n; ++i) eps[i] = ViewMissPixelMap(est.p_view_miss_cells[i], est.cell_size_px, cv::Size(160, 120));
  int kept = 0, behind = 0;
  for (int f = 0; f < frames; ++f) {
    Eigen::Vector2d px;
    ASSERT_TRUE(scene.cameras[0].Project(centres[f], &px));
    const double logit = FusedLogit(scene.cameras, evidence[f], eps, centres[f]);
    if (px.x() < 68) ++behind, kept += logit > 0;
  }
  ASSERT_GT(behind, 3);
  EXPECT_EQ(kept, behind);
}

// Known occluder maps (view_occlusion.h form) covering `region` of a view: an occluder at camera
// depth `depth_m` with p(Ô) = p; nothing elsewhere.
KnownOcclusionMaps KnownOccluder(const Camera& cam, const cv::Rect& region, double depth_m, double p) {
  KnownOcclusionMaps k;
  k.front_depth_m = cv::Mat(cam.image_height, cam.image_width, CV_32FC1, cv::Scalar(INFINITY));
  k.p_front = cv::Mat(cam.image_height, cam.image_width, CV_32FC1, cv::Scalar(0));
  k.front_depth_m(region).setTo(depth_m);
  k.p_front(region).setTo(p);
  return k;
}

TEST(ViewMissEstimation, HiddenProbabilityIsThatOfTheFrontOccluderBehindItOnly) {
  const auto scene = MakeSphereScene();
  const Camera& cam = scene.cameras[0];  // at +3 m on x, looking at the origin
  const KnownOcclusionMaps k = KnownOccluder(cam, cv::Rect(0, 0, 160, 120), 2.0, 0.9);
  Eigen::Vector2d px;
  const Eigen::Vector3d behind(0, 0, 0), in_front(1.5, 0, 0);  // depths 3 m and 1.5 m
  ASSERT_TRUE(cam.Project(behind, &px));
  EXPECT_NEAR(k.HiddenProbability(cam, behind, 80, 60), 0.9, 1e-6);
  EXPECT_EQ(k.HiddenProbability(cam, in_front, 80, 60), 0.0);
  EXPECT_EQ(k.HiddenProbability(cam, behind, 200, 60), 0.0);  // outside the image
  EXPECT_EQ(KnownOcclusionMaps{}.HiddenProbability(cam, behind, 80, 60), 0.0);
}

// One person moving through the volume; view 0 loses it in the left half of its image behind an
// occluder that the map knows (at 1.5 m from the camera, in front of the whole volume), view 2 in
// the left half of its image behind an occluder that the map does not know. With the known maps
// only view 2's ε rises there; view 0's miss is explained and leaves its ε as low as in its clear
// half. Without them (the control) both rise. The person behind both occluders is kept.
TEST(ViewMissEstimation, AKnownOccluderExplainsItsMissesAndAnUnknownOneRaisesEpsilon) {
  const auto scene = MakeSphereScene();
  const int n = static_cast<int>(scene.cameras.size()), frames = 30;
  const double radius = 0.12;
  const cv::Rect left(0, 0, 80, 120);  // the volume spans u = 42..118 in every view
  const int known_view = 0, unknown_view = 2;
  std::vector<std::vector<cv::Mat>> evidence(frames, std::vector<cv::Mat>(n));
  std::vector<Eigen::Vector3d> centres;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d centre(0.4 * std::sin(1.7 * f), 0.4 * std::cos(1.1 * f), 0.4 * std::sin(0.8 * f + 1));
    centres.push_back(centre);
    for (int i = 0; i < n; ++i) {
      evidence[f][i] = SphereEvidence(scene.cameras[i], {centre}, radius);
      if (i == known_view || i == unknown_view) evidence[f][i](left).setTo(-std::log(9.0f));
    }
  }
  std::vector<KnownOcclusionMaps> known(n);
  known[known_view] = KnownOccluder(scene.cameras[known_view], left, 1.5, 0.98);
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  ViewMissEstimationOptions options;
  options.cell_size_px = 40;
  const ViewMissEstimate with = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, options, known);
  const ViewMissEstimate without = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, options);
  EXPECT_EQ(with.known_occluder_views, 1);
  EXPECT_EQ(without.known_occluder_views, 0);
  const cv::Size size(160, 120);
  auto eps_at = [&](const ViewMissEstimate& est, int view, int u) {
    return ViewMissPixelMap(est.p_view_miss_cells[view], est.cell_size_px, size).at<float>(60, u);
  };
  // Control: the voxel model alone blames both views behind their occluders alike.
  EXPECT_GT(eps_at(without, known_view, 66), eps_at(without, known_view, 94) + 0.2);
  EXPECT_GT(eps_at(without, unknown_view, 66), eps_at(without, unknown_view, 94) + 0.2);
  EXPECT_GT(without.p_view_miss_em[known_view], 0.3);
  // With the map: the unknown occluder still raises view 2's ε there, the known one no longer view
  // 0's (its overall EM rate falls to the floor; behind the occluder only the 2 % of cases in which
  // the occluder might not hide the person count, so the cell stays near its prior).
  EXPECT_GT(eps_at(with, unknown_view, 66), 0.5);
  EXPECT_GT(eps_at(with, unknown_view, 66), eps_at(with, unknown_view, 94) + 0.2);
  EXPECT_GT(with.p_view_miss_em[unknown_view], 0.3);
  EXPECT_LT(eps_at(with, known_view, 66), 0.3);
  EXPECT_LT(eps_at(with, known_view, 66), eps_at(with, unknown_view, 66) - 0.3);
  EXPECT_LT(with.p_view_miss_em[known_view], 0.05);
  // The person is kept in every frame with the hull's view term behind the known occluder,
  // log(h + (1 - h)(ε + (1 - ε) e^{E - c})).
  std::vector<cv::Mat> eps(n);
  for (int i = 0; i < n; ++i) eps[i] = ViewMissPixelMap(with.p_view_miss_cells[i], with.cell_size_px, size);
  int behind_both = 0;
  for (int f = 0; f < frames; ++f) {
    double logit = std::log(9.0);
    bool hidden_in_both = true;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d px;
      ASSERT_TRUE(scene.cameras[i].Project(centres[f], &px));
      const int u = static_cast<int>(std::floor(px.x() + 0.5)), v = static_cast<int>(std::floor(px.y() + 0.5));
      const double r = RobustEvidenceWithViewMiss(evidence[f][i], eps[i], 0.9).at<float>(v, u);
      const double h = known[i].HiddenProbability(scene.cameras[i], centres[f], u, v);
      logit += std::log(h + (1 - h) * std::exp(r));
      if ((i == known_view || i == unknown_view) && px.x() >= 68) hidden_in_both = false;
    }
    behind_both += hidden_in_both;
    EXPECT_GT(logit, 0.0) << "frame " << f;
  }
  EXPECT_GT(behind_both, 0);
}

// A known map that hides nothing (p(Ô) = 0 everywhere) gives exactly the estimate without one.
TEST(ViewMissEstimation, AKnownMapThatHidesNothingChangesNothing) {
  const auto scene = MakeSphereScene();
  const int n = static_cast<int>(scene.cameras.size()), frames = 8;
  std::vector<std::vector<cv::Mat>> evidence(frames, std::vector<cv::Mat>(n));
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d centre(0.3 * std::sin(1.7 * f), 0.3 * std::cos(1.1 * f), 0.2 * std::sin(0.8 * f));
      evidence[f][i] = SphereEvidence(scene.cameras[i], {centre}, 0.15);
      if (i == 1 && f % 3 == 0) evidence[f][i].setTo(-std::log(9.0f));  // view 1 misses some frames
    }
  std::vector<KnownOcclusionMaps> known;
  for (const Camera& cam : scene.cameras) known.push_back(KnownOccluder(cam, cv::Rect(0, 0, 160, 120), 0.5, 0.0));
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  const ViewMissEstimate a = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, {}, known);
  const ViewMissEstimate b = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, {});
  EXPECT_EQ(a.sample_voxels, b.sample_voxels);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.scale, b.scale);
  for (int i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(a.p_view_miss_em[i], b.p_view_miss_em[i]) << i;
    EXPECT_EQ(cv::norm(a.p_view_miss_cells[i], b.p_view_miss_cells[i], cv::NORM_INF), 0.0) << i;
  }
}

TEST(ViewMissEstimation, ConstantMapEqualsRobustFusionEvidence) {
  cv::Mat log_bg(4, 50, CV_32FC1), log_fg(4, 50, CV_32FC1, cv::Scalar(-16.6));
  for (int x = 0; x < 50; ++x)
    for (int y = 0; y < 4; ++y) log_bg.at<float>(y, x) = -16.6f + (x - 25) * 0.8f + y;
  SilhouetteSensorOptions robust;
  robust.fusion = ViewFusion::kRobust;
  robust.p_view_miss = 0.3;
  const cv::Mat expected = EvidenceFromLogLikelihoods(log_bg, log_fg, robust);
  const cv::Mat independent = EvidenceFromLogLikelihoods(log_bg, log_fg, IndependentSensor());
  const cv::Mat got = RobustEvidenceWithViewMiss(independent, cv::Mat(log_bg.size(), CV_32FC1, cv::Scalar(0.3)), 0.9);
  EXPECT_LT(cv::norm(got, expected, cv::NORM_INF), 1e-5);
}

TEST(ViewMissEstimation, IndependentFormIsRecoveredWithThePerPixelMissRateThatFusedIt) {
  // Evidence from background (E = -c) to certain foreground (E = c), fused with a per-pixel ε from
  // 0.02 to 0.9; the inverse with the same map gives E back. Inverting with one constant ε (the
  // old occluder path) turns the background of a high-ε view into foreground evidence.
  const double pd = 0.9, c = std::log(pd / (1 - pd));
  cv::Mat independent(8, 40, CV_32FC1), eps(8, 40, CV_32FC1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 40; ++x) {
      independent.at<float>(y, x) = static_cast<float>(-c + 2 * c * x / 39.0);
      eps.at<float>(y, x) = static_cast<float>(0.02 + 0.88 * y / 7.0);
    }
  const cv::Mat robust = RobustEvidenceWithViewMiss(independent, eps, pd);
  const cv::Mat back = IndependentEvidenceWithViewMiss(robust, eps, pd);
  EXPECT_LT(cv::norm(back, independent, cv::NORM_INF), 2e-4);
  SilhouetteSensorOptions constant;
  constant.fusion = ViewFusion::kRobust;
  constant.p_view_miss = 0.4;
  const double background_high_eps = constant.IndependentEvidence(robust.at<float>(7, 0));
  EXPECT_GT(background_high_eps, 0.0);                        // reads as foreground: the bug
  EXPECT_NEAR(back.at<float>(7, 0), -c, 1e-4);               // the per-pixel inverse: background
}

TEST(ViewMissEstimation, LargeVolumesSampleOnACoarserLatticeWithBoundedPoints) {
  ViewMissEstimationOptions o;
  VolumeSpec plaza;
  plaza.min_m = Eigen::Vector3d(-3, -3, 0);
  plaza.max_m = Eigen::Vector3d(3, 3, 2.2);
  EXPECT_DOUBLE_EQ(o.SpacingFor(plaza), o.sample_spacing_m);  // 1.24 M points at 4 cm: unchanged
  VolumeSpec courtyard;
  courtyard.min_m = Eigen::Vector3d(-20, -20, 0);
  courtyard.max_m = Eigen::Vector3d(20, 20, 4);
  const double h = o.SpacingFor(courtyard);
  EXPECT_GT(h, o.sample_spacing_m);
  EXPECT_NEAR(courtyard.VolumeM3() / (h * h * h), static_cast<double>(o.max_sample_points), 1.0);
  o.max_sample_points = 10;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("max_sample_points"), std::string::npos);
}

// A large volume is scanned on the coarse lattice only to find the people; around them the samples
// are on the fine one. The per-region scene of PerRegionRatesKeepPeopleBehindAnOccluderOnly with a
// point budget that makes the coarse spacing 2.5 times the fine one (and a little below the sphere
// radius, so that a coarse centre lies in every sphere: the seed): the coarse lattice alone keeps
// 1/15 of the samples. The region-grown set holds the kept points of a full scan at the fine
// spacing (brute force) but for fragments not connected to a sphere (< 2 %), the rates match the
// full scan's, and the occluded region's rate is recovered.
TEST(ViewMissEstimation, LargeVolumesAreRefinedToTheFineLatticeAroundThePeople) {
  const auto scene = MakeSphereScene();
  const int n = static_cast<int>(scene.cameras.size()), frames = 30;
  const double radius = 0.12;
  const std::vector<std::vector<cv::Mat>> evidence =
      SphereWalkBehindAnOccluderInView0(scene.cameras, frames, radius).evidence;
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  ViewMissEstimationOptions coarse;
  coarse.cell_size_px = 40;
  coarse.sample_spacing_m = 0.04;
  coarse.max_sample_points = static_cast<long>(scene.volume.VolumeM3() / std::pow(0.1, 3)) + 1;  // 10 cm
  const double coarse_spacing = coarse.SpacingFor(scene.volume);
  ASSERT_GT(coarse_spacing, 2 * coarse.sample_spacing_m);
  ASSERT_LT(coarse_spacing * std::sqrt(3.0) / 2, radius);
  const int refine = static_cast<int>(std::ceil(coarse_spacing / coarse.sample_spacing_m - 1e-9));
  ViewMissEstimationOptions fine = coarse;  // the full scan at the refined spacing
  fine.sample_spacing_m = coarse_spacing / refine;
  fine.max_sample_points = 100000000;
  ViewMissEstimationOptions sparse = coarse;  // what the coarse lattice alone would sample
  sparse.sample_spacing_m = coarse_spacing;
  const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, coarse);
  const ViewMissEstimate full = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, fine);
  const ViewMissEstimate few = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor, sparse);
  EXPECT_LE(est.sample_voxels, full.sample_voxels);
  EXPECT_GE(est.sample_voxels, 0.98 * full.sample_voxels);
  EXPECT_GT(est.sample_voxels, 10 * few.sample_voxels);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(est.p_view_miss[i], full.p_view_miss[i], 0.01) << "view " << i;
  const cv::Mat eps0 = ViewMissPixelMap(est.p_view_miss_cells[0], est.cell_size_px, cv::Size(160, 120));
  EXPECT_GT(eps0.at<float>(60, 66), 0.5);                          // behind the occluder
  EXPECT_GT(eps0.at<float>(60, 66), eps0.at<float>(60, 94) + 0.2);  // vs the clear region
}

TEST(ViewMissEstimation, OptionsCheckNamesTheBadKey) {
  ViewMissEstimationOptions o;
  std::string error;
  EXPECT_TRUE(o.Check(&error)) << error;
  o.max_p_view_miss = 1.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("max_p_view_miss"), std::string::npos);
  o = {};
  o.cell_size_px = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("cell_size_px"), std::string::npos);
}

}  // namespace
}  // namespace obscura
