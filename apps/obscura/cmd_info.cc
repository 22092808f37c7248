// SPDX-License-Identifier: Apache-2.0
/// @file cmd_info.cc
/// @brief `obscura info <scene.yaml> [--json]`: cameras, frames, volume and coverage.
#include <iostream>

#include "command_registry.h"
#include "obscura/core/scene.h"
#include "obscura/core/scene_info.h"

namespace {

void SetupInfo(CLI::App& root) {
  auto* cmd = root.add_subcommand("info", "Describe a scene: cameras, frames, volume, coverage");
  auto scene_path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("scene", *scene_path, "scene.yaml of a dataset")->required();
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([scene_path, json] {
    const obscura::Scene scene = obscura::LoadScene(*scene_path);
    const obscura::SceneInfo info = obscura::DescribeScene(scene);
    if (*json) std::cout << obscura::ToJson(info).dump(2) << "\n";
    else std::cout << obscura::ToText(info);
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupInfo);
