// SPDX-License-Identifier: Apache-2.0
/// @file progress.h
/// @brief A progress bar with rate and ETA on stderr, for long jobs (synth, reconstruct, bench).
///
/// Drawn only when ProgressEnabled() (a terminal, or OBSCURA_PROGRESS=1); otherwise it logs one
/// info line every ~10% so that batch logs still show progress. Thread-safe Tick().
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace obscura {

class ProgressBar {
 public:
  ProgressBar(std::string label, long total);
  ~ProgressBar();  // finishes the line
  void Tick(long n = 1);
  void Finish();

 private:
  void Draw(long done);
  std::string label_;
  long total_;
  std::atomic<long> done_{0};
  bool draw_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace obscura
