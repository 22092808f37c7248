// SPDX-License-Identifier: Apache-2.0
/// @file camera_test.cc
/// @brief Camera model against OpenCV (cv::projectPoints) as the reference implementation, plus
/// the analytic properties of undistortion, pixel rays and validation.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/test_dataset.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/camera.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {

using testing::RandomCamera;

/// Random world points in front of `cam`, inside (roughly) its field of view.
std::vector<Eigen::Vector3d> PointsInView(const Camera& cam, std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0), depth(0.5, 10.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d px(u(rng) * cam.image_width, u(rng) * cam.image_height);
    const double z = depth(rng);
    // Ignore distortion here: a point near the image is all we need.
    const Eigen::Vector3d in_cam((px.x() - cam.K(0, 2)) / cam.K(0, 0) * z, (px.y() - cam.K(1, 2)) / cam.K(1, 1) * z, z);
    pts.push_back(cam.cam_from_world_R.transpose() * (in_cam - cam.cam_from_world_t));
  }
  return pts;
}

void ExpectMatchesProjectPoints(bool with_distortion) {
  std::mt19937 rng(with_distortion ? 1234 : 4321);
  for (int c = 0; c < 20; ++c) {
    const Camera cam = RandomCamera(rng, "cam" + std::to_string(c), with_distortion);
    ASSERT_EQ(cam.HasDistortion(), with_distortion);
    const std::vector<Eigen::Vector3d> pts = PointsInView(cam, rng, 200);
    std::vector<cv::Point3d> object;
    for (const auto& p : pts) object.emplace_back(p.x(), p.y(), p.z());
    cv::Mat K, dist, R, rvec, tvec;
    cv::eigen2cv(cam.K, K);
    Eigen::Matrix<double, 1, 5> d = cam.dist.transpose();
    cv::eigen2cv(d, dist);
    cv::eigen2cv(cam.cam_from_world_R, R);
    cv::Rodrigues(R, rvec);
    cv::eigen2cv(cam.cam_from_world_t, tvec);
    std::vector<cv::Point2d> expected;
    cv::projectPoints(object, rvec, tvec, K, dist, expected);
    for (size_t i = 0; i < pts.size(); ++i) {
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.Project(pts[i], &px));
      EXPECT_NEAR(px.x(), expected[i].x, 1e-6) << cam.name << " point " << i;
      EXPECT_NEAR(px.y(), expected[i].y, 1e-6) << cam.name << " point " << i;
    }
  }
}

TEST(CameraProject, MatchesCvProjectPointsWithoutDistortion) { ExpectMatchesProjectPoints(false); }

TEST(CameraProject, MatchesCvProjectPointsWithDistortion) { ExpectMatchesProjectPoints(true); }

TEST(CameraProject, AgreesWithProjectionMatrixWithoutDistortion) {
  std::mt19937 rng(99);
  const Camera cam = RandomCamera(rng, "c", false);
  const Eigen::Matrix<double, 3, 4> P = cam.ProjectionMatrix();
  for (const auto& p : PointsInView(cam, rng, 50)) {
    const Eigen::Vector3d h = P * p.homogeneous();
    const Eigen::Vector2d px = cam.Project(p).value();
    EXPECT_NEAR(px.x(), h.x() / h.z(), 1e-8);
    EXPECT_NEAR(px.y(), h.y() / h.z(), 1e-8);
  }
}

TEST(CameraProject, PointsBehindOrOnTheCentrePlaneAreRejected) {
  std::mt19937 rng(5);
  const Camera cam = RandomCamera(rng, "c", true);
  const Eigen::Vector2d sentinel(-123.0, 456.0);
  for (double z : {-5.0, -1e-3, 0.0, Camera::kMinDepthM / 2}) {
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.2)}) {
      const Eigen::Vector3d in_cam(xy.x(), xy.y(), z);
      const Eigen::Vector3d world = cam.cam_from_world_R.transpose() * (in_cam - cam.cam_from_world_t);
      Eigen::Vector2d px = sentinel;
      EXPECT_FALSE(cam.Project(world, &px)) << "z = " << z;
      EXPECT_EQ(px, sentinel) << "the output must be left untouched";
      EXPECT_FALSE(cam.Project(world).has_value());
      EXPECT_FALSE(cam.ProjectFromCamera(in_cam, &px));
    }
  }
  // A point straight ahead is projected onto the principal point.
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.ProjectFromCamera({0, 0, 2.0}, &px));
  EXPECT_NEAR(px.x(), cam.K(0, 2), 1e-12);
  EXPECT_NEAR(px.y(), cam.K(1, 2), 1e-12);
}

TEST(CameraUndistort, InvertsDistortAcrossTheImage) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int c = 0; c < 10; ++c) {
    const Camera cam = RandomCamera(rng, "c", true);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d n(u(rng), u(rng));
      const Eigen::Vector2d back = cam.Undistort(cam.Distort(n));
      EXPECT_NEAR((back - n).norm(), 0.0, 1e-10) << "n = " << n.transpose();
    }
  }
}

TEST(CameraUndistort, BeyondTheFoldOfABarrelDistortionReturnsTheFold) {
  // Pure k1 = -0.3: r_d(r) = r - 0.3 r^3 grows up to r = 1/sqrt(0.9) (r_d = 0.7027) and folds
  // back. A distorted radius beyond that maximum has no preimage; the closest reachable point is
  // the fold, in the same direction.
  Camera cam;
  cam.dist << -0.3, 0, 0, 0, 0;
  const double fold_r = 1.0 / std::sqrt(0.9), fold_rd = fold_r - 0.3 * fold_r * fold_r * fold_r;
  for (double angle : {0.0, 0.7, 2.0, -2.5}) {
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d beyond = cam.Undistort(0.8 * dir);
    ASSERT_TRUE(beyond.allFinite());
    EXPECT_NEAR(beyond.norm(), fold_r, 2e-3);
    EXPECT_NEAR(beyond.normalized().dot(dir), 1.0, 1e-9);
    // Just inside the maximum there is a preimage on the inner sheet (r < fold_r): find it exactly.
    const Eigen::Vector2d inside = cam.Undistort(0.999 * fold_rd * dir);
    EXPECT_NEAR((cam.Distort(inside) - 0.999 * fold_rd * dir).norm(), 0.0, 1e-12);
    EXPECT_LT(inside.norm(), fold_r);
  }
}

TEST(CameraPixelRay, RealCalibrationWithStrongDistortionGivesFiniteRaysEverywhere) {
  // The UU cameras' distortion folds before the image corners (a calibration extrapolated past
  // its checkerboard data): corner pixels have no exact preimage. Their rays must still be the
  // closest reachable ones, and every pixel within 380 px of the principal point must be exact.
  const std::filesystem::path calib =
      std::filesystem::path(OBSCURA_SHARED_DIR) / "data/real/uu-infomcv-1person/contract/calib/cameras.yaml";
  if (!std::filesystem::exists(calib)) GTEST_SKIP() << calib << " not found";
  for (const Camera& cam : ReadCamerasOpenCv(calib)) {
    double worst_inner = 0, worst = 0;
    for (int v = 0; v < cam.image_height; v += 7)
      for (int u = 0; u < cam.image_width; u += 7) {
        const Eigen::Vector2d px(u, v);
        const Ray ray = cam.PixelRay(px);
        ASSERT_TRUE(ray.direction_in_world.allFinite()) << cam.name << " " << px.transpose();
        Eigen::Vector2d back;
        ASSERT_TRUE(cam.Project(ray.origin_in_world + 2.0 * ray.direction_in_world, &back));
        const double err = (back - px).norm();
        worst = std::max(worst, err);
        if ((px - cam.K.block<2, 1>(0, 2)).norm() < 380) worst_inner = std::max(worst_inner, err);
      }
    EXPECT_LT(worst_inner, 1e-6) << cam.name;
    EXPECT_LT(worst, 40.0) << cam.name << ": unreachable corners must map to the fold, not diverge";
  }
}

TEST(CameraUndistort, IsTheIdentityWithoutDistortion) {
  Camera cam;
  const Eigen::Vector2d n(0.25, -0.4);
  EXPECT_EQ(cam.Distort(n), n);
  EXPECT_EQ(cam.Undistort(n), n);
}

TEST(CameraPixelRay, PassesThroughThePixel) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0), n(-0.5, 0.5), depth(0.5, 20.0);
  for (bool distorted : {false, true}) {
    for (int c = 0; c < 10; ++c) {
      const Camera cam = RandomCamera(rng, "c", distorted);
      for (int i = 0; i < 50; ++i) {
        // Without distortion any pixel; with it, pixels whose normalized preimage is within
        // |x|, |y| <= 0.5, where the random distortions are monotonic (so the preimage is unique).
        Eigen::Vector2d px(u(rng) * (cam.image_width - 1), u(rng) * (cam.image_height - 1));
        if (distorted) {
          ASSERT_TRUE(cam.ProjectFromCamera({n(rng), n(rng), 1.0}, &px));
        }
        const Ray ray = cam.PixelRay(px);
        EXPECT_NEAR(ray.direction_in_world.norm(), 1.0, 1e-12);
        EXPECT_NEAR((ray.origin_in_world - cam.CenterInWorld()).norm(), 0.0, 1e-12);
        const Eigen::Vector3d point = ray.origin_in_world + depth(rng) * ray.direction_in_world;
        EXPECT_GT(cam.PointInCamera(point).z(), 0.0) << "the ray must go forward";
        Eigen::Vector2d back;
        ASSERT_TRUE(cam.Project(point, &back));
        EXPECT_NEAR((back - px).norm(), 0.0, 1e-7) << "distorted = " << distorted;
      }
    }
  }
}

TEST(CameraInImage, UsesPixelCentreConvention) {
  Camera cam;
  cam.image_width = 4;
  cam.image_height = 3;
  EXPECT_TRUE(cam.InImage({-0.5, -0.5}));
  EXPECT_TRUE(cam.InImage({3.49, 2.49}));
  EXPECT_FALSE(cam.InImage({3.5, 0}));
  EXPECT_FALSE(cam.InImage({0, 2.5}));
  EXPECT_FALSE(cam.InImage({-0.51, 0}));
}

/// Validate's message must name the context and the camera.
void ExpectInvalid(const Camera& cam, const std::string& needle) {
  try {
    cam.Validate("calib.yaml");
    FAIL() << "expected InputError mentioning '" << needle << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("calib.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'" + cam.name + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(CameraValidate, RejectsEachKindOfBadCalibration) {
  std::mt19937 rng(3);
  const Camera good = RandomCamera(rng, "camX", true);
  EXPECT_NO_THROW(good.Validate("calib.yaml"));
  Camera c = good;
  c.K(1, 1) = 0;
  ExpectInvalid(c, "K is singular");
  c = good;
  c.K(2, 2) = 0;  // an upper-triangular K is singular exactly when a diagonal entry is zero
  ExpectInvalid(c, "K is singular");
  c = good;
  c.cam_from_world_R(0, 0) += 0.01;
  ExpectInvalid(c, "not orthonormal");
  c = good;
  c.cam_from_world_R.row(2) *= -1;
  ExpectInvalid(c, "determinant -1");
  c = good;
  c.cam_from_world_t[1] = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalid(c, "t contains NaN or inf");
  c = good;
  c.cam_from_world_R(2, 1) = std::numeric_limits<double>::infinity();
  ExpectInvalid(c, "R contains NaN or inf");
  c = good;
  c.image_width = 0;
  ExpectInvalid(c, "image_width");
  c = good;
  c.K(2, 0) = 1e-3;
  ExpectInvalid(c, "upper triangular");
}

}  // namespace
}  // namespace obscura
