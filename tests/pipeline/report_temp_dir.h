// SPDX-License-Identifier: Apache-2.0
/// @file report_temp_dir.h
/// @brief A fresh, uniquely named temporary folder for the report tests, removed afterwards.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace obscura::testing {

class ReportTempDir {
 public:
  /// `prefix` names the test that owns the folder (e.g. "obscura_report_index_").
  explicit ReportTempDir(const std::string& prefix) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / (prefix + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ReportTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ReportTempDir(const ReportTempDir&) = delete;
  ReportTempDir& operator=(const ReportTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace obscura::testing
