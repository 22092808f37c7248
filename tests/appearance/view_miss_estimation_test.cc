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
  const double radius = 0.12;
  std::vector<std::vector<cv::Mat>> evidence(frames, std::vector<cv::Mat>(n));
  std::vector<Eigen::Vector3d> centres;
  const cv::Rect occluder(0, 0, 80, 120);  // left half of view 0 (the volume spans u = 42..118)
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d centre(0.4 * std::sin(1.7 * f), 0.4 * std::cos(1.1 * f), 0.4 * std::sin(0.8 * f + 1));
    centres.push_back(centre);
    for (int i = 0; i < n; ++i) {
      evidence[f][i] = SphereEvidence(scene.cameras[i], {centre}, radius);
      if (i == 0) evidence[f][i](occluder).setTo(-std::log(9.0f));
    }
  }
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
