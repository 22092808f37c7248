// SPDX-License-Identifier: Apache-2.0
/// @file generator_test.cc
/// @brief The `tiny` dataset end to end: loads as a scene, ground truth is consistent, output is
/// deterministic, bad specs are rejected with the key named.
#include "obscura/synth/generator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>


#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/temp_dir.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"
#include "obscura/synth/ground_truth.h"
#include "obscura/synth/synth_spec.h"

namespace obscura::synth {
namespace {
namespace fs = std::filesystem;

// This process's test datasets, removed when the test program ends.
fs::path TestRoot() {
  static const obscura::testing::TempDir root("obscura_synth_test_");
  return root.path();
}

fs::path TestDir(const std::string& name) {
  const fs::path dir = TestRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SynthOptions Quiet() {
  SynthOptions o;
  o.progress = false;
  return o;
}

// Generated once for the whole suite (the tiny preset, 6 frames at 160x120).
const fs::path& TinyDataset() {
  static const fs::path dir = [] {
    const fs::path d = TestDir("tiny");
    GenerateDataset(LoadSynthSpec("tiny"), d, Quiet());
    return d;
  }();
  return dir;
}

TEST(GenerateDataset, TinySceneLoadsWithLoadScene) {
  const Scene scene = LoadScene(TinyDataset() / "scene.yaml");
  EXPECT_EQ(scene.cameras.size(), 4u);
  EXPECT_EQ(scene.frame_range.first, 0);
  EXPECT_EQ(scene.frame_range.last, 5);
  ASSERT_TRUE(scene.background_range.has_value());
  EXPECT_EQ(scene.background_range->Count(), 3);
  EXPECT_DOUBLE_EQ(scene.volume.voxel_size_m, 0.04);
  EXPECT_DOUBLE_EQ(scene.volume.min_m.z(), 0.0);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].label, 1);
  for (const char* f : {"gt/occluder.vdb", "gt/objects.json", "gt/meshes/pillar.ply", "contact_sheet.png",
                        "gt/occupancy/000005.vdb", "gt/masks/cam03/000005.png", "gt/silhouettes/cam00/000000.png"})
    EXPECT_TRUE(fs::exists(TinyDataset() / f)) << f;
  EXPECT_FALSE(fs::is_empty(TinyDataset() / "appearance" / "1" / "cam00"));
}

TEST(GenerateDataset, OccupiedVoxelsProjectInsideTheirObjectsSilhouette) {
  const std::vector<Camera> cams = ReadCamerasOpenCv(TinyDataset() / "calib" / "cameras.yaml");
  const Scene scene = LoadScene(TinyDataset() / "scene.yaml");
  int checked = 0, exact = 0;
  for (int f : {0, 3, 5}) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", f);
    const auto voxels = ReadVdbVoxels(TinyDataset() / "gt" / "occupancy" / (std::string(name) + ".vdb"), "label");
    ASSERT_GT(voxels.size(), 100u) << "frame " << f << ": the person is inside the volume";
    for (const Camera& cam : cams) {
      const cv::Mat sil = cv::imread((TinyDataset() / "gt" / "silhouettes" / cam.name / (std::string(name) + ".png")).string(),
                                     cv::IMREAD_UNCHANGED);
      const cv::Mat vis = cv::imread((TinyDataset() / "gt" / "masks" / cam.name / (std::string(name) + ".png")).string(),
                                     cv::IMREAD_UNCHANGED);
      ASSERT_EQ(sil.type(), CV_8UC1);
      for (const auto& [ijk, label] : voxels) {
        const Eigen::Vector3i idx(ijk[0], ijk[1], ijk[2]);
        ASSERT_TRUE((idx.array() >= scene.volume.IndexMin().array()).all() &&
                    (idx.array() <= scene.volume.IndexMax().array()).all()) << "voxel outside the scene volume";
        ASSERT_EQ(label, 1.0f);
        const auto px = cam.Project(scene.volume.VoxelCenter(idx));
        if (!px || !cam.InImage(*px)) continue;
        const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
        ++checked;
        exact += sil.at<uchar>(v, u) == 1;
        bool near = false;  // voxel centres near the limb may project half a pixel outside it
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int uu = std::clamp(u + du, 0, sil.cols - 1), vv = std::clamp(v + dv, 0, sil.rows - 1);
            near |= sil.at<uchar>(vv, uu) == 1;
          }
        EXPECT_TRUE(near) << cam.name << " frame " << f << " voxel " << idx.transpose();
      }
      // The visible mask is the silhouette minus what the pillar hides.
      for (int v = 0; v < vis.rows; ++v)
        for (int u = 0; u < vis.cols; ++u)
          if (vis.at<uchar>(v, u)) ASSERT_EQ(vis.at<uchar>(v, u), sil.at<uchar>(v, u));
    }
  }
  ASSERT_GT(checked, 1000);
  EXPECT_GT(exact, 0.97 * checked);
}

TEST(GenerateDataset, ObjectsJsonRecordsCapsulesThatMatchTheOccupancy) {
  const nlohmann::json gt = nlohmann::json::parse(ReadBytes(TinyDataset() / "gt" / "objects.json"));
  ASSERT_EQ(gt["frames"].size(), 6u);
  const auto& obj = gt["frames"][2]["objects"][0];
  EXPECT_EQ(obj["label"], 1);
  EXPECT_TRUE(obj["in_volume"].get<bool>());
  std::vector<Primitive> caps;
  auto vec3 = [](const nlohmann::json& a) { return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
  for (const auto& c : obj["capsules"])
    caps.push_back(Primitive::Capsule(vec3(c["a"]), vec3(c["b"]), c["radius"].get<double>()));
  VolumeSpec vol;
  vol.min_m = {-1.5, -1.5, 0};
  vol.max_m = {1.5, 1.5, 2.0};
  vol.voxel_size_m = 0.04;
  std::int64_t n = 0;
  ForEachVoxelInside(vol, caps, [&](const Eigen::Vector3i&) { ++n; });
  EXPECT_EQ(n, obj["occupied_voxels"].get<std::int64_t>());
  EXPECT_EQ(ReadVdbVoxels(TinyDataset() / "gt" / "occupancy" / "000002.vdb", "label").size(), static_cast<size_t>(n));
  ASSERT_EQ(gt["occluders"].size(), 1u);
  EXPECT_EQ(gt["occluders"][0]["parts"][0]["type"], "cylinder");
}

TEST(GenerateDataset, OccluderGridHoldsThePillar) {
  const auto voxels = ReadVdbVoxels(TinyDataset() / "gt" / "occluder.vdb", "occluder");
  // Pillar r = 0.2, z in [0, 2] (the volume top): pi r^2 h / voxel^3 voxel centres, within 10 %.
  const double expected = 3.14159265358979 * 0.04 * 2.0 / (0.04 * 0.04 * 0.04);
  EXPECT_NEAR(static_cast<double>(voxels.size()), expected, 0.1 * expected);
  for (const auto& [ijk, value] : voxels) {
    EXPECT_EQ(value, 1.0f);
    const double x = ijk[0] * 0.04 - 0.45, y = ijk[1] * 0.04 - 0.3;
    EXPECT_LE(x * x + y * y, 0.2 * 0.2 + 1e-9);
  }
}

TEST(GenerateDataset, SameSeedGivesIdenticalBytesForAnyThreadCount) {
  const fs::path a = TestDir("det_a"), b = TestDir("det_b"), c = TestDir("det_c");
  SynthOptions o = Quiet();
  o.frames = 2;
  GenerateDataset(LoadSynthSpec("tiny"), a, o);
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    GenerateDataset(LoadSynthSpec("tiny"), b, o);
  }
  o.seed = 2;
  GenerateDataset(LoadSynthSpec("tiny"), c, o);
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    if (rel.extension() == ".vdb") {
      // VDB headers carry a random UUID: compare the voxels instead.
      const std::string grid = rel.filename() == "occluder.vdb" ? "occluder" : "label";
      EXPECT_EQ(ReadVdbVoxels(e.path(), grid), ReadVdbVoxels(b / rel, grid)) << rel;
    } else {
      EXPECT_EQ(ReadBytes(e.path()), ReadBytes(b / rel)) << rel;
    }
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_NE(ReadBytes(a / "frames" / "cam00" / "000001.png"), ReadBytes(c / "frames" / "cam00" / "000001.png"))
      << "another seed gives other images";
}

TEST(ParseSynthSpec, UnknownKeyIsAnErrorNamingTheKey) {
  std::string text = PresetYaml("tiny");
  text += "lightning: {sun_elevation_deg: 30}\n";
  try {
    ParseSynthSpec(text, "my.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("my.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("lightning"), std::string::npos);
  }
  const std::string bad_part = R"(
volume: {min: [-1, -1, 0], max: [1, 1, 2]}
cameras: [{position: [4, 0, 2]}]
occluders: [{name: p, parts: [{type: cylinder, center: [0, 0], z: [0, 1], radius: 0.2, height: 3}]}]
)";
  EXPECT_THROW(ParseSynthSpec(bad_part, "p.yaml"), InputError);
  const std::string no_ground = R"(
volume: {min: [-1, -1, 0.5], max: [1, 1, 2]}
cameras: [{position: [4, 0, 2]}]
)";
  EXPECT_THROW(ParseSynthSpec(no_ground, "g.yaml"), InputError);
}

TEST(ParseSynthSpec, EveryPresetParses) {
  for (const std::string& name : PresetNames()) {
    const SynthSpec s = LoadSynthSpec(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.cameras.empty());
  }
  const SynthSpec plaza = LoadSynthSpec("plaza");
  EXPECT_EQ(plaza.cameras.size(), 9u);
  EXPECT_EQ(plaza.frames, 100);
  EXPECT_EQ(plaza.cameras[0].width, 720);
  EXPECT_THROW(LoadSynthSpec("no-such-preset"), InputError);
}

}  // namespace
}  // namespace obscura::synth
