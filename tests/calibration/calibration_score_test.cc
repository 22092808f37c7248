// SPDX-License-Identifier: Apache-2.0
/// @file calibration_score_test.cc
/// @brief The test data and the scoring of `calibrate`: --perturb-calibration moves each camera but
///        the first by exactly the requested amounts; eval-calib's similarity alignment makes a
///        similarity-transformed rig score zero and reports a known error.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "analytic_spheres.h"
#include "obscura/core/error.h"
#include "obscura/eval/calibration_score.h"
#include "obscura/synth/perturb_calibration.h"

namespace obscura {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

TEST(PerturbCalibration, MovesEveryCameraButTheFirstByExactlyTheRequestedAmounts) {
  const auto rig = testing::MakeSphereScene(7, 1).cameras;
  const auto perturbed = synth::PerturbCameras(rig, synth::ParseCalibrationPerturbation("1.5,0.04,11"));
  ASSERT_EQ(perturbed.size(), rig.size());
  EXPECT_TRUE(perturbed[0].cam_from_world_R.isApprox(rig[0].cam_from_world_R, 0));
  EXPECT_TRUE(perturbed[0].cam_from_world_t.isApprox(rig[0].cam_from_world_t, 0));
  for (size_t c = 1; c < rig.size(); ++c) {
    const double angle =
        Eigen::AngleAxisd(perturbed[c].cam_from_world_R * rig[c].cam_from_world_R.transpose()).angle() * kRadToDeg;
    EXPECT_NEAR(angle, 1.5, 1e-9);
    EXPECT_NEAR((perturbed[c].CenterInWorld() - rig[c].CenterInWorld()).norm(), 0.04, 1e-12);
    perturbed[c].Validate("perturbed");
  }
  // Deterministic in the seed, different across seeds.
  const auto again = synth::PerturbCameras(rig, {1.5, 0.04, 11});
  const auto other = synth::PerturbCameras(rig, {1.5, 0.04, 12});
  EXPECT_TRUE(again[3].cam_from_world_R.isApprox(perturbed[3].cam_from_world_R, 0));
  EXPECT_FALSE(other[3].cam_from_world_R.isApprox(perturbed[3].cam_from_world_R, 1e-6));
  EXPECT_THROW(synth::ParseCalibrationPerturbation("1.0"), UsageError);
  EXPECT_THROW(synth::ParseCalibrationPerturbation("1.0,x"), UsageError);
}

TEST(CalibrationScore, SimilarityOfTheWholeRigScoresZeroAndAKnownErrorIsReported) {
  const auto truth = testing::MakeSphereScene(6, 1).cameras;
  // The same rig in another world frame: X' = s Q X + b.
  const double s = 1.7;
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d b(3, -2, 0.5);
  std::vector<Camera> moved = truth;
  for (Camera& cam : moved) {
    const Eigen::Vector3d center = s * Q * cam.CenterInWorld() + b;
    cam.cam_from_world_R = cam.cam_from_world_R * Q.transpose();
    cam.cam_from_world_t = -cam.cam_from_world_R * center;
  }
  const auto zero = eval::ScoreCalibration(moved, truth);
  EXPECT_LT(zero.max_rotation_deg, 1e-6);
  EXPECT_LT(zero.max_center_mm, 1e-6);
  EXPECT_NEAR(zero.scale, 1.0 / s, 1e-9);
  // One camera turned by 0.3 degree about its centre: the centres still align exactly.
  std::vector<Camera> turned = truth;
  const Eigen::Vector3d c2 = turned[2].CenterInWorld();
  turned[2].cam_from_world_R = Eigen::AngleAxisd(0.3 / kRadToDeg, Eigen::Vector3d::UnitY()) * turned[2].cam_from_world_R;
  turned[2].cam_from_world_t = -turned[2].cam_from_world_R * c2;
  const auto one = eval::ScoreCalibration(turned, truth);
  EXPECT_NEAR(one.max_rotation_deg, 0.3, 1e-9);
  EXPECT_NEAR(one.cameras[2].rotation_deg, 0.3, 1e-9);
  EXPECT_LT(one.median_rotation_deg, 1e-9);
  EXPECT_LT(one.max_center_mm, 1e-6);
}

}  // namespace
}  // namespace obscura
