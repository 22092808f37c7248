// SPDX-License-Identifier: Apache-2.0
/// @file fuzz_regression_test.cc
/// @brief Every input a fuzz target (fuzz/) found a crash, leak or hang with, now an InputError:
///        tests/data/bad/fuzz/<target>_<what>.* (docs/robustness.md lists them).
#include <gtest/gtest.h>

#include <chrono>

#include "core/test_dataset.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

const fs::path kFuzz = fs::path(OBSCURA_SOURCE_DIR) / "tests/data/bad/fuzz";

TEST(FuzzRegression, CalibrationOfTheWrongShapeIsAnInputError) {
  // fuzz_calibration: a document whose root is not a map made cv::FileStorage::operator[] throw
  // cv::Exception out of ReadCamerasOpenCv (exit 1 instead of 3).
  EXPECT_THROW(ReadCamerasOpenCv(kFuzz / "calibration_wrong_shape.yaml"), InputError);
}

TEST(FuzzRegression, BackgroundThatIsNoFileIsRefusedAtOnce) {
  // fuzz_scene: `background: "b.png"` (no {frame}: a video) that does not exist made OpenCV try
  // every capture backend, camera devices included: 16 s and a libusb leak per load.
  testing::TempDir dir("obscura_fuzz_regression_");
  testing::WriteTinyDataset(dir.path());
  fs::copy_file(kFuzz / "scene_background_not_a_video.yaml", dir / "scene.yaml", fs::copy_options::overwrite_existing);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    LoadScene(dir / "scene.yaml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("background"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

TEST(FuzzRegression, HugeFramePaddingIsAnInputError) {
  // {frame:0<huge>d}: std::stoi threw std::out_of_range (exit 1); a width is two digits at most.
  testing::TempDir dir("obscura_fuzz_regression_");
  const fs::path scene = testing::WriteTinyDataset(dir.path());
  std::string s = testing::ReadText(scene);
  s.replace(s.find("{frame:06d}.png\"\nbackground"), 11, "{frame:099999999999d}");
  testing::WriteText(scene, s);
  EXPECT_THROW(LoadScene(scene), InputError);
}

}  // namespace
}  // namespace obscura
