// SPDX-License-Identifier: Apache-2.0
/// @file cli_reconstruct_test.cc
/// @brief `obscura reconstruct` as a user runs it: exit codes, messages, printed paths.
#include <gtest/gtest.h>

#include "cli/run_obscura.h"
#include "pipeline/analytic_scene.h"

namespace obscura {
namespace {
using testing::RunObscura;
using testing::TempDir;

class CliReconstruct : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::SphereSceneOptions o;
    o.cameras = 4;
    o.width = 64;
    o.height = 48;
    o.frames = 2;
    sphere_ = testing::WriteSphereScene(data_.path(), o);
  }
  TempDir data_, out_;
  testing::SphereScene sphere_;
};

TEST_F(CliReconstruct, PrintsWhereTheResultsAre) {
  const auto r = RunObscura({"-q", "reconstruct", sphere_.scene_file.string(), "--out", out_.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("run.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((out_.path() / "report/contact_sheet.png").string()), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out_.path() / "frames/000001/dynamic.vdb"));
}

TEST_F(CliReconstruct, FramesOutOfRangeExitsWith3AndNamesTheRange) {
  const auto r = RunObscura({"reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(), "--frames", "1:9"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("frame_range"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_.path() / "run.json"));
}

TEST_F(CliReconstruct, MalformedFramesExitsWith2) {
  const auto r = RunObscura({"reconstruct", sphere_.scene_file.string(), "--out", out_.path().string(), "--frames", "3-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace obscura
