// SPDX-License-Identifier: Apache-2.0
/// @file scene_test.cc
/// @brief scene.yaml loading: the documented defaults (config/scene.defaults.yaml, docs/scene.md)
/// and validation errors that name the file and the key.
#include <gtest/gtest.h>

#include <sstream>

#include "core/test_dataset.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteText;

TEST(LoadScene, FullySpecifiedTinyDataset) {
  TempDir dir;
  const Scene s = LoadScene(testing::WriteTinyDataset(dir.path()));
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.cameras.size(), 3u);
  EXPECT_EQ(s.frame_range.first, 0);
  EXPECT_EQ(s.frame_range.last, 2);
  ASSERT_TRUE(s.background_range.has_value());
  EXPECT_EQ(s.background_range->Count(), 2);
  EXPECT_DOUBLE_EQ(s.fps, 25.0);
  EXPECT_DOUBLE_EQ(s.TimeOfFrame(50), 2.0);
  EXPECT_DOUBLE_EQ(s.volume.voxel_size_m, 0.1);
  EXPECT_EQ(s.volume.VoxelCount(), 11 * 11 * 11);
  EXPECT_EQ(s.CameraIndex("cam2"), 2);
  EXPECT_EQ(s.CameraIndex("nope"), -1);
}

TEST(LoadScene, MinimalSceneGetsTheDocumentedDefaults) {
  TempDir dir;
  testing::WriteTinyDataset(dir / "plaza");
  WriteText(dir / "plaza/scene.yaml", "volume: {min: [-0.5, -0.5, 0], max: [0.5, 0.5, 1]}\n");
  const Scene s = LoadScene(dir / "plaza/scene.yaml");
  EXPECT_EQ(s.name, "plaza") << "name defaults to the folder name";
  EXPECT_EQ(s.calibration_file, (dir / "plaza/calib/cameras.yaml").lexically_normal());
  EXPECT_EQ(s.cameras.size(), 3u) << "cameras default to all in the calibration";
  EXPECT_EQ(s.frames, "frames/{camera}/{frame:06d}.png");
  ASSERT_TRUE(s.background.has_value()) << "background/ exists, so it is used";
  EXPECT_EQ(*s.background, "background/{camera}/{frame:06d}.png");
  EXPECT_FALSE(s.masks.has_value());
  EXPECT_EQ(s.frame_range.first, 0);
  EXPECT_EQ(s.frame_range.last, 2) << "every consecutive frame of the first camera";
  EXPECT_EQ(s.background_range->last, 1);
  EXPECT_DOUBLE_EQ(s.fps, 10.0);
  EXPECT_DOUBLE_EQ(s.ground_z, 0.0);
  EXPECT_DOUBLE_EQ(s.volume.voxel_size_m, 0.02);
  EXPECT_TRUE(s.objects.empty());
}

TEST(LoadScene, DefaultsFileEqualsTheBuiltInDefaults) {
  // config/scene.defaults.yaml spells out every default; loading it must give the same scene as
  // a file that states only the (required) volume.
  TempDir dir;
  testing::WriteTinyDataset(dir.path());
  fs::copy_file(fs::path(OBSCURA_SOURCE_DIR) / "config/scene.defaults.yaml", dir / "scene.yaml",
                fs::copy_options::overwrite_existing);
  const Scene with_defaults = LoadScene(dir / "scene.yaml");
  const VolumeSpec& v = with_defaults.volume;
  std::ostringstream minimal;
  minimal.precision(17);
  minimal << "volume: {min: [" << v.min_m.x() << ", " << v.min_m.y() << ", " << v.min_m.z() << "], max: ["
          << v.max_m.x() << ", " << v.max_m.y() << ", " << v.max_m.z() << "]}\n";
  WriteText(dir / "scene.yaml", minimal.str());
  const Scene built_in = LoadScene(dir / "scene.yaml");
  EXPECT_EQ(with_defaults.name, built_in.name);
  EXPECT_EQ(with_defaults.calibration_file, built_in.calibration_file);
  EXPECT_EQ(with_defaults.cameras.size(), built_in.cameras.size());
  EXPECT_EQ(with_defaults.frames, built_in.frames);
  EXPECT_EQ(with_defaults.background, built_in.background);
  EXPECT_EQ(with_defaults.masks, built_in.masks);
  EXPECT_EQ(with_defaults.frame_range.last, built_in.frame_range.last);
  EXPECT_EQ(with_defaults.background_range->last, built_in.background_range->last);
  EXPECT_EQ(with_defaults.fps, built_in.fps);
  EXPECT_EQ(with_defaults.ground_z, built_in.ground_z);
  EXPECT_EQ(with_defaults.volume.voxel_size_m, built_in.volume.voxel_size_m);
  EXPECT_EQ(with_defaults.objects.size(), built_in.objects.size());
}

TEST(LoadScene, CameraSubsetKeepsTheListedOrder) {
  TempDir dir;
  testing::WriteTinyDataset(dir.path());
  WriteText(dir / "scene.yaml", testing::TinySceneYaml() + "cameras: [cam2, cam0]\n");
  const Scene s = LoadScene(dir / "scene.yaml");
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_EQ(s.cameras[0].name, "cam2");
  EXPECT_EQ(s.cameras[1].name, "cam0");
}

/// Loads `scene_yaml` over the tiny dataset and returns the InputError message.
std::string LoadError(const std::string& scene_yaml) {
  TempDir dir;
  testing::WriteTinyDataset(dir.path());
  WriteText(dir / "scene.yaml", scene_yaml);
  try {
    LoadScene(dir / "scene.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << scene_yaml;
  return "";
}

TEST(LoadScene, InvalidValuesNameTheKey) {
  const std::string base = testing::TinySceneYaml();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_NE(LoadError(replace("fps: 25", "fps: -1")).find("key 'fps'"), std::string::npos);
  EXPECT_NE(LoadError(replace("frame_range: [0, 2]", "frame_range: [2, 1]")).find("key 'frame_range'"),
            std::string::npos);
  EXPECT_NE(LoadError(replace("  max: [0.5, 0.5, 1.0]", "  max: [0.5, 0.5]")).find("key 'volume.max'"),
            std::string::npos);
  EXPECT_NE(LoadError(replace("  max: [0.5, 0.5, 1.0]", "  max: [0.5, 0.5, -1.0]")).find("key 'volume'"),
            std::string::npos);
  EXPECT_NE(LoadError(replace("voxel_size: 0.1", "voxel_size: 0")).find("key 'voxel_size'"), std::string::npos);
  EXPECT_NE(LoadError(base + "cameras: [cam0, cam9]\n").find("camera 'cam9' is not in"), std::string::npos);
  EXPECT_NE(LoadError(base + "cameras: [cam0, cam0]\n").find("listed twice"), std::string::npos);
  EXPECT_NE(LoadError(base + "objects:\n  - {label: 1, appearance: nowhere}\n").find("key 'objects.appearance'"),
            std::string::npos);
  EXPECT_NE(LoadError(replace("frames: \"frames/{camera}/{frame:06d}.png\"", "frames: \"frames/{cam}/{frame}.png\""))
                .find("{cam}"),
            std::string::npos);
  EXPECT_NE(LoadError(base + "volume_typo: 1\n").find("key 'volume_typo'"), std::string::npos);
}

TEST(LoadScene, MasksReplaceTheBackground) {
  TempDir dir;
  testing::WriteTinyDataset(dir.path());
  fs::remove_all(dir / "background");
  const std::string volume = "volume: {min: [-0.5, -0.5, 0], max: [0.5, 0.5, 1]}\n";
  // Any 8-bit image works as a mask: reuse the frames.
  WriteText(dir / "scene.yaml", volume + "masks: \"frames/{camera}/{frame:06d}.png\"\n");
  const Scene s = LoadScene(dir / "scene.yaml");
  EXPECT_TRUE(s.masks.has_value());
  EXPECT_FALSE(s.background.has_value());
  EXPECT_FALSE(s.background_range.has_value());

  auto error_of = [&](const std::string& yaml) -> std::string {
    WriteText(dir / "scene.yaml", yaml);
    try {
      LoadScene(dir / "scene.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of(volume).find("key 'background': missing"), std::string::npos) << error_of(volume);
  const std::string with_range = volume + "masks: \"frames/{camera}/{frame:06d}.png\"\nbackground_range: [0, 1]\n";
  EXPECT_NE(error_of(with_range).find("key 'background_range': given without 'background'"), std::string::npos)
      << error_of(with_range);
}

}  // namespace
}  // namespace obscura
