// SPDX-License-Identifier: Apache-2.0
/// @file calibration_formats_test.cc
/// @brief Every calibration format round-trips and converts into the others; COLMAP models are
/// checked against COLMAP's own projection formulas; RQ recovers a known camera; the Middlebury
/// dinoSparseRing import matches the dataset's contract calibration.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "core/test_dataset.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::RandomCamera;
using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

/// |a - b| <= tol * max(|a|, tiny) for a matrix, i.e. relative agreement of the whole block.
template <typename A, typename B>
::testing::AssertionResult RelNear(const A& a, const B& b, double tol) {
  const double err = (a - b).norm(), scale = std::max(a.norm(), 1e-300);
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative error " << err / scale << " > " << tol << "\n" << a << "\nvs\n" << b;
}

void ExpectSameCameras(const std::vector<Camera>& a, const std::vector<Camera>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("camera " + a[i].name);
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].image_width, b[i].image_width);
    EXPECT_EQ(a[i].image_height, b[i].image_height);
    EXPECT_TRUE(RelNear(a[i].K, b[i].K, tol));
    if (a[i].HasDistortion() || b[i].HasDistortion()) {
      EXPECT_TRUE(RelNear(a[i].dist, b[i].dist, tol));
    }
    EXPECT_TRUE(RelNear(a[i].cam_from_world_R, b[i].cam_from_world_R, tol));
    EXPECT_TRUE(RelNear(a[i].cam_from_world_t, b[i].cam_from_world_t, tol));
  }
}

std::vector<Camera> RandomCameras(unsigned seed, int count, bool with_distortion) {
  std::mt19937 rng(seed);
  std::vector<Camera> cams;
  for (int i = 0; i < count; ++i) cams.push_back(RandomCamera(rng, "cam" + std::to_string(i), with_distortion));
  return cams;
}

/// Runs `fn` and returns the InputError message (fails the test if nothing is thrown).
template <typename Fn>
std::string InputErrorOf(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "'" << (haystack) << "' lacks '" << (needle) << "'"

// --- Round trips ------------------------------------------------------------------------------

TEST(CalibrationRoundTrip, OpenCvYamlKeepsEveryParameter) {
  TempDir dir;
  const auto cams = RandomCameras(1, 5, true);
  WriteCalibration(dir / "cams.yaml", CalibFormat::kOpenCvYaml, cams);
  ExpectSameCameras(cams, ReadCalibration(dir / "cams.yaml", CalibFormat::kOpenCvYaml), 1e-15);
}

TEST(CalibrationRoundTrip, MiddleburyWithSizesFromImagesNextToTheFile) {
  TempDir dir;
  auto cams = RandomCameras(2, 4, false);
  cams[1].K(0, 1) = 1.5;  // Middlebury stores the full K, skew included
  WriteMiddleburyPar(dir / "x_par.txt", cams);
  for (const Camera& c : cams)
    cv::imwrite((dir / (c.name + ".png")).string(), cv::Mat(c.image_height, c.image_width, CV_8UC1, cv::Scalar(0)));
  ExpectSameCameras(cams, ReadMiddleburyPar(dir / "x_par.txt"), 1e-15);
}

TEST(CalibrationRoundTrip, MiddleburyWithDefaultSizesWhenImagesAreAbsent) {
  TempDir dir;
  auto cams = RandomCameras(3, 3, false);
  for (auto& c : cams) {
    c.image_width = 321;
    c.image_height = 123;
  }
  WriteMiddleburyPar(dir / "x_par.txt", cams);
  ExpectSameCameras(cams, ReadMiddleburyPar(dir / "x_par.txt", 321, 123), 1e-15);
  const std::string msg = InputErrorOf([&] { ReadMiddleburyPar(dir / "x_par.txt"); });
  EXPECT_CONTAINS(msg, "x_par.txt");
  EXPECT_CONTAINS(msg, "cam0");
}

TEST(CalibrationRoundTrip, ColmapPinholeAndOpenCvModels) {
  TempDir dir;
  auto cams = RandomCameras(4, 3, false);
  auto distorted = RandomCameras(5, 3, true);
  for (auto& c : distorted) c.dist[4] = 0;  // OPENCV has no k3
  for (auto& c : distorted) c.name += "d";
  cams.insert(cams.end(), distorted.begin(), distorted.end());
  WriteColmapText(dir / "model", cams);
  EXPECT_TRUE(fs::exists(dir / "model/points3D.txt"));
  const std::string cameras_txt = ReadText(dir / "model/cameras.txt");
  EXPECT_CONTAINS(cameras_txt, "1 PINHOLE ");
  EXPECT_CONTAINS(cameras_txt, "4 OPENCV ");
  ExpectSameCameras(cams, ReadColmapText(dir / "model"), 1e-14);
}

TEST(CalibrationRoundTrip, ColmapFullOpenCvCarriesK3) {
  TempDir dir;
  const auto cams = RandomCameras(6, 2, true);
  ASSERT_NE(cams[0].dist[4], 0.0);
  WriteColmapText(dir / "model", cams);
  EXPECT_CONTAINS(ReadText(dir / "model/cameras.txt"), "FULL_OPENCV");
  ExpectSameCameras(cams, ReadColmapText(dir / "model"), 1e-14);
}

TEST(CalibrationRoundTrip, ProjectionMatricesWithSkew) {
  TempDir dir;
  auto cams = RandomCameras(7, 5, false);
  cams[2].K(0, 1) = -2.25;
  WriteProjectionMatrices(dir / "cams.P", cams);
  ExpectSameCameras(cams, ReadProjectionMatrices(dir / "cams.P"), 1e-12);
}

// --- Conversions ------------------------------------------------------------------------------

TEST(CalibrationConvert, OpenCvToMiddleburyToColmapToPMatricesAndBack) {
  TempDir dir;
  const auto cams = RandomCameras(8, 4, false);
  WriteCalibration(dir / "a.yaml", CalibFormat::kOpenCvYaml, cams);
  const auto a = ReadCalibration(dir / "a.yaml", CalibFormat::kOpenCvYaml);
  WriteCalibration(dir / "b_par.txt", CalibFormat::kMiddleburyPar, a);
  const auto b = ReadMiddleburyPar(dir / "b_par.txt", cams[0].image_width, cams[0].image_height);
  // Middlebury has no image sizes: restore them from the source before comparing further.
  auto b_sized = b;
  for (size_t i = 0; i < b.size(); ++i) {
    b_sized[i].image_width = cams[i].image_width;
    b_sized[i].image_height = cams[i].image_height;
  }
  WriteCalibration(dir / "c", CalibFormat::kColmapText, b_sized);
  const auto c = ReadCalibration(dir / "c", CalibFormat::kColmapText);
  WriteCalibration(dir / "d.P", CalibFormat::kProjectionMatrices, c);
  const auto d = ReadCalibration(dir / "d.P", CalibFormat::kProjectionMatrices);
  WriteCalibration(dir / "e.yaml", CalibFormat::kOpenCvYaml, d);
  const auto e = ReadCalibration(dir / "e.yaml", CalibFormat::kOpenCvYaml);
  ExpectSameCameras(cams, c, 1e-12);
  ExpectSameCameras(cams, e, 1e-11);
}

TEST(CalibrationConvert, DistortedColmapGoesToOpenCvYamlButNotToFormatsWithoutDistortion) {
  TempDir dir;
  const auto cams = RandomCameras(9, 2, true);
  WriteColmapText(dir / "model", cams);
  const auto colmap = ReadColmapText(dir / "model");
  WriteCalibration(dir / "x.yaml", CalibFormat::kOpenCvYaml, colmap);
  ExpectSameCameras(cams, ReadCamerasOpenCv(dir / "x.yaml"), 1e-14);

  std::string msg = InputErrorOf([&] { WriteMiddleburyPar(dir / "x_par.txt", colmap); });
  EXPECT_CONTAINS(msg, "'cam0'");
  EXPECT_CONTAINS(msg, "distortion");
  EXPECT_FALSE(fs::exists(dir / "x_par.txt")) << "a refused conversion must write nothing";
  msg = InputErrorOf([&] { WriteProjectionMatrices(dir / "x.P", colmap); });
  EXPECT_CONTAINS(msg, "distortion");
  EXPECT_FALSE(fs::exists(dir / "x.P"));
}

TEST(CalibrationConvert, SkewedCameraIsRefusedByColmap) {
  TempDir dir;
  auto cams = RandomCameras(10, 2, false);
  cams[1].K(0, 1) = 0.5;
  const std::string msg = InputErrorOf([&] { WriteColmapText(dir / "model", cams); });
  EXPECT_CONTAINS(msg, "'cam1'");
  EXPECT_CONTAINS(msg, "skew");
  EXPECT_FALSE(fs::exists(dir / "model/cameras.txt"));
}

// --- COLMAP models against COLMAP's own formulas ----------------------------------------------

/// COLMAP's projection for the supported models (colmap/sensor/models.h), in COLMAP pixels:
/// u = fx * distort(x/z) + cx with the top-left pixel centre at (0.5, 0.5).
Eigen::Vector2d ColmapProject(const std::string& model, const std::vector<double>& p, const Eigen::Vector3d& x) {
  const double u = x.x() / x.z(), v = x.y() / x.z();
  double fx, fy, cx, cy, k1 = 0, k2 = 0, p1 = 0, p2 = 0;
  if (model == "SIMPLE_PINHOLE" || model == "SIMPLE_RADIAL" || model == "RADIAL") {
    fx = fy = p[0];
    cx = p[1];
    cy = p[2];
    if (model != "SIMPLE_PINHOLE") k1 = p[3];
    if (model == "RADIAL") k2 = p[4];
  } else {
    fx = p[0];
    fy = p[1];
    cx = p[2];
    cy = p[3];
    if (model == "OPENCV") k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7];
  }
  const double u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
  const double radial = k1 * r2 + k2 * r2 * r2;
  const double du = u * radial + 2 * p1 * uv + p2 * (r2 + 2 * u2);
  const double dv = v * radial + 2 * p2 * uv + p1 * (r2 + 2 * v2);
  return {fx * (u + du) + cx, fy * (v + dv) + cy};
}

TEST(ColmapText, EveryModelProjectsAsColmapDoes) {
  const std::vector<std::pair<std::string, std::vector<double>>> models = {
      {"SIMPLE_PINHOLE", {500, 320, 240}},
      {"PINHOLE", {500, 510, 321, 239}},
      {"SIMPLE_RADIAL", {500, 320, 240, -0.1}},
      {"RADIAL", {500, 320, 240, -0.1, 0.02}},
      {"OPENCV", {500, 510, 321, 239, -0.1, 0.02, 0.001, -0.002}},
  };
  TempDir dir;
  std::string cameras_txt = "# CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n", images_txt = "# two lines per image\n";
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  for (size_t i = 0; i < models.size(); ++i) {
    cameras_txt += std::to_string(i + 1) + " " + models[i].first + " 640 480";
    for (double v : models[i].second) cameras_txt += " " + std::to_string(v);
    cameras_txt += "\n";
    images_txt += std::to_string(10 + i) + " " + std::to_string(q.w()) + " " + std::to_string(q.x()) + " " +
                  std::to_string(q.y()) + " " + std::to_string(q.z()) + " 0.1 -0.2 3.0 " + std::to_string(i + 1) +
                  " view" + std::to_string(i) + ".jpg\n" + (i % 2 ? "1.0 2.0 -1 3.0 4.0 7\n" : "\n");
  }
  WriteText(dir / "m/cameras.txt", cameras_txt);
  WriteText(dir / "m/images.txt", images_txt);
  const auto cams = ReadColmapText(dir / "m/images.txt");  // a file inside the model also works
  ASSERT_EQ(cams.size(), models.size());
  const Eigen::Quaterniond q_read(Eigen::Quaterniond(std::stod(std::to_string(q.w())), std::stod(std::to_string(q.x())),
                                                     std::stod(std::to_string(q.y())), std::stod(std::to_string(q.z())))
                                      .normalized());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (size_t i = 0; i < cams.size(); ++i) {
    SCOPED_TRACE(models[i].first);
    EXPECT_EQ(cams[i].name, "view" + std::to_string(i));
    EXPECT_EQ(cams[i].image_width, 640);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d in_cam(u(rng), u(rng), 1.0);
      const Eigen::Vector3d world = q_read.toRotationMatrix().transpose() * (in_cam - Eigen::Vector3d(0.1, -0.2, 3.0));
      const Eigen::Vector2d ours = cams[i].Project(world).value();
      const Eigen::Vector2d colmap = ColmapProject(models[i].first, models[i].second, in_cam);
      EXPECT_NEAR((ours + Eigen::Vector2d(0.5, 0.5) - colmap).norm(), 0.0, 1e-9);
    }
  }
}

TEST(ColmapText, BadModelsAndReferencesNameTheFileAndLine) {
  TempDir dir;
  WriteText(dir / "m/cameras.txt", "# header\n1 FISHEYE 640 480 1 2 3 4\n");
  WriteText(dir / "m/images.txt", "1 1 0 0 0 0 0 0 1 a.png\n\n");
  std::string msg = InputErrorOf([&] { ReadColmapText(dir / "m"); });
  EXPECT_CONTAINS(msg, "cameras.txt:2");
  EXPECT_CONTAINS(msg, "FISHEYE");

  WriteText(dir / "m/cameras.txt", "1 PINHOLE 640 480 500 500 320\n");
  msg = InputErrorOf([&] { ReadColmapText(dir / "m"); });
  EXPECT_CONTAINS(msg, "cameras.txt:1");
  EXPECT_CONTAINS(msg, "needs 4 parameters");

  WriteText(dir / "m/cameras.txt", "1 PINHOLE 640 480 500 500 320 240\n");
  WriteText(dir / "m/images.txt", "1 1 0 0 0 0 0 0 7 a.png\n\n");
  msg = InputErrorOf([&] { ReadColmapText(dir / "m"); });
  EXPECT_CONTAINS(msg, "images.txt:1");
  EXPECT_CONTAINS(msg, "CAMERA_ID 7");

  WriteText(dir / "m/images.txt", "1 1 0 0 0 0 0 nan 1 a.png\n\n");
  msg = InputErrorOf([&] { ReadColmapText(dir / "m"); });
  EXPECT_CONTAINS(msg, "'a'");
  EXPECT_CONTAINS(msg, "t contains NaN");

  msg = InputErrorOf([&] { ReadColmapText(dir / "missing"); });
  EXPECT_CONTAINS(msg, "missing/cameras.txt");
}

// --- Projection matrices and RQ -----------------------------------------------------------------

TEST(CameraFromProjectionMatrix, RecoversKRtOfAKnownCameraFromAnyScaleAndSign) {
  Camera known;
  known.K << 800, 1.25, 330, 0, 790, 250, 0, 0, 1;
  known.cam_from_world_R = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  known.cam_from_world_t << 0.3, -1.2, 4.5;
  for (double scale : {1.0, 3.7, -0.02, -250.0}) {
    SCOPED_TRACE(scale);
    const Camera got = CameraFromProjectionMatrix(scale * known.ProjectionMatrix(), "k", 640, 480);
    EXPECT_TRUE(RelNear(got.K, known.K, 1e-12));
    EXPECT_TRUE(RelNear(got.cam_from_world_R, known.cam_from_world_R, 1e-12));
    EXPECT_TRUE(RelNear(got.cam_from_world_t, known.cam_from_world_t, 1e-12));
    EXPECT_NEAR(got.cam_from_world_R.determinant(), 1.0, 1e-12);
    EXPECT_EQ(got.image_width, 640);
    EXPECT_NO_THROW(got.Validate("test"));
  }
}

TEST(CameraFromProjectionMatrix, RejectsASingularLeftBlock) {
  Eigen::Matrix<double, 3, 4> P;
  P << 1, 2, 3, 4, 2, 4, 6, 8, 0, 0, 1, 1;  // rows 0 and 1 are parallel
  const std::string msg = InputErrorOf([&] { CameraFromProjectionMatrix(P, "bad", 10, 10); });
  EXPECT_CONTAINS(msg, "'bad'");
  EXPECT_CONTAINS(msg, "singular");
}

TEST(ProjectionMatrices, MalformedLinesNameTheFileLineAndCamera) {
  TempDir dir;
  WriteText(dir / "p.P", "# comment\nc0 640 480 1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_CONTAINS(InputErrorOf([&] { ReadProjectionMatrices(dir / "p.P"); }), "p.P:2");
  WriteText(dir / "p.P", "c0 640 480 1 0 0 0 0 1 0 0 0 0 1 x\n");
  const std::string msg = InputErrorOf([&] { ReadProjectionMatrices(dir / "p.P"); });
  EXPECT_CONTAINS(msg, "p.P:1");
  EXPECT_CONTAINS(msg, "'c0'");
  EXPECT_CONTAINS(msg, "'x'");
  WriteText(dir / "p.P", "c0 640 480 1 0 0 0 0 1 0 0 0 0 0 1\n");
  EXPECT_CONTAINS(InputErrorOf([&] { ReadProjectionMatrices(dir / "p.P"); }), "singular");
}

// --- Middlebury ---------------------------------------------------------------------------------

TEST(MiddleburyPar, MalformedFilesNameTheFileAndLine) {
  TempDir dir;
  WriteText(dir / "a_par.txt", "2\nv1.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0 1 0 0 1\n");
  std::string msg = InputErrorOf([&] { ReadMiddleburyPar(dir / "a_par.txt", 10, 10); });
  EXPECT_CONTAINS(msg, "a_par.txt");
  EXPECT_CONTAINS(msg, "says 2 cameras but 1");
  WriteText(dir / "a_par.txt", "1\nv1.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0 1 0 0\n");
  msg = InputErrorOf([&] { ReadMiddleburyPar(dir / "a_par.txt", 10, 10); });
  EXPECT_CONTAINS(msg, "a_par.txt:2");
  EXPECT_CONTAINS(msg, "22 fields");
  WriteText(dir / "a_par.txt", "1\nv1.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0.5 1 0 0 1\n");
  msg = InputErrorOf([&] { ReadMiddleburyPar(dir / "a_par.txt", 10, 10); });
  EXPECT_CONTAINS(msg, "'v1'");
  EXPECT_CONTAINS(msg, "not orthonormal");
}

TEST(MiddleburyPar, DinoSparseRingImportMatchesTheContractCalibration) {
  const fs::path root = fs::path(OBSCURA_SHARED_DIR) / "data/real/middlebury-dinoSparseRing";
  if (!fs::exists(root / "dinoSparseRing/dinoSR_par.txt")) GTEST_SKIP() << "shared data not found at " << root;
  const auto imported = ReadCalibration(root / "dinoSparseRing/dinoSR_par.txt",
                                        GuessCalibFormat(root / "dinoSparseRing/dinoSR_par.txt"));
  const auto contract = ReadCamerasOpenCv(root / "contract/calib/cameras.yaml");
  ASSERT_EQ(imported.size(), 16u);
  ExpectSameCameras(contract, imported, 1e-9);
}

// --- Format names and guesses -------------------------------------------------------------------

TEST(CalibFormatGuess, FromExtensionNameAndContents) {
  TempDir dir;
  EXPECT_EQ(GuessCalibFormat("a/cameras.yaml"), CalibFormat::kOpenCvYaml);
  EXPECT_EQ(GuessCalibFormat("a/cameras.YML"), CalibFormat::kOpenCvYaml);
  EXPECT_EQ(GuessCalibFormat("a/cameras.xml"), CalibFormat::kOpenCvYaml);
  EXPECT_EQ(GuessCalibFormat("x/dinoSR_par.txt"), CalibFormat::kMiddleburyPar);
  EXPECT_EQ(GuessCalibFormat("x/sparse/0/cameras.txt"), CalibFormat::kColmapText);
  EXPECT_EQ(GuessCalibFormat("x/sparse/0/images.txt"), CalibFormat::kColmapText);
  EXPECT_EQ(GuessCalibFormat(dir.path()), CalibFormat::kColmapText);
  EXPECT_EQ(GuessCalibFormat(dir / "new_model"), CalibFormat::kColmapText);
  EXPECT_EQ(GuessCalibFormat("x/cams.P"), CalibFormat::kProjectionMatrices);
  EXPECT_EQ(GuessCalibFormat(dir / "new.txt"), CalibFormat::kProjectionMatrices);
  WriteText(dir / "mb.txt", "1\nv.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0 1 0 0 1\n");
  EXPECT_EQ(GuessCalibFormat(dir / "mb.txt"), CalibFormat::kMiddleburyPar);
  WriteText(dir / "pm.txt", "# c\nc0 640 480 1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_EQ(GuessCalibFormat(dir / "pm.txt"), CalibFormat::kProjectionMatrices);
  WriteText(dir / "junk.txt", "hello world\n");
  EXPECT_THROW(GuessCalibFormat(dir / "junk.txt"), UsageError);
  EXPECT_THROW(GuessCalibFormat("x/cams.bin"), UsageError);
}

TEST(CalibFormatParse, KnownNamesAndUsageErrorOtherwise) {
  EXPECT_EQ(ParseCalibFormat("opencv"), CalibFormat::kOpenCvYaml);
  EXPECT_EQ(ParseCalibFormat("middlebury"), CalibFormat::kMiddleburyPar);
  EXPECT_EQ(ParseCalibFormat("COLMAP"), CalibFormat::kColmapText);
  EXPECT_EQ(ParseCalibFormat("pmatrix"), CalibFormat::kProjectionMatrices);
  EXPECT_THROW(ParseCalibFormat("bundler"), UsageError);
}

}  // namespace
}  // namespace obscura
