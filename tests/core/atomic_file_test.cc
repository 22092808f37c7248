// SPDX-License-Identifier: Apache-2.0
/// @file atomic_file_test.cc
/// @brief core/atomic_file.h under faults: a writer SIGKILLed mid-write, a writer that throws, and a
///        file size limit (RLIMIT_FSIZE, the stand-in for a full disk) leave the previous file
///        intact; the limit is an OutputError naming the file and the reason.
#include "obscura/core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "common/temp_dir.h"
#include "obscura/core/error.h"
#include <opencv2/imgcodecs.hpp>

namespace obscura {
namespace {
namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string Pattern(char c, size_t bytes) { return std::string(bytes, c); }

/// Temporaries left next to `target` (a killed writer cannot remove its own).
int Temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(".tmp.", 0) == 0;
  return n;
}

TEST(AtomicFile, WriterKilledMidWriteLeavesThePreviousFileIntact) {
  testing::TempDir dir("obscura_atomic_kill_");
  const fs::path target = dir / "state.bin";
  const std::string old_contents = Pattern('A', 1 << 16);
  WriteTextFileAtomically(target, old_contents);
  // A child rewrites the file in a loop with 64 MiB written in 64 KiB pieces; it is killed while a
  // temporary exists, i.e. in the middle of a write. Repeated until a kill lands mid-write.
  int killed_mid_write = 0;
  for (int attempt = 0; attempt < 20 && killed_mid_write < 3; ++attempt) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string piece = Pattern('B', 1 << 16);
      try {
        for (;;)
          WriteStreamAtomically(target, [&](std::ostream& out) {
            for (int i = 0; i < 1024; ++i) out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
          });
      } catch (...) {
      }
      ::_exit(1);
    }
    // Wait until the child's first temporary has grown past 1 MiB, then kill it.
    bool mid_write = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!mid_write && std::chrono::steady_clock::now() < deadline) {
      for (const auto& e : fs::directory_iterator(dir.path())) {
        std::error_code ec;
        if (e.path().filename().string().rfind(".tmp.", 0) == 0 && fs::file_size(e.path(), ec) > (1u << 20) && !ec)
          mid_write = true;
      }
      if (!mid_write) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    // The target is one complete version: the previous one, or a complete new one.
    const std::string now = ReadAll(target);
    const bool is_old = now == old_contents;
    const bool is_new = now.size() == (64u << 20) && now.find_first_not_of('B') == std::string::npos;
    EXPECT_TRUE(is_old || is_new) << "target has " << now.size() << " bytes after the kill";
    if (mid_write && Temporaries(dir.path()) > 0) ++killed_mid_write;
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (e.path().filename().string().rfind(".tmp.", 0) == 0) fs::remove(e.path());
    if (!is_old) WriteTextFileAtomically(target, old_contents);
  }
  EXPECT_GE(killed_mid_write, 1) << "no kill landed in the middle of a write";
}

TEST(AtomicFile, ThrowingWriterLeavesThePreviousFileAndNoTemporary) {
  testing::TempDir dir("obscura_atomic_throw_");
  const fs::path target = dir / "out.txt";
  WriteTextFileAtomically(target, "old\n");
  EXPECT_THROW(WriteStreamAtomically(target,
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw std::runtime_error("writer failed");
                                     }),
               OutputError);
  EXPECT_EQ(ReadAll(target), "old\n");
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(AtomicFile, InputErrorOfTheWriterPropagatesAsIs) {
  testing::TempDir dir("obscura_atomic_input_");
  EXPECT_THROW(WriteFileAtomically(dir / "x", [](const fs::path&) { throw InputError("bad"); }), InputError);
}

/// Runs `body` in a child with RLIMIT_FSIZE = limit_bytes (SIGXFSZ ignored, so writes fail with
/// EFBIG as on a full disk); returns the child's exit code.
template <typename Body>
int InChildWithFileSizeLimit(rlim_t limit_bytes, Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{limit_bytes, limit_bytes};
    if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) ::_exit(90);
    ::_exit(body());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(AtomicFile, FileSizeLimitIsAnOutputErrorAndKeepsThePreviousFile) {
  testing::TempDir dir("obscura_atomic_full_");
  const fs::path target = dir / "big.txt";
  WriteTextFileAtomically(target, "previous\n");
  const fs::path message = dir / "message.txt";
  const int code = InChildWithFileSizeLimit(1 << 20, [&] {
    try {
      WriteTextFileAtomically(target, Pattern('x', 4 << 20));
    } catch (const OutputError& e) {
      std::ofstream(message) << e.what();
      return 4;
    } catch (...) {
      return 1;
    }
    return 0;
  });
  EXPECT_EQ(code, 4);
  const std::string what = ReadAll(message);
  EXPECT_NE(what.find(target.string()), std::string::npos) << what;
  EXPECT_NE(what.find("file size limit"), std::string::npos) << what;
  EXPECT_EQ(ReadAll(target), "previous\n");
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(AtomicFile, UncheckedWriterHittingTheLimitIsCaughtByTheProbe) {
  // A writer that ignores its own write errors (like some libraries): the limit is still detected.
  testing::TempDir dir("obscura_atomic_probe_");
  const fs::path target = dir / "img.raw";
  WriteTextFileAtomically(target, "previous\n");
  const int code = InChildWithFileSizeLimit(1 << 20, [&] {
    try {
      WriteFileAtomically(target, [](const fs::path& tmp) {
        FILE* f = std::fopen(tmp.c_str(), "wb");
        const std::string chunk(1 << 16, 'y');
        for (int i = 0; i < 64; ++i) std::fwrite(chunk.data(), 1, chunk.size(), f);  // result ignored
        std::fclose(f);
      });
    } catch (const OutputError&) {
      return 4;
    } catch (...) {
      return 1;
    }
    return 0;
  });
  EXPECT_EQ(code, 4);
  EXPECT_EQ(ReadAll(target), "previous\n");
}

TEST(AtomicFile, ImageIsWrittenThroughTheEncoder) {
  testing::TempDir dir("obscura_atomic_image_");
  cv::Mat img(4, 5, CV_8UC1, cv::Scalar(7));
  WriteImageAtomically(dir / "a.png", img);
  const cv::Mat back = cv::imread((dir / "a.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::countNonZero(back != 7), 0);
}

}  // namespace
}  // namespace obscura
