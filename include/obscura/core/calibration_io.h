// SPDX-License-Identifier: Apache-2.0
/// @file calibration_io.h
/// @brief Reading and writing camera calibrations.
///
/// Native format: the OpenCV FileStorage YAML of shared/spec/dataset-format.md (`cameras:` list
/// with name, image_width, image_height, K, dist, R, t). Importers/exporters: Middlebury
/// `*_par.txt`, COLMAP text models (cameras.txt + images.txt) and raw 3x4 projection matrices.
/// Every reader validates each camera (Camera::Validate) and throws InputError naming the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura {

/// Reads calib/cameras.yaml (OpenCV FileStorage YAML or XML).
std::vector<Camera> ReadCamerasOpenCv(const std::filesystem::path& path);
/// Writes the OpenCV FileStorage YAML of the dataset contract, atomically.
void WriteCamerasOpenCv(const std::filesystem::path& path, const std::vector<Camera>& cameras);

/// Calibration file formats known to `obscura convert-calib`.
enum class CalibFormat {
  kOpenCvYaml,        // *.yaml / *.yml / *.xml, the native contract
  kMiddleburyPar,     // *_par.txt: "N" then "name k11..k33 r11..r33 t1 t2 t3" per line
  kColmapText,        // a folder (or its cameras.txt / images.txt) with a COLMAP text model
  kProjectionMatrices // *.txt / *.P: "name width height p11 ... p34" per line (row-major 3x4)
};

/// Picks the format from the path (extension, file name, or folder contents).
CalibFormat GuessCalibFormat(const std::filesystem::path& path);
/// Parses "opencv", "middlebury", "colmap", "pmatrix"; throws UsageError otherwise.
CalibFormat ParseCalibFormat(const std::string& name);

/// Middlebury `*_par.txt`. Image sizes are not in the file: they are read from the image named
/// in each line, next to the par file; if absent, `default_width/height` are used (if > 0), else
/// InputError.
std::vector<Camera> ReadMiddleburyPar(const std::filesystem::path& path, int default_width = 0,
                                      int default_height = 0);
void WriteMiddleburyPar(const std::filesystem::path& path, const std::vector<Camera>& cameras);

/// COLMAP text model: `path` is the folder holding cameras.txt and images.txt. Supported camera
/// models: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV. Camera names are the image names
/// without extension.
std::vector<Camera> ReadColmapText(const std::filesystem::path& folder);
/// Writes cameras.txt, images.txt (and an empty points3D.txt) into `folder` as OPENCV (or PINHOLE
/// when there is no distortion) models.
void WriteColmapText(const std::filesystem::path& folder, const std::vector<Camera>& cameras);

/// Raw projection matrices, one camera per line: "name width height p11 ... p34". Each P is
/// RQ-decomposed into K (positive diagonal), R (det +1) and t; distortion is zero.
std::vector<Camera> ReadProjectionMatrices(const std::filesystem::path& path);
void WriteProjectionMatrices(const std::filesystem::path& path, const std::vector<Camera>& cameras);

/// Decomposes P = K [R | t] (up to scale) by RQ decomposition. Throws InputError if P's left 3x3
/// block is singular.
Camera CameraFromProjectionMatrix(const Eigen::Matrix<double, 3, 4>& P, const std::string& name,
                                  int width, int height);

/// Reads any supported format (guessed from the path unless given).
std::vector<Camera> ReadCalibration(const std::filesystem::path& path, CalibFormat format);
void WriteCalibration(const std::filesystem::path& path, CalibFormat format,
                      const std::vector<Camera>& cameras);

}  // namespace obscura
