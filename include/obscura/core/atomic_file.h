// SPDX-License-Identifier: Apache-2.0
/// @file atomic_file.h
/// @brief Atomic, durable file output: write a temporary sibling, fsync it, rename it over the
///        target, fsync the folder.
///
/// A crash, a SIGKILL, a power cut or an exception in the writer never leaves a truncated output
/// behind: either the old file or the complete new one exists (tests/core/atomic_file_test.cc kills
/// a writer mid-write). The temporary keeps the target's extension so that libraries which pick a
/// format from the extension (OpenCV, OctoMap) still work; a killed writer may leave the temporary
/// (`.tmp.<pid>.<n>.<name>`) next to the target, never the target itself half-written.
///
/// A full disk or a file size limit (ENOSPC, EFBIG, EDQUOT) while writing is detected even when the
/// writing library does not check its writes: after the writer returns, one byte is appended to the
/// temporary and removed again, so an exhausted device or limit fails there; then fsync reports any
/// deferred write error. Such failures, and any failure of the writer or of the rename, throw
/// OutputError (exit code 4) naming the target and the system's reason; the target is untouched
/// and the temporary removed.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace obscura {

/// Exit code of the `obscura` binary for an OutputError (docs/cli.md; the others are in error.h).
inline constexpr int kExitOutput = 4;

/// An output that could not be written (disk full, file size limit, permission denied, read-only
/// file system): the CLI exits with kExitOutput. The previous version of the file is untouched.
/// The message names the file and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Calls `write(tmp_path)`, checks and fsyncs tmp_path, renames it to `path` (creating parent
/// folders) and fsyncs the folder. If `write` throws or leaves no file, the temporary is removed
/// and the exception propagates: InputError / UsageError / OutputError as they are, anything
/// else as OutputError naming `path`.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp_path)>& write);

/// Writes through a binary std::ostream on the temporary; a stream in a failed state after
/// `write` (or after its flush) is an OutputError with the system's reason.
void WriteStreamAtomically(const std::filesystem::path& path, const std::function<void(std::ostream& out)>& write);

/// Writes a string to `path` atomically.
void WriteTextFileAtomically(const std::filesystem::path& path, const std::string& contents);

/// Encodes `image` in the format of `path`'s extension (cv::imencode with `params`) and writes the
/// bytes atomically: OpenCV's own file writers do not report every failed write.
void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image, const std::vector<int>& params = {});

}  // namespace obscura
