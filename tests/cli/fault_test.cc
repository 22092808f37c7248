// SPDX-License-Identifier: Apache-2.0
/// @file fault_test.cc
/// @brief `obscura reconstruct` on a full disk (RLIMIT_FSIZE in the child, SIGXFSZ ignored, so
///        writes fail with EFBIG as with ENOSPC): exit 4 naming the file that could not be written,
///        the previous run's outputs intact, no temporary left.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include "cli/refusal.h"
#include "core/test_dataset.h"
#include "obscura/core/atomic_file.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

/// Runs `obscura args...` with a file size limit; returns the exit code, stderr in *err.
int RunWithFileSizeLimit(const std::vector<std::string>& args, rlim_t limit_bytes, const fs::path& err_file,
                         std::string* err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // stays ignored across exec: writes fail with EFBIG instead
    const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);  // before the limit
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    const rlimit lim{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    std::vector<char*> argv;
    std::string binary = OBSCURA_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  *err = testing::ReadText(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(Faults, FullDiskIsExitFourAndThePreviousOutputsStayIntact) {
  testing::TempDir dir("obscura_fault_full_");
  const fs::path scene = testing::WriteTinyDataset(dir / "data");
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"reconstruct", scene.string(), "--out", out.string(), "-q"};
  const testing::RunResult ok = testing::RunObscura(args);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string run_json = testing::ReadText(out / "run.json");
  const std::string map = testing::ReadText(out / "occluder/occluder.ot");
  ASSERT_FALSE(map.empty());
  // The same run again with a limit below the size of the map: it cannot complete.
  for (rlim_t limit : {rlim_t(2000), static_cast<rlim_t>(map.size() / 2)}) {
    std::string err;
    const int code = RunWithFileSizeLimit(args, limit, dir / "stderr.txt", &err);
    EXPECT_EQ(code, kExitOutput) << "limit " << limit << " B: " << err;
    EXPECT_NE(err.find("cannot write output: " + out.string()), std::string::npos) << err;
    EXPECT_NE(err.find("file size limit"), std::string::npos) << err;
    EXPECT_EQ(testing::ReadText(out / "run.json"), run_json) << "the previous run.json is intact";
    EXPECT_EQ(testing::ReadText(out / "occluder/occluder.ot"), map) << "the previous map is intact";
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_NE(e.path().filename().string().rfind(".tmp.", 0), 0u) << "temporary left: " << e.path();
  }
}

}  // namespace
}  // namespace obscura
