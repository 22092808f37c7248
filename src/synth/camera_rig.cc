// SPDX-License-Identifier: Apache-2.0
/// @file camera_rig.cc
/// @brief cam_from_world of a look-at camera: rows of R are the camera axes in world coordinates.
#include "obscura/synth/camera_rig.h"

#include <Eigen/Geometry>
#include <cmath>

namespace obscura::synth {

Camera MakeLookAtCamera(const std::string& name, const Eigen::Vector3d& position, const Eigen::Vector3d& target,
                        int width, int height, double hfov_deg, const Eigen::Vector2d& principal_offset_px,
                        double k1, double k2, double roll_deg) {
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  const double f = 0.5 * width / std::tan(0.5 * hfov_deg * 3.14159265358979323846 / 180.0);
  cam.K << f, 0, 0.5 * (width - 1) + principal_offset_px.x(), 0, f, 0.5 * (height - 1) + principal_offset_px.y(), 0, 0, 1;
  cam.dist << k1, k2, 0, 0, 0;
  const Eigen::Vector3d z_cam = (target - position).normalized();              // optical axis
  const Eigen::Vector3d x_level = z_cam.cross(Eigen::Vector3d::UnitZ()).normalized();  // image right (no roll)
  const Eigen::Vector3d y_level = z_cam.cross(x_level);                                // image down (no roll)
  // Roll about the optical axis: the image axes turn by roll_deg (x towards y).
  const double roll = roll_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d x_cam = std::cos(roll) * x_level + std::sin(roll) * y_level;
  const Eigen::Vector3d y_cam = z_cam.cross(x_cam);
  cam.cam_from_world_R.row(0) = x_cam.transpose();
  cam.cam_from_world_R.row(1) = y_cam.transpose();
  cam.cam_from_world_R.row(2) = z_cam.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * position;
  return cam;
}

}  // namespace obscura::synth
