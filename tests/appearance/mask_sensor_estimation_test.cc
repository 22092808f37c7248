// SPDX-License-Identifier: Apache-2.0
/// @file mask_sensor_estimation_test.cc
/// @brief Given masks as a sensor (issue #20): the per-view detection and false-alarm rates and the
///        per-region miss probability are estimated from the masks themselves (EstimateViewMiss on
///        mask evidence, ViewPixelAgreement), so a mask cut by an unknown occluder lowers a voxel's
///        probability instead of vetoing it, and a view with false alarms is measured as such.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../volume/sphere_scene.h"
#include "obscura/appearance/view_miss_estimation.h"

namespace obscura {
namespace {

using testing::MakeSphereScene;
using testing::RenderSphereMask;

SilhouetteSensorOptions IndependentSensor() {
  SilhouetteSensorOptions s;
  s.fusion = ViewFusion::kIndependent;
  return s;
}

// A sphere walking over `frames` frames. View 0's masks are cut by an unknown occluder over its
// left image half (u < 80: the person vanishes there), view 1's masks have false alarms (random
// 6 x 6 px blobs over 5 % of the image), the other views are exact.
struct MaskWalk {
  std::vector<std::vector<cv::Mat>> masks;  // [frame][view], 0/255
  std::vector<Eigen::Vector3d> centres;
};

MaskWalk WalkBehindAnOccluderWithANoisyView(const std::vector<Camera>& cams, int frames, double radius) {
  MaskWalk w;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u_of(0, 159), v_of(0, 119);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d centre(0.35 * std::sin(1.7 * f), 0.35 * std::cos(1.1 * f), 0.3 * std::sin(0.8 * f + 1));
    w.centres.push_back(centre);
    std::vector<cv::Mat> views;
    for (size_t i = 0; i < cams.size(); ++i) {
      cv::Mat mask = RenderSphereMask(cams[i], centre, radius, /*soft=*/false);
      if (i == 0) mask(cv::Rect(0, 0, 80, 120)).setTo(0);
      if (i == 1)
        for (int b = 0; b < 27; ++b) mask(cv::Rect(std::min(u_of(rng), 154), std::min(v_of(rng), 114), 6, 6)).setTo(255);
      views.push_back(mask);
    }
    w.masks.push_back(views);
  }
  return w;
}

TEST(MaskSensorEstimation, AnOccludedRegionGetsAHighMissRateAndANoisyViewAHighFalseAlarmRate) {
  const auto scene = MakeSphereScene();
  const int frames = 12;
  const MaskWalk walk = WalkBehindAnOccluderWithANoisyView(scene.cameras, frames, 0.22);
  std::vector<std::vector<cv::Mat>> evidence;
  for (const auto& views : walk.masks) {
    std::vector<cv::Mat> e;
    for (const cv::Mat& m : views) e.push_back(EvidenceFromMask(m, IndependentSensor()));
    evidence.push_back(e);
  }
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, sensor);
  ASSERT_EQ(est.agreement.size(), scene.cameras.size());
  // The occluded half of view 0 misses the person: its cells there get a much larger ε than its
  // visible half (cells of 16 px: columns 0-3 are occluded, 6-9 are not).
  const cv::Mat& cells0 = est.p_view_miss_cells[0];
  double occluded = 0, visible = 0;
  for (int y = 2; y < 6; ++y) {
    occluded += cells0.at<float>(y, 3) + cells0.at<float>(y, 4);
    visible += cells0.at<float>(y, 6) + cells0.at<float>(y, 7);
  }
  std::printf("[mask sensor] view 0 eps: occluded cells %.3f, visible cells %.3f (scale %.2f); P_fa noisy view %.4f\n",
              occluded / 8, visible / 8, est.scale, est.agreement[1].FalseAlarmRate());
  // EM puts the occluded cells at the upper clamp; the reprojection check then scales the map
  // (λ, measured 0.25 here), so compare with the scaled clamp and with the visible half.
  const ViewMissEstimationOptions defaults;
  EXPECT_GE(occluded / 8, 0.9 * est.scale * defaults.max_p_view_miss);
  EXPECT_GT(occluded, 4 * visible);
  // False alarms: view 1 marks ~5 % of the pixels that the fused hull leaves free; the exact views
  // only their rims' few.
  const double fa_noisy = est.agreement[1].FalseAlarmRate();
  for (size_t i = 2; i < scene.cameras.size(); ++i) {
    EXPECT_LT(est.agreement[i].FalseAlarmRate(), 0.01) << "view " << i;
    EXPECT_GT(fa_noisy, 3 * est.agreement[i].FalseAlarmRate()) << "view " << i;
    EXPECT_GT(est.agreement[i].DetectionRate(), 0.85) << "view " << i;
  }
  EXPECT_GT(fa_noisy, 0.02);
  EXPECT_LT(fa_noisy, 0.08);
  // The occluded view detects less of what the hull covers than an exact view.
  EXPECT_LT(est.agreement[0].DetectionRate(), est.agreement[2].DetectionRate() - 0.05);
}

// The person behind view 0's occluder: with consistent fusion of the masks (a veto) it vanishes
// from the hull; with the estimated sensor it stays, because view 0's term there is a lowered
// probability, not a veto.
TEST(MaskSensorEstimation, APersonBehindAnUnknownOccluderIsKeptNotVetoed) {
  const auto scene = MakeSphereScene();
  const int frames = 12;
  const double radius = 0.22;
  const MaskWalk walk = WalkBehindAnOccluderWithANoisyView(scene.cameras, frames, radius);
  std::vector<std::vector<cv::Mat>> evidence;
  for (const auto& views : walk.masks) {
    std::vector<cv::Mat> e;
    for (const cv::Mat& m : views) e.push_back(EvidenceFromMask(m, IndependentSensor()));
    evidence.push_back(e);
  }
  SilhouetteSensorOptions robust;
  robust.fusion = ViewFusion::kRobust;
  const ViewMissEstimate est = EstimateViewMiss(scene.cameras, scene.volume, evidence, robust);
  const double c = std::log(9.0);
  int behind = 0, kept_robust = 0, kept_consistent = 0;
  for (int f = 0; f < frames; ++f) {
    // The sphere centre, when view 0 sees it inside its occluded half.
    Eigen::Vector2d px;
    if (!scene.cameras[0].Project(walk.centres[f], &px) || px.x() > 70) continue;
    ++behind;
    double logit_robust = c, logit_consistent = c;
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
      Eigen::Vector2d q;
      ASSERT_TRUE(scene.cameras[i].Project(walk.centres[f], &q));
      const int u = static_cast<int>(std::floor(q.x() + 0.5)), v = static_cast<int>(std::floor(q.y() + 0.5));
      const cv::Mat eps = ViewMissPixelMap(est.p_view_miss_cells[i], est.cell_size_px,
                                           cv::Size(scene.cameras[i].image_width, scene.cameras[i].image_height));
      logit_robust += RobustEvidenceWithViewMiss(evidence[f][i], eps, 0.9).at<float>(v, u);
      logit_consistent += evidence[f][i].at<float>(v, u) - c;
    }
    kept_robust += logit_robust > 0;
    kept_consistent += logit_consistent > 0;
  }
  ASSERT_GE(behind, 3);
  EXPECT_EQ(kept_consistent, 0);
  EXPECT_EQ(kept_robust, behind);
}

}  // namespace
}  // namespace obscura
