// SPDX-License-Identifier: Apache-2.0
/// @file refusal.h
/// @brief What every refused bad input must look like from outside (issue 19): exit code 3, a
///        message naming the culprit, nothing on stdout, and no partial output: no run.json, no
///        occluder map, no temporary left by a writer.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/run_obscura.h"
#include "obscura/core/error.h"

namespace obscura::testing {

/// Files under `out` that a refused run must not leave: run.json, occluder maps, temporaries.
inline std::vector<std::string> PartialOutputs(const std::filesystem::path& out) {
  std::vector<std::string> found;
  if (!std::filesystem::exists(out)) return found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == "run.json" || name == "occluder.ot" || name.rfind(".tmp.", 0) == 0)
      found.push_back(e.path().string());
  }
  return found;
}

/// Runs `obscura args...` and expects a refusal: exit 3, every needle in stderr, nothing on
/// stdout, no partial output under `out` (may be empty). Returns stderr.
inline std::string ExpectRefused(const std::vector<std::string>& args, const std::vector<std::string>& needles,
                                 const std::filesystem::path& out = {}) {
  const RunResult r = RunObscura(args);
  EXPECT_EQ(r.exit_code, kExitBadInput) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "stderr lacks '" << n << "': " << r.err;
  if (!out.empty())
    for (const std::string& f : PartialOutputs(out)) ADD_FAILURE() << "partial output left behind: " << f;
  return r.err;
}

}  // namespace obscura::testing
