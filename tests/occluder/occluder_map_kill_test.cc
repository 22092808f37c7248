// SPDX-License-Identifier: Apache-2.0
/// @file occluder_map_kill_test.cc
/// @brief A process SIGKILLed while it saves a large occluder map leaves the previous map intact
///        and loadable (OccluderMap::Save goes through core/atomic_file.h).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "common/temp_dir.h"
#include "obscura/occluder/occluder_map.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

/// A map of `voxels` voxels with evidence, frames {frame}.
OccluderMap MapOf(int frame, int voxels) {
  OccluderMapOptions o;
  OccluderMap map(o, 4);
  map.BeginFrame(frame);
  const std::vector<uint8_t> q(4, 200);
  for (int i = 0; i < voxels; ++i) map.AddEvidence({i % 100, (i / 100) % 100, i / 10000}, 1000 + frame, 4, q.data());
  return map;
}

bool TemporaryLargerThan(const fs::path& dir, uintmax_t bytes) {
  for (const auto& e : fs::directory_iterator(dir)) {
    std::error_code ec;
    if (e.path().filename().string().rfind(".tmp.", 0) == 0 && fs::file_size(e.path(), ec) > bytes && !ec) return true;
  }
  return false;
}

TEST(OccluderMapKill, SaveKilledMidWriteLeavesThePreviousMapLoadable) {
  testing::TempDir dir("obscura_map_kill_");
  const fs::path target = dir / "occluder.ot";
  MapOf(1, 1000).Save(target);
  int mid_write_kills = 0;
  for (int attempt = 0; attempt < 10 && mid_write_kills < 2; ++attempt) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {  // the writer: a ~30 MB map saved over and over (no threads before fork)
      try {
        const OccluderMap big = MapOf(2, 300000);
        for (;;) big.Save(target);
      } catch (...) {
      }
      ::_exit(1);
    }
    bool mid_write = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!mid_write && std::chrono::steady_clock::now() < deadline) {
      mid_write = TemporaryLargerThan(dir.path(), 1u << 20);
      if (!mid_write) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    if (mid_write && TemporaryLargerThan(dir.path(), 0)) ++mid_write_kills;
    // Whatever the moment of the kill: the target is a complete map, the old or the new one.
    const OccluderMap loaded = OccluderMap::Load(target);
    ASSERT_EQ(loaded.frames().size(), 1u);
    const int frame = loaded.frames().front();
    EXPECT_TRUE(frame == 1 || frame == 2);
    EXPECT_EQ(loaded.NumVoxels(), frame == 1 ? 1000 : 300000);
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (e.path().filename().string().rfind(".tmp.", 0) == 0) fs::remove(e.path());
    if (frame == 2) MapOf(1, 1000).Save(target);
  }
  EXPECT_GE(mid_write_kills, 1) << "no kill landed in the middle of a save";
}

}  // namespace
}  // namespace obscura
