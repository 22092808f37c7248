// SPDX-License-Identifier: Apache-2.0
/// @file cli_reconstruct_config_test.cc
/// @brief `obscura reconstruct --config FILE.yaml`: the file sets options by their keys
///        (config/reconstruct.yaml), a flag given on the command line overrides it, a typo or an
///        out-of-range value is refused before anything is written.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/run_obscura.h"
#include "pipeline/analytic_scene.h"

namespace obscura {
namespace {
using testing::RunObscura;
using testing::TempDir;

class CliReconstructConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::SphereSceneOptions o;
    o.cameras = 4;
    o.width = 64;
    o.height = 48;
    o.frames = 2;
    sphere_ = testing::WriteSphereScene(data_.path(), o);
  }
  std::string WriteConfig(const std::string& yaml) {
    const auto path = data_.path() / "run.yaml";
    std::ofstream(path) << yaml;
    return path.string();
  }
  nlohmann::json Parameters() {
    std::ifstream in(out_.path() / "run.json");
    return nlohmann::json::parse(in).at("parameters");
  }
  TempDir data_, out_;
  testing::SphereScene sphere_;
};

TEST_F(CliReconstructConfig, TheFileSetsOptionsAndAGivenFlagOverridesIt) {
  const std::string config = WriteConfig(
      "report_frames: 1\n"
      "evidence:\n  sensor: {p_detect: 0.8}\n"
      "occluder: {every: 2}\n");
  const auto r = RunObscura({"-q", "reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(),
                             "--config", config, "--p-detect", "0.85"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json p = Parameters();
  EXPECT_EQ(p.at("report_frames"), 1);                                   // the file
  EXPECT_EQ(p.at("occluder").at("every"), 2);                            // the file
  EXPECT_DOUBLE_EQ(p.at("evidence").at("sensor").at("p_detect"), 0.85);  // the flag wins
  EXPECT_EQ(p.at("max_frames_in_flight"), 2);                            // neither: the default
  // No flag and no file key: auto fusion, adaptive for masks too (issue #20: robust fusion with the
  // miss probability estimated per view and region).
  EXPECT_EQ(p.at("evidence").at("sensor").at("fusion"), "robust");
  EXPECT_EQ(p.at("evidence").at("estimate_view_miss"), true);
}

TEST_F(CliReconstructConfig, AFusionRuleInTheFileReplacesAuto) {
  const std::string config = WriteConfig("evidence:\n  sensor: {fusion: robust}\n");
  const auto r = RunObscura(
      {"-q", "reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(), "--config", config});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Parameters().at("evidence").at("sensor").at("fusion"), "robust");
  EXPECT_EQ(Parameters().at("evidence").at("estimate_view_miss"), false);
}

TEST_F(CliReconstructConfig, AnUnknownKeyExitsWith3NamingFileAndKey) {
  const std::string config = WriteConfig("hull:\n  coarsest_voxel: 0.64\n");
  const auto r = RunObscura(
      {"reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(), "--config", config});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(config + ": unknown key 'hull.coarsest_voxel'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_.path() / "run.json"));
}

TEST_F(CliReconstructConfig, AValueOutOfRangeFailsTheOptionsCheckWithExit2) {
  const std::string config = WriteConfig("evidence:\n  sensor: {p_detect: 1.5}\n");
  const auto r = RunObscura(
      {"reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(), "--config", config});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // One exception type for every failed options check (OptionsError), one message form.
  EXPECT_NE(r.err.find("obscura: bad option: reconstruct: evidence: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("p_detect"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_.path() / "run.json"));
}

}  // namespace
}  // namespace obscura
