// SPDX-License-Identifier: Apache-2.0
/// @file batch_crash_test.cc
/// @brief Crash safety of `obscura batch` (issue #17): a real process on the synthetic `tiny`
///        preset (6 frames, --multi-object, checkpoints after frames 1, 3, 5) is killed with SIGKILL
///        at a named point (OBSCURA_TEST_KILL_AT, core/test_kill_point.h); rerunning the same
///        command gives outputs identical to an uninterrupted run: every grid of every frame, the
///        occluder map and tracks.csv. Also: the rerun of a complete job does nothing, and a
///        changed option is refused with the key named.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cctype>
#include <ostream>
#include <string>
#include <vector>

#include "cli/run_obscura.h"
#include "pipeline/same_outputs.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::RunObscura;
using testing::RunResult;
using testing::TempDir;

constexpr int kFrames = 6;    // tiny's frames 0..5
constexpr int kKilled = 137;  // 128 + SIGKILL

/// A kill point and the checkpoint the rerun must resume after (-1: none, starts again).
struct KillPoint {
  std::string kill_at;
  int resumed_after = -1;
};

void PrintTo(const KillPoint& p, std::ostream* os) { *os << p.kill_at; }

/// Files left by an interrupted atomic write (".tmp.*") anywhere under `dir`.
int Temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().filename().string().rfind(".tmp.", 0) == 0;
  return n;
}

class BatchCrash : public ::testing::TestWithParam<KillPoint> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const RunResult synth = RunObscura({"-q", "synth", "tiny", (dir_->path() / "tiny").string(), "--no-contact-sheet"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const RunResult ref = Batch(dir_->path() / "uninterrupted");
    ASSERT_EQ(ref.exit_code, 0) << ref.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  /// The job's command (the same every time); OBSCURA_TEST_KILL_AT=kill_at when not empty.
  static RunResult Batch(const fs::path& out, const std::string& kill_at = "",
                         const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"-q", "batch", (dir_->path() / "tiny/scene.yaml").string(), "--out", out.string(),
                                     "--multi-object", "--checkpoint-every", "2", "--no-report",
                                     "--coarsest-voxel", "0.64"};
    args.insert(args.end(), extra.begin(), extra.end());
    if (!kill_at.empty()) setenv("OBSCURA_TEST_KILL_AT", kill_at.c_str(), 1);
    RunResult r = RunObscura(args);
    unsetenv("OBSCURA_TEST_KILL_AT");
    return r;
  }
  static fs::path Uninterrupted() { return dir_->path() / "uninterrupted"; }
  static TempDir* dir_;
  TempDir out_;
};
TempDir* BatchCrash::dir_ = nullptr;

TEST_P(BatchCrash, RerunAfterSigkillGivesTheUninterruptedOutputs) {
  const fs::path out = out_.path() / "job";
  const KillPoint& p = GetParam();
  const RunResult killed = Batch(out, p.kill_at);
  ASSERT_EQ(killed.exit_code, kKilled) << "the kill point " << p.kill_at << " was not reached\n" << killed.err;
  const RunResult rerun = Batch(out);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const std::string resumed = "resumed after frame " + std::to_string(p.resumed_after) + "\n";
  if (p.resumed_after >= 0) EXPECT_NE(rerun.out.find(resumed), std::string::npos) << rerun.out;
  else EXPECT_EQ(rerun.out.find("resumed after frame"), std::string::npos) << rerun.out;
  EXPECT_TRUE(testing::SameOutputs(Uninterrupted(), out, 0, kFrames - 1)) << "killed at " << p.kill_at;
  EXPECT_EQ(Temporaries(out), 0) << "the rerun removes the interrupted write's temporary";
}

// 1. after frame 2 is on disk (resumes after the checkpoint of frame 1);
// 2. at the checkpoint after frame 3, its map saved, checkpoint.json not yet;
// 3. during that checkpoint's checkpoint.json write (before the rename);
// 4. during the first tracks.csv write (checkpoint after frame 1);
// 5. during frame 4's dynamic.vdb write;
// 6. during the final occluder map write (occluder/occluder.ot), every frame on disk.
INSTANTIATE_TEST_SUITE_P(KillPoints, BatchCrash,
                         ::testing::Values(KillPoint{"frame_written:3", 1}, KillPoint{"checkpoint:2", 1},
                                           KillPoint{"rename:checkpoint.json:2", 1}, KillPoint{"rename:tracks.csv:1", -1},
                                           KillPoint{"rename:dynamic.vdb:5", 3}, KillPoint{"rename:occluder.ot:1", 5}),
                         [](const ::testing::TestParamInfo<KillPoint>& info) {
                           std::string name;
                           for (char c : info.param.kill_at) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST_F(BatchCrash, TheComparisonSeesOneChangedVoxel) {
  // Negative control of SameOutputs: a copy of the uninterrupted outputs with one voxel of one
  // frame's p_object_1 changed must not compare equal.
  const fs::path copy = out_.path() / "copy";
  fs::copy(Uninterrupted(), copy, fs::copy_options::recursive);
  ASSERT_TRUE(testing::SameOutputs(Uninterrupted(), copy, 0, kFrames - 1));
  DynamicFrameGrids g = ReadDynamicVdb(testing::FrameVdbPath(copy, 3));
  ASSERT_FALSE(g.p_object.empty());
  auto it = g.p_object[0]->beginValueOn();
  ASSERT_TRUE(bool(it));
  it.setValue(*it + 0.01f);
  WriteDynamicVdb(testing::FrameVdbPath(copy, 3), g, g.p_object[0]->voxelSize()[0]);
  EXPECT_FALSE(testing::SameOutputs(Uninterrupted(), copy, 0, kFrames - 1));
}

TEST(BatchJob, RerunOfACompleteJobDoesNothingAndAChangedOptionIsRefusedWithItsKey) {
  TempDir dir;
  ASSERT_EQ(RunObscura({"-q", "synth", "tiny", (dir.path() / "tiny").string(), "--no-contact-sheet", "--frames", "2"})
                .exit_code,
            0);
  const std::vector<std::string> job = {"-q", "batch", (dir.path() / "tiny/scene.yaml").string(), "--out",
                                        (dir.path() / "job").string(), "--no-report", "--coarsest-voxel", "0.64"};
  ASSERT_EQ(RunObscura(job).exit_code, 0);
  const fs::path vdb = testing::FrameVdbPath(dir.path() / "job", 1);
  const auto written = fs::last_write_time(vdb);
  const RunResult again = RunObscura(job);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(fs::last_write_time(vdb), written) << "a complete job is not run again";
  std::vector<std::string> changed = job;
  changed.insert(changed.end(), {"--p-detect", "0.8"});
  const RunResult refused = RunObscura(changed);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("evidence.sensor.p_detect"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("batch.json"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace obscura
