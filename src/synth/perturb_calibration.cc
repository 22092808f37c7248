// SPDX-License-Identifier: Apache-2.0
/// @file perturb_calibration.cc
/// @brief Exact-size random rotation and centre perturbations of a rig (perturb_calibration.h).
#include "obscura/synth/perturb_calibration.h"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <sstream>

#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace obscura::synth {
namespace {

Eigen::Vector3d RandomUnitVector(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (;;) {
    const Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
    if (v.norm() > 1e-6) return v.normalized();
  }
}

}  // namespace

bool CalibrationPerturbation::Check(std::string* error) const {
  if (!(rotation_deg >= 0 && rotation_deg <= 45)) return *error = "rotation must be in [0, 45] degrees", false;
  if (!(translation_m >= 0 && translation_m <= 10)) return *error = "translation must be in [0, 10] metres", false;
  return true;
}

CalibrationPerturbation ParseCalibrationPerturbation(const std::string& text) {
  CalibrationPerturbation p;
  std::stringstream in(text);
  std::string item;
  std::vector<std::string> items;
  while (std::getline(in, item, ',')) items.push_back(item);
  try {
    if (items.size() < 2 || items.size() > 3) throw std::invalid_argument("");
    size_t used = 0;
    p.rotation_deg = std::stod(items[0], &used);
    if (used != items[0].size()) throw std::invalid_argument("");
    p.translation_m = std::stod(items[1], &used);
    if (used != items[1].size()) throw std::invalid_argument("");
    if (items.size() == 3) {
      const long seed = std::stol(items[2], &used);
      if (used != items[2].size() || seed < 0) throw std::invalid_argument("");
      p.seed = static_cast<unsigned>(seed);
    }
  } catch (const std::exception&) {
    throw UsageError("--perturb-calibration: expected DEG,METRES[,SEED], got '" + text + "'");
  }
  std::string error;
  if (!p.Check(&error)) throw UsageError("--perturb-calibration: " + error);
  return p;
}

std::vector<Camera> PerturbCameras(const std::vector<Camera>& cameras, const CalibrationPerturbation& perturbation) {
  std::mt19937 rng(perturbation.seed);
  std::vector<Camera> out = cameras;
  const double angle = perturbation.rotation_deg * 3.14159265358979323846 / 180.0;
  for (size_t c = 1; c < out.size(); ++c) {
    const Eigen::Vector3d axis = RandomUnitVector(rng), direction = RandomUnitVector(rng);
    const Eigen::Vector3d center = cameras[c].CenterInWorld() + perturbation.translation_m * direction;
    // Rotation about the camera centre: the camera frame turns by `angle` about `axis` (camera axes).
    out[c].cam_from_world_R = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * cameras[c].cam_from_world_R;
    out[c].cam_from_world_t = -out[c].cam_from_world_R * center;
  }
  return out;
}

void PerturbDatasetCalibration(const std::filesystem::path& dataset_dir, const CalibrationPerturbation& perturbation) {
  const std::filesystem::path calib = dataset_dir / "calib" / "cameras.yaml";
  const std::vector<Camera> truth = ReadCamerasOpenCv(calib);
  WriteCamerasOpenCv(dataset_dir / "gt" / "cameras.yaml", truth);
  WriteCamerasOpenCv(calib, PerturbCameras(truth, perturbation));
}

}  // namespace obscura::synth
