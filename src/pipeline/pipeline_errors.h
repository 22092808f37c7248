// SPDX-License-Identifier: Apache-2.0
/// @file pipeline_errors.h
/// @brief Private to the pipeline: the first exception of a TBB pipeline's filters, kept instead
///        of propagated.
///
/// An exception that leaves a filter cancels the pipeline's task group, and with it every nested
/// parallel algorithm still running in the other frames in flight: a tbb::parallel_for inside the
/// hull then returns with part of its iterations skipped and the hull reads unfilled results (a
/// segfault on a bad mask in frame 1 while frame 0's hull ran; tests/cli/bad_corpus_test.cc).
/// Wrapped filters catch the exception instead, the source stops, the frames in flight pass the
/// remaining filters without work, and RethrowIfAny throws it once the pipeline has drained.
#pragma once

#include <tbb/parallel_pipeline.h>

#include <atomic>
#include <exception>
#include <mutex>
#include <type_traits>

namespace obscura::pipeline_internal {

class PipelineErrors {
 public:
  /// The source filter: stops the pipeline on its own exception or on any filter's.
  template <typename F>
  auto Source(F body) {
    return [this, body](tbb::flow_control& fc) {
      using R = decltype(body(fc));
      if (failed_.load()) {
        fc.stop();
        return R();
      }
      try {
        return body(fc);
      } catch (...) {
        Record();
        fc.stop();
        return R();
      }
    };
  }
  /// A middle or final filter taking the frame `T`: no work once any filter failed.
  template <typename T, typename F>
  auto Stage(F body) {
    return [this, body](T w) {
      using R = decltype(body(w));
      if constexpr (std::is_void_v<R>) {
        if (failed_.load()) return;
        try {
          body(w);
        } catch (...) {
          Record();
        }
      } else {
        if (failed_.load()) return R(w);
        try {
          return body(w);
        } catch (...) {
          Record();
          return R(w);
        }
      }
    };
  }
  void RethrowIfAny() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  void Record() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) first_ = std::current_exception();
    failed_.store(true);
  }
  std::mutex mutex_;
  std::exception_ptr first_;
  std::atomic<bool> failed_{false};
};

}  // namespace obscura::pipeline_internal
