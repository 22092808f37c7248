// SPDX-License-Identifier: Apache-2.0
/// @file bad_corpus_test.cc
/// @brief The bad-input corpus (tests/data/bad/, written by make_corpus.py) and the generated
///        bad images, videos and masks, each given to `obscura reconstruct` on the tiny dataset:
///        exit 3, the culprit named (file, key, camera, frame), no run.json, no map, no temporary.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli/refusal.h"
#include "core/test_dataset.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::ExpectRefused;
using testing::RunObscura;

const fs::path kCorpus = fs::path(OBSCURA_SOURCE_DIR) / "tests/data/bad";

class BadCorpus : public ::testing::Test {
 protected:
  void SetUp() override { scene_ = testing::WriteTinyDataset(dir_.path()); }

  std::vector<std::string> Reconstruct(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"reconstruct", scene_.string(), "--out", out().string(), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  fs::path out() const { return dir_ / "out"; }
  void Install(const std::string& corpus_file, const std::string& dest) const {
    fs::create_directories((dir_ / dest).parent_path());
    fs::copy_file(kCorpus / corpus_file, dir_ / dest, fs::copy_options::overwrite_existing);
  }
  void Refused(const std::vector<std::string>& needles, std::vector<std::string> extra = {}) const {
    ExpectRefused(Reconstruct(std::move(extra)), needles, out());
  }
  /// Rewrites every frame as JPEG and points the scene at them.
  void UseJpegFrames() {
    for (const auto& e : fs::recursive_directory_iterator(dir_ / "frames")) {
      if (e.path().extension() != ".png") continue;
      cv::Mat img = cv::imread(e.path().string());
      cv::imwrite(fs::path(e.path()).replace_extension(".jpg").string(), img);
    }
    std::string s = testing::ReadText(scene_);
    s.replace(s.find("{frame:06d}.png\"\nbackground"), 15, "{frame:06d}.jpg");
    testing::WriteText(scene_, s);
  }
  /// Writes masks/<camera>/NNNNNN.png (a disc) and adds `masks` to the scene.
  void AddMasks() {
    for (const char* cam : {"cam0", "cam1", "cam2"})
      for (int f = 0; f < 3; ++f) {
        cv::Mat m(24, 32, CV_8UC1, cv::Scalar(0));
        cv::circle(m, {16, 12}, 6, cv::Scalar(255), -1);
        WriteMask(cam, f, m);
      }
    testing::WriteText(scene_, testing::ReadText(scene_) + "masks: \"masks/{camera}/{frame:06d}.png\"\n");
  }
  void WriteMask(const std::string& cam, int frame, const cv::Mat& m) const {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", frame);
    fs::create_directories(dir_ / "masks" / cam);
    cv::imwrite((dir_ / "masks" / cam / name).string(), m);
  }
  void Truncate(const fs::path& file, double keep_fraction) const {
    const auto size = fs::file_size(file);
    fs::resize_file(file, static_cast<uintmax_t>(size * keep_fraction));
  }

  testing::TempDir dir_{"obscura_bad_corpus_"};
  fs::path scene_;
};

TEST_F(BadCorpus, TheUnbrokenTinyDatasetReconstructs) {
  // Every refusal below is caused by its one defect: the dataset itself is accepted.
  const testing::RunResult r = RunObscura(Reconstruct());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out() / "run.json"));
}

// --- calibration corpus (calib/*.yaml installed as calib/cameras.yaml) ----------------------------

struct CalibCase {
  const char* file;
  std::vector<std::string> needles;
};

class BadCalibration : public BadCorpus, public ::testing::WithParamInterface<CalibCase> {};

TEST_P(BadCalibration, IsRefusedNamingTheFileAndTheCamera) {
  Install("calib/" + std::string(GetParam().file), "calib/cameras.yaml");
  std::vector<std::string> needles = GetParam().needles;
  needles.push_back("cameras.yaml");
  Refused(needles);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadCalibration,
    ::testing::Values(CalibCase{"nan_rotation.yaml", {"'cam1'", "R contains NaN or inf"}},
                      CalibCase{"inf_translation.yaml", {"'cam2'", "t contains NaN or inf"}},
                      CalibCase{"non_orthonormal_rotation.yaml", {"'cam0'", "R is not orthonormal"}},
                      CalibCase{"singular_k.yaml", {"'cam2'", "K is singular"}},
                      CalibCase{"duplicate_camera_name.yaml", {"'cam1'", "duplicate camera name"}},
                      CalibCase{"camera_facing_away.yaml", {"camera 'cam1'", "faces away from the volume"}},
                      CalibCase{"camera_seeing_none.yaml", {"camera 'cam1'", "sees none of the volume"}},
                      CalibCase{"wrong_type_image_width.yaml", {"'cam0'", "image_width"}}),
    [](const auto& info) { return fs::path(info.param.file).stem().string(); });

// --- scene corpus (scene/*.yaml installed as scene.yaml) -------------------------------------------

struct SceneCase {
  const char* file;
  std::vector<std::string> needles;
};

class BadScene : public BadCorpus, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(BadScene, IsRefusedNamingTheFileAndTheKey) {
  Install("scene/" + std::string(GetParam().file), "scene.yaml");
  std::vector<std::string> needles = GetParam().needles;
  needles.push_back("scene.yaml");
  Refused(needles);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadScene,
    ::testing::Values(SceneCase{"empty_volume.yaml", {"key 'volume'", "max > min"}},
                      SceneCase{"inverted_volume.yaml", {"key 'volume'", "max > min"}},
                      SceneCase{"terabyte_voxel_size.yaml", {"key 'voxel_size'", "voxel budget", "--max-voxels"}},
                      SceneCase{"overflowing_voxel_size.yaml", {"key 'voxel_size'", "at most 2^30 per axis"}},
                      SceneCase{"nan_voxel_size.yaml", {"key 'voxel_size'", "finite"}},
                      SceneCase{"wrong_type_volume.yaml", {"key 'volume'", "expected a map"}},
                      SceneCase{"wrong_type_cameras.yaml", {"key 'cameras'", "list"}},
                      SceneCase{"wrong_type_fps.yaml", {"key 'fps'", "expected a number"}},
                      SceneCase{"unknown_key.yaml", {"key 'voxelsize'", "unknown key"}},
                      SceneCase{"duplicate_camera_in_scene.yaml", {"key 'cameras'", "'cam0' is listed twice"}},
                      SceneCase{"duplicate_key.yaml", {"key 'fps'", "given twice"}},
                      SceneCase{"frame_range_past_the_frames.yaml", {"camera 'cam0'", "frame 3", "not found"}}),
    [](const auto& info) { return fs::path(info.param.file).stem().string(); });

// --- images, videos, masks --------------------------------------------------------------------------

TEST_F(BadCorpus, TruncatedPngInTheMiddleOfTheSequence) {
  Install("image/truncated.png", "frames/cam1/000001.png");
  Refused({"frames/cam1/000001.png", "camera 'cam1'", "frame 1", "truncated PNG"});
}

TEST_F(BadCorpus, PngWithACorruptChunk) {
  Install("image/corrupt_crc.png", "frames/cam2/000002.png");
  Refused({"frames/cam2/000002.png", "camera 'cam2'", "frame 2", "unreadable image"});
}

TEST_F(BadCorpus, EmptyPng) {
  Install("image/empty.png", "frames/cam0/000001.png");
  Refused({"frames/cam0/000001.png", "frame 1", "empty file"});
}

TEST_F(BadCorpus, TruncatedBackgroundFrame) {
  Truncate(dir_ / "background/cam2/000001.png", 0.6);
  Refused({"background/cam2/000001.png", "camera 'cam2'", "frame 1", "truncated PNG"});
}

TEST_F(BadCorpus, TruncatedJpeg) {
  UseJpegFrames();
  Truncate(dir_ / "frames/cam0/000002.jpg", 0.5);
  Refused({"frames/cam0/000002.jpg", "camera 'cam0'", "frame 2", "truncated JPEG"});
}

TEST_F(BadCorpus, NotAJpeg) {
  UseJpegFrames();
  Install("image/not_an_image.jpg", "frames/cam1/000001.jpg");
  Refused({"frames/cam1/000001.jpg", "camera 'cam1'", "frame 1", "unreadable image"});
}

TEST_F(BadCorpus, ImageSizeChangesInTheMiddleOfTheSequence) {
  cv::imwrite((dir_ / "frames/cam0/000002.png").string(), cv::Mat(30, 40, CV_8UC3, cv::Scalar(9, 9, 9)));
  Refused({"frames/cam0/000002.png", "camera 'cam0'", "frame 2", "image is 40x30 but the calibration says 32x24"});
}

TEST_F(BadCorpus, MissingFrameInTheMiddleIsRefusedBeforeAnyOutput) {
  fs::remove(dir_ / "frames/cam1/000001.png");
  Refused({"frames/cam1/000001.png", "camera 'cam1'", "frame 1", "not found"});
  EXPECT_FALSE(fs::exists(out() / "frames")) << "checked before the frame loop";
}

TEST_F(BadCorpus, MissingBackgroundFrame) {
  fs::remove(dir_ / "background/cam2/000001.png");
  Refused({"background/cam2/000001.png", "camera 'cam2'", "not found"});
}

/// Writes frames/<camera>.avi (MJPG) from the PNG frames; false if this OpenCV cannot write video.
bool WriteVideos(const fs::path& root) {
  for (const char* cam : {"cam0", "cam1", "cam2"}) {
    cv::VideoWriter w((root / "frames" / (std::string(cam) + ".avi")).string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      25, cv::Size(32, 24));
    if (!w.isOpened()) return false;
    for (int f = 0; f < 3; ++f) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      w.write(cv::imread((root / "frames" / cam / name).string()));
    }
  }
  return true;
}

TEST_F(BadCorpus, CorruptVideo) {
  if (!WriteVideos(dir_.path())) GTEST_SKIP() << "this OpenCV cannot write MJPG video";
  std::string s = testing::ReadText(scene_);
  s.replace(s.find("frames/{camera}/{frame:06d}.png"), 31, "frames/{camera}.avi");
  testing::WriteText(scene_, s);
  ASSERT_EQ(RunObscura({"info", scene_.string()}).exit_code, 0) << "the video dataset itself is valid";
  testing::WriteText(dir_ / "frames/cam1.avi", "RIFF, but not really a video\n");
  Refused({"frames/cam1.avi", "camera 'cam1'"});
}

TEST_F(BadCorpus, TruncatedVideo) {
  if (!WriteVideos(dir_.path())) GTEST_SKIP() << "this OpenCV cannot write MJPG video";
  std::string s = testing::ReadText(scene_);
  s.replace(s.find("frames/{camera}/{frame:06d}.png"), 31, "frames/{camera}.avi");
  testing::WriteText(scene_, s);
  Truncate(dir_ / "frames/cam2.avi", 0.55);
  Refused({"frames/cam2.avi", "camera 'cam2'"});
}

TEST_F(BadCorpus, MaskOfTheWrongSize) {
  AddMasks();
  WriteMask("cam1", 1, cv::Mat(12, 16, CV_8UC1, cv::Scalar(255)));
  Refused({"masks/cam1/000001.png", "camera 'cam1'", "frame 1", "image is 16x12"});
}

TEST_F(BadCorpus, MaskOfTheWrongBitDepth) {
  AddMasks();
  WriteMask("cam2", 0, cv::Mat(24, 32, CV_16UC1, cv::Scalar(65535)));
  Refused({"masks/cam2/000000.png", "camera 'cam2'", "frame 0", "16-bit depth, expected 8-bit"});
}

TEST_F(BadCorpus, MissingMask) {
  AddMasks();
  fs::remove(dir_ / "masks/cam0/000002.png");
  Refused({"masks/cam0/000002.png", "camera 'cam0'", "frame 2", "not found"});
}

// --- resource limits ---------------------------------------------------------------------------------

TEST_F(BadCorpus, JobOverTheMemoryBudgetIsRefusedWithTheEstimateAndTheOption) {
  Refused({"scene.yaml", "key 'voxel_size'", "could need", "GiB", "over the memory budget", "--memory-budget"},
          {"--memory-budget", "0.0001"});
}

TEST_F(BadCorpus, JobOverTheVoxelBudgetIsRefused) {
  Refused({"scene.yaml", "1.33e+03 voxels", "voxel budget of 1e+03", "--max-voxels"}, {"--max-voxels", "1000"});
}

}  // namespace
}  // namespace obscura
