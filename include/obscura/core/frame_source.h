// SPDX-License-Identifier: Apache-2.0
/// @file frame_source.h
/// @brief Reads frames of one image stream (frames, background or masks) of a scene.
///
/// A stream is a pattern relative to scene.yaml. With `{frame}` (or `{frame:06d}` etc.) it names one
/// image per frame; without it, one video per camera read with cv::VideoCapture (sequential reads
/// are streamed, random access seeks). `{camera}` is replaced by the camera name.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "obscura/core/scene.h"

namespace obscura {

/// Expands {camera} and {frame}, {frame:0Nd}, {frame:d} in `pattern`. Throws InputError on an
/// unknown placeholder.
std::string ExpandFramePattern(const std::string& pattern, const std::string& camera, int frame);
/// True if the pattern names one file per frame (contains {frame...}).
bool IsImagePattern(const std::string& pattern);

class FrameSource {
 public:
  enum class Kind { kColor, kMask };
  /// `pattern` is relative to scene.root_dir; `stream_key` names the scene.yaml key in errors.
  FrameSource(const Scene& scene, std::string pattern, std::string stream_key, Kind kind);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  /// Reads one frame: 8UC3 BGR for colour streams, 8UC1 for masks. Throws InputError naming the
  /// file (and frame) if it is missing, unreadable, or its size differs from the calibration.
  cv::Mat Read(int camera_index, int frame) const;
  /// The path that frame `frame` of camera `camera_index` is read from.
  std::filesystem::path PathOf(int camera_index, int frame) const;
  /// Number of frames available from frame 0 (consecutive images, or the video's frame count).
  int CountAvailable(int camera_index) const;
  /// Throws InputError naming the camera, the frame and the file when a frame of `frames` is
  /// missing for some camera (image patterns: one stat per file; videos: too few frames). Run
  /// before the frame loop, so a missing frame is refused before any output is written.
  void CheckPresent(int first_frame, int last_frame) const;
  bool IsVideo() const { return !IsImagePattern(pattern_); }

 private:
  struct VideoState;
  const Scene& scene_;
  std::string pattern_;
  std::string stream_key_;
  Kind kind_;
  mutable std::vector<std::unique_ptr<VideoState>> videos_;
  mutable std::mutex mutex_;
};

}  // namespace obscura
