// SPDX-License-Identifier: Apache-2.0
/// @file main.cc
/// @brief `obscura`: one binary, one subcommand per job (docs/cli.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "command_registry.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/logging.h"
#include "obscura/core/options_error.h"

int main(int argc, char** argv) {
  CLI::App app{"Obscura: multi-view silhouette reconstruction with occlusion reasoning"};
  app.set_version_flag("--version", std::string("obscura ") + OBSCURA_VERSION);
  bool quiet = false;
  int verbose = 0;
  app.add_flag("-q,--quiet", quiet, "Only print warnings and errors");
  app.add_flag("-v,--verbose", verbose, "More log output (-vv for debug traces)");
  app.require_subcommand(1);
  app.fallthrough();
  app.parse_complete_callback([&] { obscura::ConfigureLogging(quiet, verbose); });
  for (auto setup : obscura::cli::RegisteredCommands()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? obscura::kExitOk : obscura::kExitUsage;
  } catch (const obscura::OptionsError& e) {
    std::cerr << "obscura: bad option: " << e.what() << "\n";
    return obscura::kExitUsage;
  } catch (const obscura::UsageError& e) {
    std::cerr << "obscura: usage error: " << e.what() << "\n";
    return obscura::kExitUsage;
  } catch (const obscura::InputError& e) {
    std::cerr << "obscura: bad input: " << e.what() << "\n";
    return obscura::kExitBadInput;
  } catch (const obscura::OutputError& e) {
    std::cerr << "obscura: cannot write output: " << e.what() << "\n";
    return obscura::kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "obscura: internal error: " << e.what() << "\n";
    return obscura::kExitInternal;
  }
  return obscura::kExitOk;
}
