// SPDX-License-Identifier: Apache-2.0
#include "command_registry.h"

namespace obscura::cli {

static std::vector<CommandSetup>& Registry() {
  static std::vector<CommandSetup> registry;
  return registry;
}

bool RegisterCommand(CommandSetup setup) {
  Registry().push_back(setup);
  return true;
}

const std::vector<CommandSetup>& RegisteredCommands() { return Registry(); }

}  // namespace obscura::cli
