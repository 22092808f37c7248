// SPDX-License-Identifier: Apache-2.0
/// @file bad_input_test.cc
/// @brief One test per kind of bad input: `obscura` must exit with 3 and name the culprit (file,
/// key, camera, frame). Each test starts from a small valid generated dataset and breaks one thing.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/run_obscura.h"
#include "core/test_dataset.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::RunObscura;
using testing::RunResult;
using testing::TempDir;
using testing::WriteText;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::WriteTinyDataset(dir_.path());
    cameras_ = testing::RingCameras(3, 32, 24);
    // Sanity: the unbroken dataset is accepted, so every failure below is caused by the one change.
    const RunResult ok = RunObscura({"info", scene_.string()});
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
  }

  /// Runs `obscura info <scene>` and expects exit 3 with every needle in stderr.
  void ExpectBadInput(const std::vector<std::string>& needles, std::vector<std::string> args = {}) {
    if (args.empty()) args = {"info", scene_.string()};
    const RunResult r = RunObscura(args);
    EXPECT_EQ(r.exit_code, kExitBadInput) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << "nothing may be printed on stdout for bad input: " << r.out;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "stderr lacks '" << n << "': " << r.err;
  }

  void ReplaceInScene(const std::string& from, const std::string& to) {
    std::string s = testing::ReadText(scene_);
    const size_t at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    WriteText(scene_, s);
  }

  /// Writes calib/cameras.yaml with cv::FileStorage, replacing (or adding) `key` of camera
  /// `index` by `value`; used for content that WriteCamerasOpenCv would never produce.
  void WriteCalibWith(size_t index, const std::string& key, const cv::Mat& value) {
    cv::FileStorage out((dir_ / "calib/cameras.yaml").string(), cv::FileStorage::WRITE);
    out << "cameras" << "[";
    for (size_t i = 0; i < cameras_.size(); ++i) {
      const Camera& c = cameras_[i];
      std::map<std::string, cv::Mat> m;
      Eigen::Matrix<double, 1, 5> d = c.dist.transpose();
      cv::eigen2cv(c.K, m["K"]);
      cv::eigen2cv(d, m["dist"]);
      cv::eigen2cv(c.cam_from_world_R, m["R"]);
      cv::eigen2cv(c.cam_from_world_t, m["t"]);
      if (i == index) m[key] = value;
      out << "{" << "name" << c.name << "image_width" << c.image_width << "image_height" << c.image_height;
      for (const auto& kv : m) out << kv.first << kv.second;
      out << "}";
    }
    out << "]";
  }

  /// Rewrites the calibration with camera `index` modified by `edit` (through WriteCamerasOpenCv).
  template <typename Edit>
  void EditCamera(size_t index, Edit edit) {
    std::vector<Camera> cams = cameras_;
    edit(cams[index]);
    WriteCamerasOpenCv(dir_ / "calib/cameras.yaml", cams);
  }

  TempDir dir_;
  fs::path scene_;
  std::vector<Camera> cameras_;
};

TEST_F(BadInput, MissingSceneFile) {
  ExpectBadInput({"nowhere/scene.yaml", "not found"}, {"info", (dir_ / "nowhere/scene.yaml").string()});
}

TEST_F(BadInput, MalformedSceneYaml) {
  WriteText(scene_, "name: tiny\nvolume: {min: [0, 0, 0], max: [1, 1\n");
  ExpectBadInput({"scene.yaml", "malformed YAML"});
}

TEST_F(BadInput, UnknownKeyInScene) {
  ReplaceInScene("voxel_size: 0.1", "voxel_sise: 0.1");
  ExpectBadInput({"scene.yaml", "key 'voxel_sise'", "unknown key"});
}

TEST_F(BadInput, UnknownKeyInsideVolume) {
  ReplaceInScene("  max: [0.5, 0.5, 1.0]", "  max: [0.5, 0.5, 1.0]\n  maximum: 2");
  ExpectBadInput({"scene.yaml", "key 'volume.maximum'"});
}

TEST_F(BadInput, WrongTypeForVoxelSize) {
  ReplaceInScene("voxel_size: 0.1", "voxel_size: \"abc\"");
  ExpectBadInput({"scene.yaml", "key 'voxel_size'", "expected a number"});
}

TEST_F(BadInput, WrongTypeForFrameRange) {
  ReplaceInScene("frame_range: [0, 2]", "frame_range: [0, two]");
  ExpectBadInput({"scene.yaml", "key 'frame_range'", "integer"});
}

TEST_F(BadInput, MissingCalibrationFile) {
  fs::remove(dir_ / "calib/cameras.yaml");
  ExpectBadInput({"calib/cameras.yaml", "not found"});
}

TEST_F(BadInput, MalformedCalibrationYaml) {
  WriteText(dir_ / "calib/cameras.yaml", "%YAML:1.0\n---\ncameras:\n  - { name: cam0, K: [1, 2\n");
  ExpectBadInput({"calib/cameras.yaml"});
}

TEST_F(BadInput, UnknownKeyInCalibration) {
  WriteCalibWith(1, "distortion", cv::Mat::zeros(1, 5, CV_64F));
  ExpectBadInput({"calib/cameras.yaml", "'cam1'", "unknown key 'distortion'"});
}

TEST_F(BadInput, WrongMatrixSizeOfK) {
  WriteCalibWith(1, "K", (cv::Mat_<double>(2, 3) << 32, 0, 15.5, 0, 32, 11.5));
  ExpectBadInput({"calib/cameras.yaml", "'cam1'", "key 'K' must be a 3x3 matrix, got 2x3"});
}

TEST_F(BadInput, WrongMatrixSizeOfT) {
  WriteCalibWith(2, "t", cv::Mat::zeros(1, 2, CV_64F));
  ExpectBadInput({"calib/cameras.yaml", "'cam2'", "key 't' must be a 3x1 matrix"});
}

TEST_F(BadInput, NanInR) {
  EditCamera(1, [](Camera& c) { c.cam_from_world_R(1, 2) = std::numeric_limits<double>::quiet_NaN(); });
  ExpectBadInput({"calib/cameras.yaml", "'cam1'", "R contains NaN or inf"});
}

TEST_F(BadInput, InfInT) {
  EditCamera(2, [](Camera& c) { c.cam_from_world_t[0] = -std::numeric_limits<double>::infinity(); });
  ExpectBadInput({"calib/cameras.yaml", "'cam2'", "t contains NaN or inf"});
}

TEST_F(BadInput, NonOrthonormalR) {
  EditCamera(0, [](Camera& c) { c.cam_from_world_R *= 1.01; });
  ExpectBadInput({"calib/cameras.yaml", "'cam0'", "R is not orthonormal"});
}

TEST_F(BadInput, ReflectionInsteadOfRotation) {
  EditCamera(0, [](Camera& c) { c.cam_from_world_R.row(0) *= -1; });
  ExpectBadInput({"calib/cameras.yaml", "'cam0'", "determinant -1"});
}

TEST_F(BadInput, SingularK) {
  EditCamera(2, [](Camera& c) { c.K(1, 1) = 0; });
  ExpectBadInput({"calib/cameras.yaml", "'cam2'", "K is singular"});
}

TEST_F(BadInput, CameraListedInSceneButNotInCalibration) {
  WriteText(scene_, testing::ReadText(scene_) + "cameras: [cam0, cam7]\n");
  ExpectBadInput({"scene.yaml", "key 'cameras'", "'cam7'"});
}

TEST_F(BadInput, ImageSizeDoesNotMatchTheCalibration) {
  EditCamera(1, [](Camera& c) {
    c.image_width = 40;
    c.image_height = 30;
  });
  ExpectBadInput({"frames/cam1/000000.png", "camera 'cam1'", "image is 32x24 but the calibration says 40x30"});
}

TEST_F(BadInput, FirstFrameMissing) {
  fs::remove(dir_ / "frames/cam2/000000.png");
  ExpectBadInput({"frames/cam2/000000.png", "camera 'cam2'", "frame 0", "not found"});
}

TEST_F(BadInput, FirstBackgroundFrameMissing) {
  fs::remove(dir_ / "background/cam1/000000.png");
  ExpectBadInput({"background/cam1/000000.png", "background: camera 'cam1'", "not found"});
}

TEST_F(BadInput, UnreadableFirstFrame) {
  WriteText(dir_ / "frames/cam0/000000.png", "not an image");
  ExpectBadInput({"frames/cam0/000000.png", "unreadable image"});
}

TEST_F(BadInput, ConvertCalibMissingInput) {
  ExpectBadInput({"nothere.yaml", "not found"},
                 {"convert-calib", (dir_ / "nothere.yaml").string(), (dir_ / "out.yaml").string()});
  EXPECT_FALSE(fs::exists(dir_ / "out.yaml"));
}

TEST_F(BadInput, ConvertCalibMalformedMiddleburyLine) {
  WriteText(dir_ / "bad_par.txt", "1\nv.png 1 0 0 0 1 0 0 0 1 1 0 0 0 1 0 0 0 one 0 0 1\n");
  ExpectBadInput({"bad_par.txt:2", "camera 'v'", "'one'"},
                 {"convert-calib", (dir_ / "bad_par.txt").string(), (dir_ / "out.yaml").string(), "--width", "8",
                  "--height", "8"});
  EXPECT_FALSE(fs::exists(dir_ / "out.yaml"));
}

TEST_F(BadInput, ConvertCalibDistortionIntoMiddleburyIsRefused) {
  EditCamera(1, [](Camera& c) { c.dist[0] = -0.1; });
  ExpectBadInput({"out_par.txt", "camera 'cam1'", "distortion"},
                 {"convert-calib", (dir_ / "calib/cameras.yaml").string(), (dir_ / "out_par.txt").string()});
  EXPECT_FALSE(fs::exists(dir_ / "out_par.txt")) << "no half-written output";
}

TEST_F(BadInput, ConvertCalibBadCalibrationNamesTheCamera) {
  EditCamera(2, [](Camera& c) { c.cam_from_world_t[1] = std::numeric_limits<double>::quiet_NaN(); });
  ExpectBadInput({"calib/cameras.yaml", "'cam2'", "t contains NaN"},
                 {"convert-calib", (dir_ / "calib/cameras.yaml").string(), (dir_ / "out").string()});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace obscura
