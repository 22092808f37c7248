// SPDX-License-Identifier: Apache-2.0
/// @file command_registry.h
/// @brief Subcommands register themselves; main() builds the CLI11 app from the registry.
///
/// Each apps/obscura/cmd_<name>.cc defines a setup function that adds one CLI11 subcommand and its
/// callback, and registers it with `OBSCURA_REGISTER_COMMAND(Setup)`. Callbacks stay thin: parse
/// options, call the library, print. They report errors by throwing obscura::InputError (exit 3),
/// obscura::UsageError (exit 2) or anything else (exit 1).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace obscura::cli {

using CommandSetup = void (*)(CLI::App& root);

/// Adds a setup function; returns true so that it can initialize a static.
bool RegisterCommand(CommandSetup setup);
const std::vector<CommandSetup>& RegisteredCommands();

}  // namespace obscura::cli

#define OBSCURA_REGISTER_COMMAND(setup) \
  static const bool obscura_registered_##setup = ::obscura::cli::RegisterCommand(&setup)
