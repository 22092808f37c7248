// SPDX-License-Identifier: Apache-2.0
/// @file calibration_score.cc
/// @brief Similarity-aligned rotation and centre errors of a calibration (calibration_score.h).
#include "obscura/eval/calibration_score.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

CalibrationScore ScoreCalibration(const std::vector<Camera>& estimate, const std::vector<Camera>& truth) {
  std::vector<const Camera*> matched;
  for (const Camera& t : truth) {
    const auto it = std::find_if(estimate.begin(), estimate.end(), [&](const Camera& e) { return e.name == t.name; });
    if (it == estimate.end()) throw InputError("eval-calib: camera '" + t.name + "' of the truth is not in the calibration");
    matched.push_back(&*it);
  }
  const int n = static_cast<int>(truth.size());
  Eigen::Matrix4d similarity = Eigen::Matrix4d::Identity();
  if (n >= 3) {
    Eigen::Matrix3Xd src(3, n), dst(3, n);
    for (int c = 0; c < n; ++c) {
      src.col(c) = matched[c]->CenterInWorld();
      dst.col(c) = truth[c].CenterInWorld();
    }
    similarity = Eigen::umeyama(src, dst, true);
  }
  const Eigen::Matrix3d sQ = similarity.topLeftCorner<3, 3>();
  CalibrationScore score;
  score.scale = std::cbrt(sQ.determinant());
  const Eigen::Matrix3d Q = sQ / score.scale;
  std::vector<double> rotations, centers;
  for (int c = 0; c < n; ++c) {
    CameraCalibrationError e;
    e.name = truth[c].name;
    // World change X' = s Q X + b: cam_from_world rotation becomes R Q^T.
    const Eigen::Matrix3d R = matched[c]->cam_from_world_R * Q.transpose();
    e.rotation_deg = Eigen::AngleAxisd(truth[c].cam_from_world_R.transpose() * R).angle() * 180.0 / 3.14159265358979323846;
    const Eigen::Vector3d center = sQ * matched[c]->CenterInWorld() + similarity.topRightCorner<3, 1>();
    e.center_mm = (center - truth[c].CenterInWorld()).norm() * 1e3;
    e.focal_px = std::abs(matched[c]->K(0, 0) - truth[c].K(0, 0));
    score.cameras.push_back(e);
    rotations.push_back(e.rotation_deg);
    centers.push_back(e.center_mm);
    score.max_focal_px = std::max(score.max_focal_px, e.focal_px);
  }
  score.max_rotation_deg = rotations.empty() ? 0.0 : *std::max_element(rotations.begin(), rotations.end());
  score.max_center_mm = centers.empty() ? 0.0 : *std::max_element(centers.begin(), centers.end());
  score.median_rotation_deg = Median(rotations);
  score.median_center_mm = Median(centers);
  return score;
}

nlohmann::json ToJson(const CalibrationScore& score) {
  nlohmann::json cams = nlohmann::json::array();
  for (const auto& e : score.cameras)
    cams.push_back({{"name", e.name}, {"rotation_deg", e.rotation_deg}, {"center_mm", e.center_mm}, {"focal_px", e.focal_px}});
  return {{"alignment_scale", score.scale},
          {"max_rotation_deg", score.max_rotation_deg},
          {"median_rotation_deg", score.median_rotation_deg},
          {"max_center_mm", score.max_center_mm},
          {"median_center_mm", score.median_center_mm},
          {"max_focal_px", score.max_focal_px},
          {"cameras", cams}};
}

std::string ToText(const CalibrationScore& score) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof(line), "%-12s %12s %12s %10s\n", "camera", "rotation_deg", "center_mm", "focal_px");
  os << line;
  for (const auto& e : score.cameras) {
    std::snprintf(line, sizeof(line), "%-12s %12.4f %12.2f %10.2f\n", e.name.c_str(), e.rotation_deg, e.center_mm, e.focal_px);
    os << line;
  }
  std::snprintf(line, sizeof(line),
                "rotation: max %.4f deg, median %.4f deg; centre: max %.2f mm, median %.2f mm (alignment scale %.6f)\n",
                score.max_rotation_deg, score.median_rotation_deg, score.max_center_mm, score.median_center_mm, score.scale);
  os << line;
  return os.str();
}

}  // namespace obscura::eval
