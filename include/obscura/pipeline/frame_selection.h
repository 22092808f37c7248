// SPDX-License-Identifier: Apache-2.0
/// @file frame_selection.h
/// @brief The `--frames a:b` argument: parsing and validation against a scene's frame_range.
///
/// Syntax: `a:b` (inclusive, like scene.yaml's `frame_range`) or a single frame `a`. A malformed
/// argument is a UsageError (exit 2); a well-formed range that is not inside the scene's
/// frame_range is an InputError (exit 3) naming the scene file and its frame_range.
#pragma once

#include <string>

#include "obscura/core/scene.h"

namespace obscura {

/// Parses "a:b" or "a" (non-negative integers, a <= b). Throws UsageError otherwise.
FrameRange ParseFrameRange(const std::string& text);

/// Checks that `range` lies inside scene.frame_range. Throws InputError otherwise.
void ValidateFrameRange(const Scene& scene, const FrameRange& range);

/// Formats a range as "a:b".
std::string FormatFrameRange(const FrameRange& range);

}  // namespace obscura
