// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/progress.h"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "obscura/core/logging.h"

namespace obscura {

ProgressBar::ProgressBar(std::string label, long total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), draw_(ProgressEnabled()),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Tick(long n) {
  const long done = done_ += n;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (draw_) {
    if (done >= total_ || now - last_draw_ > std::chrono::milliseconds(100)) {
      last_draw_ = now;
      Draw(done);
    }
  } else {
    const int decile = static_cast<int>(10 * done / total_);
    if (decile > last_decile_ && decile < 10) {
      last_decile_ = decile;
      if (decile > 0) spdlog::info("{}: {}/{} ({}%)", label_, done, total_, decile * 10);
    }
  }
}

void ProgressBar::Draw(long done) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = std::min(1.0, static_cast<double>(done) / total_);
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  const int width = 30;
  const int filled = static_cast<int>(frac * width);
  std::string bar(filled, '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r%s [%s] %ld/%ld  %.1f/s  ETA %.0fs ", label_.c_str(), bar.c_str(), done, total_,
               elapsed > 0 ? done / elapsed : 0.0, eta);
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (draw_) {
    Draw(done_);
    std::fprintf(stderr, "\n");
  }
  spdlog::info("{}: {} done in {:.2f} s", label_, done_.load(), elapsed);
}

}  // namespace obscura
