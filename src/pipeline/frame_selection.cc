// SPDX-License-Identifier: Apache-2.0
/// @file frame_selection.cc
/// @brief `--frames a:b` parsing (UsageError) and validation against the scene (InputError).
#include "obscura/pipeline/frame_selection.h"

#include <cctype>

#include "obscura/core/error.h"

namespace obscura {
namespace {

bool ParseNonNegative(const std::string& s, int* value) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  *value = std::stoi(s);
  return true;
}

}  // namespace

FrameRange ParseFrameRange(const std::string& text) {
  const std::string expected = "expected 'a:b' (inclusive, non-negative integers, a <= b) or a single frame 'a'";
  const size_t colon = text.find(':');
  FrameRange r;
  if (colon == std::string::npos) {
    if (!ParseNonNegative(text, &r.first)) throw UsageError("--frames '" + text + "': " + expected);
    r.last = r.first;
    return r;
  }
  if (!ParseNonNegative(text.substr(0, colon), &r.first) ||
      !ParseNonNegative(text.substr(colon + 1), &r.last) || r.last < r.first)
    throw UsageError("--frames '" + text + "': " + expected);
  return r;
}

void ValidateFrameRange(const Scene& scene, const FrameRange& range) {
  const FrameRange& s = scene.frame_range;
  if (range.Count() <= 0 || range.first < s.first || range.last > s.last)
    throw InputError("--frames " + FormatFrameRange(range) + " is outside the frame_range [" +
                     std::to_string(s.first) + ", " + std::to_string(s.last) + "] of " +
                     scene.scene_file.string());
}

std::string FormatFrameRange(const FrameRange& range) {
  return std::to_string(range.first) + ":" + std::to_string(range.last);
}

}  // namespace obscura
