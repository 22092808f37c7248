// SPDX-License-Identifier: Apache-2.0
/// @file perturb_calibration.h
/// @brief `obscura synth --perturb-calibration DEG,METRES[,SEED]`: test data for `obscura calibrate`
///        (docs/calibration.md, "Test data"). Every camera but the first is rotated about its centre
///        by exactly DEG about a random axis and its centre moved by exactly METRES in a random
///        direction; the first camera is the gauge and keeps its pose.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura::synth {

struct CalibrationPerturbation {
  double rotation_deg = 0.0;
  double translation_m = 0.0;
  unsigned seed = 1;
  bool Check(std::string* error) const;
};

/// Parses "DEG,METRES[,SEED]"; UsageError otherwise.
CalibrationPerturbation ParseCalibrationPerturbation(const std::string& text);

/// The perturbed cameras (camera 0 unchanged). Deterministic in the seed.
std::vector<Camera> PerturbCameras(const std::vector<Camera>& cameras, const CalibrationPerturbation& perturbation);

/// In a dataset written by GenerateDataset: moves the true calib/cameras.yaml to gt/cameras.yaml
/// and writes the perturbed one in its place (both atomically).
void PerturbDatasetCalibration(const std::filesystem::path& dataset_dir, const CalibrationPerturbation& perturbation);

}  // namespace obscura::synth
