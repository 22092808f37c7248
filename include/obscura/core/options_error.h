// SPDX-License-Identifier: Apache-2.0
/// @file options_error.h
/// @brief The one exception of a failed options check, and the one way to raise it.
///
/// Every options struct has `bool Check(std::string* error) const` (nested structs prefix their
/// reasons with their key: "evidence: sensor: p_detect must be ..."). Code that needs valid options
/// calls CheckOptions, which throws OptionsError: a usage error (it derives from UsageError,
/// core/error.h), exit code 2 (kExitUsage; docs/cli.md), whatever set the value: a flag, a
/// `--config` file, a caller of the library. Options read back from a data file (those stored in an
/// occluder.ot, a synth spec file) are that file's InputError instead (exit 3).
#pragma once

#include <string>

#include "obscura/core/error.h"

namespace obscura {

class OptionsError : public UsageError {
 public:
  using UsageError::UsageError;
};

/// Throws OptionsError("<what>: <reason>") when !options.Check(&reason).
template <typename Options>
void CheckOptions(const Options& options, const std::string& what) {
  std::string reason;
  if (!options.Check(&reason)) throw OptionsError(what + ": " + reason);
}

}  // namespace obscura
