// SPDX-License-Identifier: Apache-2.0
/// @file temp_dir.h
/// @brief The one temporary-folder helper of the test suite: a fresh, uniquely named folder under
///        the system temp dir, removed with its contents on destruction.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <random>
#include <string>

namespace obscura::testing {

class TempDir {
 public:
  /// `prefix` names the owner in the folder name (e.g. "obscura_report_index_"); the rest (process
  /// id, a per-process counter, a random number) makes it unique across parallel ctest runs.
  explicit TempDir(const std::string& prefix = "obscura_test_") {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            (prefix + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
             std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& rel) const { return path_ / rel; }

 private:
  std::filesystem::path path_;
};

}  // namespace obscura::testing
