// SPDX-License-Identifier: Apache-2.0
/// @file logging.h
/// @brief spdlog set-up shared by the CLI and tests: logs go to stderr, results to stdout.
#pragma once

namespace obscura {

/// quiet: warnings and errors only; verbose 1: debug, 2+: trace; default info.
void ConfigureLogging(bool quiet, int verbose);
/// True when progress bars should be drawn (stderr is a terminal or OBSCURA_PROGRESS=1, and not quiet).
bool ProgressEnabled();

}  // namespace obscura
