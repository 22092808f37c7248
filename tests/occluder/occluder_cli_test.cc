// SPDX-License-Identifier: Apache-2.0
/// @file occluder_cli_test.cc
/// @brief `obscura occluder info | export | merge` on maps of the analytic pillar walk.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string out;
};

Result RunCli(const std::string& args) {
  const std::string cmd = std::string(OBSCURA_BINARY) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class OccluderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("obscura_occluder_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto& walk = testing::SharedPillarWalk();
    OccluderIntegrator integrator(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m);
    OccluderMapOptions options;
    options.resolution_m = walk.scene.volume.voxel_size_m;
    OccluderMap a(options, walk.scene.num_cameras), b(options, walk.scene.num_cameras),
        both(options, walk.scene.num_cameras);
    for (int f : {0, 1}) {
      integrator.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, f ? &b : &a);
      integrator.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &both);
    }
    a.Save(dir_ / "a.ot");
    b.Save(dir_ / "b.ot");
    both.Save(dir_ / "both.ot");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static fs::path dir_;
};
fs::path OccluderCli::dir_;

TEST_F(OccluderCli, InfoPrintsJsonSummary) {
  const Result r = RunCli("occluder info " + (dir_ / "both.ot").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["resolution_m"].get<double>(), 0.04);
  EXPECT_EQ(j["frames_accumulated"].get<int>(), 2);
  EXPECT_GT(j["voxels_with_evidence"].get<long>(), 0);
}

TEST_F(OccluderCli, MergeOfTwoRunsEqualsOneRun) {
  const fs::path out = dir_ / "merged.ot";
  ASSERT_EQ(RunCli("occluder merge " + (dir_ / "a.ot").string() + " " + (dir_ / "b.ot").string() +
                   " " + out.string()).exit_code, 0);
  EXPECT_TRUE(OccluderMap::Load(out).SameState(OccluderMap::Load(dir_ / "both.ot")));
  // Overlapping frames are refused (bad input, exit 3) and no output is written.
  EXPECT_EQ(RunCli("occluder merge " + (dir_ / "a.ot").string() + " " + (dir_ / "both.ot").string() +
                   " " + (dir_ / "bad.ot").string()).exit_code, 3);
  EXPECT_FALSE(fs::exists(dir_ / "bad.ot"));
}

TEST_F(OccluderCli, ExportWritesBtAndVdbAndRejectsUnknownFormats) {
  for (const char* name : {"x.bt", "x.vdb"}) {
    EXPECT_EQ(RunCli("occluder export " + (dir_ / "both.ot").string() + " " + (dir_ / name).string()).exit_code, 0);
    EXPECT_GT(fs::file_size(dir_ / name), 0u) << name;
  }
  EXPECT_EQ(RunCli("occluder export " + (dir_ / "both.ot").string() + " " + (dir_ / "x.ply").string()).exit_code, 2);
  EXPECT_EQ(RunCli("occluder info " + (dir_ / "missing.ot").string()).exit_code, 3);
}

}  // namespace
}  // namespace obscura
