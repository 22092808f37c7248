// SPDX-License-Identifier: Apache-2.0
/// @file cmd_gt_masks.cc
/// @brief `obscura gt-masks <dataset> [--out DIR]`: true silhouettes as 0/255 masks plus
///        scene_ceiling.yaml (the visual hull of the true silhouettes; docs/report.md).
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "obscura/core/error.h"
#include "obscura/synth/gt_masks.h"

namespace {

void SetupGtMasks(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "gt-masks", "Write a synthetic dataset's true silhouettes as masks and scene_ceiling.yaml that uses them");
  auto dataset = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto visible = std::make_shared<bool>(false);
  cmd->add_option("dataset", *dataset, "Dataset folder (or its scene.yaml) with gt/silhouettes/")->required();
  cmd->add_option("--out", *out, "Folder of the masks (default: <dataset>/gt_masks)");
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  cmd->add_flag("--visible", *visible,
                "Convert the true visible masks (gt/masks: static occluders cut people) into gt_visible_masks/ "
                "and scene_visible.yaml instead (a perfect segmentation of the images)");
  cmd->callback([=] {
    obscura::GtMasksOptions options;
    options.visible = *visible;
    options.out_dir = *out;
    const obscura::GtMasksSummary s = obscura::WriteGtMasks(*dataset, options);
    if (*json) {
      std::cout << nlohmann::json{{"masks_written", s.masks_written},
                                  {"cameras", s.cameras},
                                  {"frames", s.frames},
                                  {"mean_foreground_fraction", s.mean_foreground_fraction},
                                  {"masks_dir", s.masks_dir.string()},
                                  {"ceiling_scene", s.ceiling_scene.string()},
                                  {"total_s", s.total_s}}
                       .dump(2)
                << "\n";
      return;
    }
    std::cout << "gt-masks: " << s.masks_written << " masks (" << s.cameras << " cameras x " << s.frames
              << " frames, mean foreground " << s.mean_foreground_fraction * 100 << " % of the pixels) in "
              << s.total_s << " s\n"
              << "gt-masks: masks:   " << s.masks_dir.string() << "\n"
              << "gt-masks: ceiling: " << s.ceiling_scene.string()
              << "  (obscura reconstruct " << s.ceiling_scene.string() << " --out DIR)\n";
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupGtMasks);
