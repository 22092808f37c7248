// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace obscura {
namespace {
bool g_quiet = false;
}

void ConfigureLogging(bool quiet, int verbose) {
  static bool installed = false;
  if (!installed) {
    spdlog::set_default_logger(spdlog::stderr_color_mt("obscura"));
    spdlog::set_pattern("[%H:%M:%S] [%^%l%$] %v");
    installed = true;
  }
  g_quiet = quiet;
  if (quiet) spdlog::set_level(spdlog::level::warn);
  else if (verbose >= 2) spdlog::set_level(spdlog::level::trace);
  else if (verbose == 1) spdlog::set_level(spdlog::level::debug);
  else spdlog::set_level(spdlog::level::info);
}

bool ProgressEnabled() {
  if (g_quiet) return false;
  const char* env = std::getenv("OBSCURA_PROGRESS");
  if (env) return std::strcmp(env, "0") != 0;
  return ::isatty(STDERR_FILENO) != 0;
}

}  // namespace obscura
