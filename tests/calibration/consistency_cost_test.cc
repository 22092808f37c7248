// SPDX-License-Identifier: Apache-2.0
/// @file consistency_cost_test.cc
/// @brief The frontier residual's automatic derivatives against central differences, the corrected
///        camera against Camera::Project, and the silhouette field's sign and zero level.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "analytic_spheres.h"
#include "obscura/calibration/frontier.h"

namespace obscura::calibration {
namespace {

using testing::MakeSphereScene;
using testing::RenderSpheres;

/// Evaluates `cost` at the blocks and returns the Jacobians stacked column-wise.
Eigen::MatrixXd Jacobian(const ceres::CostFunction& cost, std::vector<double*> blocks, int residuals) {
  std::vector<int> sizes(cost.parameter_block_sizes().begin(), cost.parameter_block_sizes().end());
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jac_ptr;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jac[b].assign(residuals * sizes[b], 0.0);
    jac_ptr.push_back(jac[b].data());
  }
  std::vector<double> r(residuals);
  EXPECT_TRUE(cost.Evaluate(blocks.data(), r.data(), jac_ptr.data()));
  int total = 0;
  for (int s : sizes) total += s;
  Eigen::MatrixXd J(residuals, total);
  int col = 0;
  for (size_t b = 0; b < sizes.size(); ++b)
    for (int k = 0; k < sizes[b]; ++k, ++col)
      for (int i = 0; i < residuals; ++i) J(i, col) = jac[b][i * sizes[b] + k];
  return J;
}

TEST(FrontierCost, AutomaticDerivativesMatchCentralDifferences) {
  const auto scene = MakeSphereScene(4, 1);
  Camera cam_i = scene.cameras[0], cam_j = scene.cameras[1];
  cam_i.dist << -0.05, 0.01, 0.0005, -0.001, 0.0;
  cam_j.dist << -0.08, 0.02, 0.001, -0.002, 0.0;
  const cv::Mat mask = RenderSpheres(cam_j, scene.frames[0]);
  const SilhouetteField field(mask, 48.0);
  PoseBlock pose_i = {0.003, 0.001, -0.002, 0.02, 0.01, -0.01}, pose_j = {0.004, -0.003, 0.002, 0.01, -0.02, 0.015};
  IntrinsicBlock intr_i = {0.005, -0.003, 0.001}, intr_j = {0.01, 0.005, -0.002};
  // Points near the spheres' outlines in view j: on rays of view i at the spheres' depths.
  int tested = 0;
  for (const auto& sphere : scene.frames[0]) {
    for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.7, -0.7, 0.2)}) {
      const Eigen::Vector3d X = sphere.center + (sphere.radius + 0.03) * offset.normalized();
      const Eigen::Vector2d c = *cam_i.Project(X);
      const double z = cam_i.PointInCamera(X).z();
      const FrontierCost functor{&cam_i, &cam_j, &field, c, z, 1.0};
      ceres::AutoDiffCostFunction<FrontierCost, 1, 6, 3, 6, 3> autodiff(new FrontierCost(functor));
      ceres::NumericDiffCostFunction<FrontierCost, ceres::CENTRAL, 1, 6, 3, 6, 3> numeric(new FrontierCost(functor));
      std::vector<double*> blocks = {pose_i.data(), intr_i.data(), pose_j.data(), intr_j.data()};
      double r = 0;
      autodiff.Evaluate(blocks.data(), &r, nullptr);
      if (std::abs(r) >= 47.0) continue;  // clamped: no gradient to compare
      const Eigen::MatrixXd Ja = Jacobian(autodiff, blocks, 1), Jn = Jacobian(numeric, blocks, 1);
      EXPECT_GT(Ja.norm(), 1.0);
      EXPECT_LT((Ja - Jn).norm(), 1e-4 * Ja.norm()) << "at " << X.transpose() << "\n" << Ja << "\n" << Jn;
      ++tested;
    }
  }
  EXPECT_GE(tested, 4);
}

TEST(FrontierCost, PointOnRayProjectsBackToItsPixelAtItsDepth) {
  const auto scene = MakeSphereScene(3, 1);
  Camera cam = scene.cameras[1];
  cam.dist << -0.1, 0.03, 0.002, 0.001, 0.01;
  const PoseBlock pose = {0.02, -0.01, 0.03, 0.05, 0.1, -0.07};
  const IntrinsicBlock intr = {0.02, 0.01, -0.005};
  const Camera corrected = ApplyParameters(cam, pose, intr);
  const Eigen::Vector2d c(211.3, 47.8);
  double X[3];
  PointOnRay(cam, pose.data(), intr.data(), c, 4.2, X);
  const Eigen::Vector3d p(X[0], X[1], X[2]);
  EXPECT_NEAR(corrected.PointInCamera(p).z(), 4.2, 1e-9);
  EXPECT_LT((*corrected.Project(p) - c).norm(), 1e-6);
}

TEST(CameraParameters, CorrectedCameraProjectsAsCameraProject) {
  const auto scene = MakeSphereScene(3, 1);
  Camera cam = scene.cameras[2];
  cam.dist << -0.1, 0.03, 0.002, 0.001, 0.01;
  const PoseBlock pose = {0.02, -0.01, 0.03, 0.05, 0.1, -0.07};
  const IntrinsicBlock intr = {0.02, 0.01, -0.005};
  const Camera corrected = ApplyParameters(cam, pose, intr);
  for (const Eigen::Vector3d& X : {Eigen::Vector3d(0.3, 0.2, 0.9), Eigen::Vector3d(-1, 0.5, 1.5)}) {
    double uv[2];
    ASSERT_TRUE(ProjectCorrected(cam, pose.data(), intr.data(), X.data(), uv));
    const Eigen::Vector2d expected = *corrected.Project(X);
    EXPECT_NEAR(uv[0], expected.x(), 1e-9);
    EXPECT_NEAR(uv[1], expected.y(), 1e-9);
  }
}

TEST(SilhouetteField, NegativeInsidePositiveOutsideZeroHalfWay) {
  cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(20, 10, 30, 40)).setTo(255);  // columns 20..49
  const SilhouetteField field(mask, 20.0);
  EXPECT_NEAR(field.SampleOr(35, 30, 99), -14.5, 0.05);  // 15 px from the nearest background column
  EXPECT_NEAR(field.SampleOr(49.5, 30, 99), 0.0, 0.05);  // between the last fg and first bg column
  EXPECT_NEAR(field.SampleOr(55, 30, 99), 5.5, 0.05);
  EXPECT_NEAR(field.SampleOr(79, 30, 99), 20.0, 1e-9);   // clamped
  double d = 0;
  EXPECT_FALSE(field.Sample(80.0, 30.0, &d));            // outside the image: unknown
}

}  // namespace
}  // namespace obscura::calibration
