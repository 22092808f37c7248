// SPDX-License-Identifier: Apache-2.0
/// @file calibrate_scene.h
/// @brief `obscura calibrate`: refines a scene's calibration from its silhouettes and writes the
///        refined cameras (OpenCV YAML), calibrate.json and calibrate_residuals.png next to them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "obscura/calibration/refine_calibration.h"
#include "obscura/calibration/silhouette_source.h"

namespace obscura::calibration {

struct CalibrateOptions {
  std::filesystem::path out_cameras;        // refined calibration (OpenCV YAML)
  std::vector<std::string> fixed_names;     // cameras pinned by name; empty: the first camera
  SilhouetteLoadOptions silhouettes;
  RefineOptions refine;
  bool Check(std::string* error) const;
};

struct CalibrateSummary {
  nlohmann::json report;                 // what calibrate.json holds
  std::filesystem::path json_path, figure_path;
};

/// Loads the scene, refines its cameras and writes the three outputs. InputError for an unknown
/// camera in fixed_names or unreadable inputs.
CalibrateSummary CalibrateScene(const std::filesystem::path& scene_file, const CalibrateOptions& options);

/// Per-camera change between two calibrations: rotation (deg), centre (mm), focal (px), k1, k2.
nlohmann::json CameraChange(const Camera& before, const Camera& after);

/// The before/after figure: per view, the figure frame's silhouette with its contour samples
/// coloured by their gap (eq. C5), before on the left, after on the right.
cv::Mat ResidualFigure(const std::vector<Camera>& cameras, const LoadedSilhouettes& silhouettes,
                       const RefineResult& result);

}  // namespace obscura::calibration
