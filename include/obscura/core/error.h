// SPDX-License-Identifier: Apache-2.0
/// @file error.h
/// @brief Error categories shared by the library and the CLI.
///
/// The split follows docs/cli.md: bad user input (a file, a key, a camera, a frame) throws
/// InputError and the CLI exits with 3; bad command-line usage throws UsageError (exit 2); anything
/// else is an internal error (exit 1). Messages always name the culprit.
#pragma once

#include <stdexcept>
#include <string>

namespace obscura {

/// Exit codes of the `obscura` binary (documented in docs/cli.md).
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitUsage = 2, kExitBadInput = 3 };

/// Bad input data: a missing or malformed file, a wrong key or value, an inconsistent dataset.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad command-line usage that the argument parser itself cannot catch.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace obscura
