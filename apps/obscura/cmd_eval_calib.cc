// SPDX-License-Identifier: Apache-2.0
/// @file cmd_eval_calib.cc
/// @brief `obscura eval-calib <dataset> <cameras.yaml> [--json]`: a calibration against the
///        dataset's gt/cameras.yaml after a similarity alignment (docs/eval.md, "Calibration").
#include <filesystem>
#include <iostream>

#include "command_registry.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/eval/calibration_score.h"

namespace {

void SetupEvalCalib(CLI::App& root) {
  auto* cmd = root.add_subcommand("eval-calib", "Score a calibration against a dataset's gt/cameras.yaml (similarity-aligned)");
  auto dataset = std::make_shared<std::string>();
  auto calib = std::make_shared<std::string>();
  auto truth = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("dataset", *dataset, "Dataset folder with gt/cameras.yaml (or its scene.yaml)")->required();
  cmd->add_option("calibration", *calib, "Calibration to score (default: the dataset's calib/cameras.yaml)");
  cmd->add_option("--truth", *truth, "True calibration (default: <dataset>/gt/cameras.yaml)");
  cmd->add_flag("--json", *json, "Print JSON instead of a table");
  cmd->callback([=] {
    std::filesystem::path dir = *dataset;
    if (std::filesystem::is_regular_file(dir)) dir = dir.parent_path();
    const std::filesystem::path truth_path = truth->empty() ? dir / "gt" / "cameras.yaml" : std::filesystem::path(*truth);
    const std::filesystem::path calib_path = calib->empty() ? dir / "calib" / "cameras.yaml" : std::filesystem::path(*calib);
    if (!std::filesystem::exists(truth_path))
      throw obscura::InputError(truth_path.string() + ": no true calibration (obscura synth --perturb-calibration writes it)");
    const auto score = obscura::eval::ScoreCalibration(obscura::ReadCamerasOpenCv(calib_path),
                                                       obscura::ReadCamerasOpenCv(truth_path));
    if (*json) std::cout << obscura::eval::ToJson(score).dump(2) << "\n";
    else std::cout << obscura::eval::ToText(score);
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupEvalCalib);
