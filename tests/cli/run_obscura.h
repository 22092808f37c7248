// SPDX-License-Identifier: Apache-2.0
/// @file run_obscura.h
/// @brief Runs the `obscura` binary (OBSCURA_BINARY) in a shell and captures exit code, stdout
/// and stderr, so CLI tests check exactly what a user sees.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "core/test_dataset.h"

namespace obscura::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `obscura <args...>`; each argument is quoted for the shell.
inline RunResult RunObscura(const std::vector<std::string>& args) {
  TempDir capture;
  std::string cmd = ShellQuote(OBSCURA_BINARY);
  for (const std::string& a : args) cmd += " " + ShellQuote(a);
  cmd += " >" + ShellQuote((capture / "out").string()) + " 2>" + ShellQuote((capture / "err").string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = ReadText(capture / "out");
  r.err = ReadText(capture / "err");
  return r;
}

}  // namespace obscura::testing
