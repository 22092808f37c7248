// SPDX-License-Identifier: Apache-2.0
/// @file atomic_file.h
/// @brief Atomic file output: write to a temporary sibling, then rename over the target.
///
/// A crash (or an exception in the writer) never leaves a truncated output behind: either the old
/// file or the complete new one exists. The temporary keeps the target's extension so that
/// libraries which pick a format from the extension (OpenCV, OctoMap) still work.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace obscura {

/// Calls `write(tmp_path)`, then renames tmp_path to `path` (creating parent folders). If `write`
/// throws or leaves no file, the temporary is removed and the exception propagates.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp_path)>& write);

/// Writes a string to `path` atomically.
void WriteTextFileAtomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace obscura
