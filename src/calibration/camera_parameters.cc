// SPDX-License-Identifier: Apache-2.0
/// @file camera_parameters.cc
/// @brief The double form of the corrected camera (camera_parameters.h, eq. C2).
#include "obscura/calibration/camera_parameters.h"

namespace obscura::calibration {

Camera ApplyParameters(const Camera& base, const PoseBlock& pose, const IntrinsicBlock& intrinsics) {
  Camera cam = base;
  Eigen::Matrix3d delta_R;
  ceres::AngleAxisToRotationMatrix(pose.data(), ceres::ColumnMajorAdapter3x3(delta_R.data()));
  const Eigen::Vector3d center = base.CenterInWorld() + Eigen::Vector3d(pose[3], pose[4], pose[5]);
  cam.cam_from_world_R = delta_R * base.cam_from_world_R;
  cam.cam_from_world_t = -cam.cam_from_world_R * center;
  cam.K(0, 0) = base.K(0, 0) * (1.0 + intrinsics[0]);
  cam.K(1, 1) = base.K(1, 1) * (1.0 + intrinsics[0]);
  cam.dist[0] = base.dist[0] + intrinsics[1];
  cam.dist[1] = base.dist[1] + intrinsics[2];
  return cam;
}

}  // namespace obscura::calibration
