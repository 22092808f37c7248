// SPDX-License-Identifier: Apache-2.0
/// @file info_test.cc
/// @brief `obscura info` on every real dataset and on a generated one, `convert-calib` end to end,
/// and the CLI conventions: exit code 2 for usage errors, 0 for --help/--version, logging flags.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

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

/// Voxel centres i * s inside [lo, hi] on one axis, counted one by one (brute force).
long long CentresOnAxis(double lo, double hi, double s) {
  long long n = 0;
  const long long first = static_cast<long long>(std::floor(lo / s)) - 2, last = static_cast<long long>(std::ceil(hi / s)) + 2;
  for (long long i = first; i <= last; ++i) {
    const double c = i * s;
    n += c >= lo - 1e-9 * s && c <= hi + 1e-9 * s;
  }
  return n;
}

/// Expected camera and voxel counts read straight from scene.yaml (independently of LoadScene).
void ExpectedCounts(const fs::path& scene_file, size_t* cameras, long long* voxels) {
  const YAML::Node root = YAML::LoadFile(scene_file.string());
  if (root["cameras"]) {
    *cameras = root["cameras"].size();
  } else {
    const fs::path calib = scene_file.parent_path() /
                           (root["calibration"] ? root["calibration"].as<std::string>() : "calib/cameras.yaml");
    *cameras = ReadCamerasOpenCv(calib).size();
  }
  const double s = root["voxel_size"] ? root["voxel_size"].as<double>() : 0.02;
  *voxels = 1;
  for (int a = 0; a < 3; ++a)
    *voxels *= CentresOnAxis(root["volume"]["min"][a].as<double>(), root["volume"]["max"][a].as<double>(), s);
}

void ExpectValidInfoJson(const nlohmann::json& j, size_t cameras, long long voxels) {
  ASSERT_TRUE(j["cameras"].is_array());
  EXPECT_EQ(j["cameras"].size(), cameras);
  EXPECT_EQ(j["volume"]["voxel_count"].get<long long>(), voxels);
  const auto dims = j["volume"]["dims"];
  EXPECT_EQ(dims[0].get<long long>() * dims[1].get<long long>() * dims[2].get<long long>(), voxels);
  for (const auto& c : j["cameras"]) {
    EXPECT_GT(c["image_width"].get<int>(), 0);
    EXPECT_GE(c["coverage"].get<double>(), 0.0);
    EXPECT_LE(c["coverage"].get<double>(), 1.0);
  }
  const double f2 = j["coverage"]["seen_by_at_least_2"], f3 = j["coverage"]["seen_by_at_least_3"];
  EXPECT_GE(f2, f3);
  EXPECT_GE(f3, j["coverage"]["seen_by_all"].get<double>());
  EXPECT_GT(j["frames"]["count"].get<int>(), 0);
}

TEST(InfoCommand, EveryRealDatasetDescribesItselfInTextAndJson) {
  const fs::path real = fs::path(OBSCURA_SHARED_DIR) / "data/real";
  std::vector<fs::path> scenes;
  if (fs::is_directory(real))
    for (const auto& entry : fs::directory_iterator(real))
      if (fs::exists(entry.path() / "contract/scene.yaml")) scenes.push_back(entry.path() / "contract/scene.yaml");
  if (scenes.empty()) GTEST_SKIP() << "no real dataset under " << real;
  for (const fs::path& scene : scenes) {
    SCOPED_TRACE(scene.string());
    const RunResult text = RunObscura({"info", scene.string()});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("coverage"), std::string::npos);
    const RunResult json = RunObscura({"info", scene.string(), "--json"});
    ASSERT_EQ(json.exit_code, 0) << json.err;
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(json.out)) << json.out;
    size_t cameras = 0;
    long long voxels = 0;
    ExpectedCounts(scene, &cameras, &voxels);
    ExpectValidInfoJson(j, cameras, voxels);
  }
}

TEST(InfoCommand, GeneratedRingDatasetIsFullyCovered) {
  TempDir dir;
  const fs::path scene = testing::WriteTinyDataset(dir.path());
  const RunResult r = RunObscura({"info", scene.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ExpectValidInfoJson(j, 3, 11 * 11 * 11);
  EXPECT_EQ(j["frames"]["count"], 3);
  EXPECT_EQ(j["background"]["count"], 2);
  // Every box corner is within ~13 degrees of each optical axis; the half field of view is >= 20.
  EXPECT_DOUBLE_EQ(j["coverage"]["seen_by_all"].get<double>(), 1.0);
}

// --- convert-calib ------------------------------------------------------------------------------

TEST(ConvertCalibCommand, DinoParImportMatchesTheContractCalibration) {
  const fs::path root = fs::path(OBSCURA_SHARED_DIR) / "data/real/middlebury-dinoSparseRing";
  if (!fs::exists(root / "dinoSparseRing/dinoSR_par.txt")) GTEST_SKIP() << "shared data not found";
  TempDir dir;
  const RunResult r =
      RunObscura({"convert-calib", (root / "dinoSparseRing/dinoSR_par.txt").string(), (dir / "dino.yaml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = ReadCamerasOpenCv(dir / "dino.yaml");
  const auto want = ReadCamerasOpenCv(root / "contract/calib/cameras.yaml");
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].name, want[i].name);
    EXPECT_EQ(got[i].image_width, want[i].image_width);
    EXPECT_EQ(got[i].image_height, want[i].image_height);
    EXPECT_LE((got[i].K - want[i].K).norm(), 1e-9 * want[i].K.norm());
    EXPECT_LE((got[i].cam_from_world_R - want[i].cam_from_world_R).norm(), 1e-9 * want[i].cam_from_world_R.norm());
    EXPECT_LE((got[i].cam_from_world_t - want[i].cam_from_world_t).norm(), 1e-9 * want[i].cam_from_world_t.norm());
  }
}

TEST(ConvertCalibCommand, ChainThroughEveryFormatReturnsTheOriginal) {
  TempDir dir;
  const auto cams = testing::RingCameras(4, 64, 48);
  WriteCamerasOpenCv(dir / "a.yaml", cams);
  const std::vector<std::vector<std::string>> steps = {
      {"convert-calib", (dir / "a.yaml").string(), (dir / "model").string()},
      {"convert-calib", (dir / "model").string(), (dir / "b.P").string()},
      {"convert-calib", (dir / "b.P").string(), (dir / "c_par.txt").string()},
      {"convert-calib", (dir / "c_par.txt").string(), (dir / "d.yml").string(), "--width", "64", "--height", "48"},
      {"convert-calib", (dir / "d.yml").string(), (dir / "e.txt").string(), "--from", "opencv", "--to", "pmatrix"},
  };
  for (const auto& step : steps) {
    const RunResult r = RunObscura(step);
    ASSERT_EQ(r.exit_code, 0) << step[1] << " -> " << step[2] << ": " << r.err;
  }
  EXPECT_TRUE(fs::exists(dir / "model/cameras.txt"));
  for (const fs::path& p : {dir / "d.yml", dir / "e.txt"}) {
    const auto back = ReadCalibration(p, GuessCalibFormat(p));
    ASSERT_EQ(back.size(), cams.size());
    for (size_t i = 0; i < cams.size(); ++i) {
      EXPECT_EQ(back[i].name, cams[i].name);
      EXPECT_EQ(back[i].image_width, 64);
      EXPECT_LE((back[i].ProjectionMatrix() - cams[i].ProjectionMatrix()).norm(), 1e-9 * cams[i].ProjectionMatrix().norm());
    }
  }
}

TEST(ConvertCalibCommand, MiddleburyWithoutImagesOrSizeIsBadInput) {
  TempDir dir;
  WriteMiddleburyPar(dir / "m_par.txt", testing::RingCameras(2, 64, 48));
  const RunResult r = RunObscura({"convert-calib", (dir / "m_par.txt").string(), (dir / "m.yaml").string()});
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.err.find("cam0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--width"), std::string::npos) << r.err;
}

// --- CLI conventions ----------------------------------------------------------------------------

TEST(CliConventions, UsageErrorsExitWithTwo) {
  TempDir dir;
  WriteCamerasOpenCv(dir / "a.yaml", testing::RingCameras(1, 8, 8));
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"info"},
      {"info", "a.yaml", "--bogus"},
      {"info", "a", "b"},
      {"convert-calib", (dir / "a.yaml").string()},
      {"convert-calib", (dir / "a.yaml").string(), (dir / "b.yaml").string(), "--from", "bundler"},
      {"convert-calib", (dir / "a.yaml").string(), (dir / "b.yaml").string(), "--width", "64"},
      {"convert-calib", (dir / "a.yaml").string(), (dir / "b.yaml").string(), "--width", "-3", "--height", "4"},
      {"convert-calib", (dir / "a.yaml").string(), (dir / "b.unknown").string()},
  };
  for (const auto& args : cases) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    const RunResult r = RunObscura(args);
    EXPECT_EQ(r.exit_code, kExitUsage) << "obscura " << joined << "\n" << r.err << r.out;
    EXPECT_FALSE(r.err.empty()) << "a usage error must say what is wrong: obscura " << joined;
  }
  EXPECT_FALSE(fs::exists(dir / "b.yaml"));
}

TEST(CliConventions, HelpAndVersionExitWithZero) {
  const RunResult version = RunObscura({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("obscura ", 0), 0u) << version.out;
  const RunResult help = RunObscura({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos);
  EXPECT_NE(help.out.find("convert-calib"), std::string::npos);
  EXPECT_NE(help.out.find("--quiet"), std::string::npos);
  for (const std::string sub : {"info", "convert-calib"}) {
    const RunResult r = RunObscura({sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
  }
}

TEST(CliConventions, QuietSilencesInfoLogsAndVerboseIsAccepted) {
  TempDir dir;
  WriteCamerasOpenCv(dir / "a.yaml", testing::RingCameras(2, 8, 8));
  const std::string in = (dir / "a.yaml").string(), out = (dir / "b.P").string();
  const RunResult normal = RunObscura({"convert-calib", in, out});
  EXPECT_EQ(normal.exit_code, 0);
  EXPECT_NE(normal.err.find("converted 2 cameras"), std::string::npos) << normal.err;
  const RunResult quiet = RunObscura({"--quiet", "convert-calib", in, out});
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  const RunResult quiet_after = RunObscura({"convert-calib", in, out, "-q"});
  EXPECT_EQ(quiet_after.exit_code, 0);
  EXPECT_TRUE(quiet_after.err.empty()) << quiet_after.err;
  const RunResult verbose = RunObscura({"-vv", "convert-calib", in, out});
  EXPECT_EQ(verbose.exit_code, 0) << verbose.err;
}

}  // namespace
}  // namespace obscura
