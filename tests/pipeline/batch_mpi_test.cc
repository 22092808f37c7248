// SPDX-License-Identifier: Apache-2.0
/// @file batch_mpi_test.cc
/// @brief `mpirun --oversubscribe -np K obscura batch` (issue #17, docs/cluster.md) on the synthetic
///        `tiny` preset in the default mode: K = 1, 2, 3 ranks give the occluder map (state and
///        bytes) and every frame's grids of the single-process run; one rank's failure fails the
///        job with a message that names the rank and its frames; rerunning resumes (nothing to do
///        for a complete job). Built only with OBSCURA_MPI.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>
#include <vector>

#include "cli/run_obscura.h"
#include "pipeline/same_outputs.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::RunResult;
using testing::ShellQuote;
using testing::TempDir;

constexpr int kFrames = 6;  // tiny's frames 0..5

/// `[mpirun --oversubscribe -np ranks] obscura -q batch <scene> --out <out> ...` (ranks 0: no mpirun).
RunResult Batch(int ranks, const fs::path& scene, const fs::path& out, const std::vector<std::string>& extra = {}) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // CI containers run as root
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  TempDir capture;
  std::string cmd;
  if (ranks > 0) cmd = ShellQuote(OBSCURA_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " ";
  cmd += ShellQuote(OBSCURA_BINARY);
  // Without the occluder prior (on by default since issue #20): with it, K > 1 ranks need the
  // two-pass run (docs/cluster.md), which is not implemented and is refused.
  for (const std::string& a : std::vector<std::string>{"-q", "batch", scene.string(), "--out", out.string(),
                                                       "--no-report", "--coarsest-voxel", "0.64",
                                                       "--no-occluder-prior"})
    cmd += " " + ShellQuote(a);
  for (const std::string& a : extra) cmd += " " + ShellQuote(a);
  cmd += " >" + ShellQuote((capture / "out").string()) + " 2>" + ShellQuote((capture / "err").string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = testing::ReadText(capture / "out");
  r.err = testing::ReadText(capture / "err");
  return r;
}

class BatchMpi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const RunResult synth =
        testing::RunObscura({"-q", "synth", "tiny", (dir_->path() / "tiny").string(), "--no-contact-sheet"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const RunResult ref = Batch(0, Scene(), dir_->path() / "one_process");
    ASSERT_EQ(ref.exit_code, 0) << ref.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path Scene() { return dir_->path() / "tiny/scene.yaml"; }
  static TempDir* dir_;
  TempDir out_;
};
TempDir* BatchMpi::dir_ = nullptr;

TEST_F(BatchMpi, OneTwoAndThreeRanksGiveTheSingleProcessMapAndGrids) {
  for (int ranks : {1, 2, 3}) {
    const fs::path out = out_.path() / ("np" + std::to_string(ranks));
    const RunResult r = Batch(ranks, Scene(), out);
    ASSERT_EQ(r.exit_code, 0) << "-np " << ranks << "\n" << r.err;
    EXPECT_TRUE(testing::SameOutputs(dir_->path() / "one_process", out, 0, kFrames - 1)) << "-np " << ranks;
    if (ranks > 1) {
      EXPECT_TRUE(fs::exists(out / "ranks" / ("rank_" + std::to_string(ranks - 1) + "_of_" + std::to_string(ranks))));
      const RunResult again = Batch(ranks, Scene(), out);
      EXPECT_EQ(again.exit_code, 0) << again.err;
      EXPECT_NE(again.out.find("job complete"), std::string::npos) << "a complete job is not run again\n" << again.out;
    }
  }
}

TEST_F(BatchMpi, OneRanksFailureFailsTheJobNamingTheRankAndItsFrames) {
  // A copy of the dataset whose frame 5 of cam01 is not a PNG: only the last rank (frames 4..5)
  // reads it (consistent fusion: no view-miss estimate reads frames of other ranks). One frame in
  // flight: with two, the read error cancels the TBB pipeline while frame 4's hull runs, whose
  // cut-short nested parallel loops then crash (SIGSEGV, a reconstruct bug outside this test's
  // subject, reported in issue #17's notes).
  const fs::path data = out_.path() / "broken";
  fs::copy(dir_->path() / "tiny", data, fs::copy_options::recursive);
  testing::WriteText(data / "frames/cam01/000005.png", "not a png");
  const RunResult r = Batch(3, data / "scene.yaml", out_.path() / "job", {"--fusion", "consistent", "--frames-in-flight", "1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("rank 2 of 3 (frames 4..5) failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("000005.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out_.path() / "job/occluder/occluder.ot")) << "no merged map from a failed job";
}

TEST_F(BatchMpi, MultiObjectWithSeveralRanksIsRefusedWithTheReason) {
  const RunResult r = Batch(2, Scene(), out_.path() / "mo", {"--multi-object"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--multi-object with 2 MPI ranks"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace obscura
