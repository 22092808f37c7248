// SPDX-License-Identifier: Apache-2.0
/// @file cmd_convert_calib.cc
/// @brief `obscura convert-calib IN OUT [--from F] [--to F] [--width W --height H]`.
///
/// Converts a calibration between OpenCV YAML (the dataset contract), Middlebury `*_par.txt`,
/// COLMAP text models and raw 3x4 projection matrices (docs/calibration.md). Formats are guessed
/// from the paths unless given. Conversions that would lose information (distortion into a format
/// without it, skew into COLMAP) are refused with exit code 3.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "command_registry.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace {

const char* FormatName(obscura::CalibFormat f) {
  switch (f) {
    case obscura::CalibFormat::kOpenCvYaml: return "opencv";
    case obscura::CalibFormat::kMiddleburyPar: return "middlebury";
    case obscura::CalibFormat::kColmapText: return "colmap";
    case obscura::CalibFormat::kProjectionMatrices: return "pmatrix";
  }
  return "?";
}

struct ConvertCalibArgs {
  std::string in, out, from, to;
  int width = 0, height = 0;
};

void SetupConvertCalib(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "convert-calib", "Convert a calibration between OpenCV YAML, Middlebury *_par.txt, COLMAP text and P matrices");
  auto args = std::make_shared<ConvertCalibArgs>();
  cmd->add_option("in", args->in, "Input calibration (file, or COLMAP folder)")->required();
  cmd->add_option("out", args->out, "Output calibration (file, or COLMAP folder)")->required();
  cmd->add_option("--from", args->from, "Input format: opencv, middlebury, colmap, pmatrix (default: guessed)");
  cmd->add_option("--to", args->to, "Output format: opencv, middlebury, colmap, pmatrix (default: guessed)");
  cmd->add_option("--width", args->width, "Image width for Middlebury input whose images are not next to it")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--height", args->height, "Image height for Middlebury input whose images are not next to it")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] {
    namespace fs = std::filesystem;
    if ((args->width > 0) != (args->height > 0)) throw obscura::UsageError("give both --width and --height");
    if (!fs::exists(args->in)) throw obscura::InputError(args->in + ": calibration file not found");
    const obscura::CalibFormat from =
        args->from.empty() ? obscura::GuessCalibFormat(args->in) : obscura::ParseCalibFormat(args->from);
    const obscura::CalibFormat to =
        args->to.empty() ? obscura::GuessCalibFormat(args->out) : obscura::ParseCalibFormat(args->to);
    const std::vector<obscura::Camera> cameras =
        from == obscura::CalibFormat::kMiddleburyPar
            ? obscura::ReadMiddleburyPar(args->in, args->width, args->height)
            : obscura::ReadCalibration(args->in, from);
    obscura::WriteCalibration(args->out, to, cameras);
    spdlog::info("converted {} cameras: {} ({}) -> {} ({})", cameras.size(), args->in, FormatName(from), args->out,
                 FormatName(to));
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupConvertCalib);
