// SPDX-License-Identifier: Apache-2.0
/// @file calibration_score.h
/// @brief `obscura eval-calib`: scores a calibration against the true one (gt/cameras.yaml) after
///        a similarity alignment (docs/eval.md, "Calibration"). The similarity (s, Q, b) is
///        Umeyama's least-squares fit of the camera centres (Umeyama, PAMI 1991); then per camera
///        rotation error = angle(R_true^T R Q^T) and centre error = |s Q C + b - C_true|.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "obscura/core/camera.h"

namespace obscura::eval {

struct CameraCalibrationError {
  std::string name;
  double rotation_deg = 0.0;
  double center_mm = 0.0;
  double focal_px = 0.0;  // |fx - fx_true|
};

struct CalibrationScore {
  std::vector<CameraCalibrationError> cameras;  // in the order of the truth
  double scale = 1.0;                           // s of the alignment
  double max_rotation_deg = 0.0, median_rotation_deg = 0.0;
  double max_center_mm = 0.0, median_center_mm = 0.0;
  double max_focal_px = 0.0;
};

/// Cameras are matched by name; InputError if a true camera is missing from `estimate`. With fewer
/// than 3 cameras the alignment is the identity.
CalibrationScore ScoreCalibration(const std::vector<Camera>& estimate, const std::vector<Camera>& truth);

nlohmann::json ToJson(const CalibrationScore& score);
std::string ToText(const CalibrationScore& score);

}  // namespace obscura::eval
