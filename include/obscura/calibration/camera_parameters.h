// SPDX-License-Identifier: Apache-2.0
/// @file camera_parameters.h
/// @brief The refined camera as a correction of the input camera, and its projection templated for
///        Ceres jets (docs/calibration.md, "Parameters", eq. C2).
///
/// Pose block (6): omega (axis-angle, rad) and delta_c (metres, world):
///   R = Exp(omega) R_0,  C = C_0 + delta_c,  t = -R C.
/// Intrinsic block (3): delta_f (relative), delta_k1, delta_k2:
///   fx = fx_0 (1 + delta_f), fy = fy_0 (1 + delta_f), k1 = k1_0 + delta_k1, k2 = k2_0 + delta_k2;
/// the principal point, skew, p1, p2 and k3 stay those of the input.
/// The projection is exactly Camera::Project (docs/calibration.md, "Camera model").
#pragma once

#include <ceres/rotation.h>

#include <array>

#include "obscura/core/camera.h"

namespace obscura::calibration {

constexpr int kPoseSize = 6;
constexpr int kIntrinsicSize = 3;
using PoseBlock = std::array<double, kPoseSize>;
using IntrinsicBlock = std::array<double, kIntrinsicSize>;

/// The camera that the blocks describe (the double form, for searches, metrics and output).
Camera ApplyParameters(const Camera& base, const PoseBlock& pose, const IntrinsicBlock& intrinsics);

/// Projects the world point X with the corrected camera. False when X is not in front of it.
template <typename T>
bool ProjectCorrected(const Camera& base, const T* pose, const T* intrinsics, const T* X, T* uv) {
  const Eigen::Vector3d c0 = base.CenterInWorld();
  // p = R_0 (X - C_0 - delta_c), then x_cam = Exp(omega) p  (eq. C2)
  const T d[3] = {X[0] - T(c0.x()) - pose[3], X[1] - T(c0.y()) - pose[4], X[2] - T(c0.z()) - pose[5]};
  T p[3];
  for (int r = 0; r < 3; ++r)
    p[r] = T(base.cam_from_world_R(r, 0)) * d[0] + T(base.cam_from_world_R(r, 1)) * d[1] +
           T(base.cam_from_world_R(r, 2)) * d[2];
  T x_cam[3];
  ceres::AngleAxisRotatePoint(pose, p, x_cam);
  if (!(x_cam[2] > T(Camera::kMinDepthM))) return false;
  const T x = x_cam[0] / x_cam[2], y = x_cam[1] / x_cam[2];
  const T k1 = T(base.dist[0]) + intrinsics[1], k2 = T(base.dist[1]) + intrinsics[2];
  const double p1 = base.dist[2], p2 = base.dist[3], k3 = base.dist[4];
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (k1 + r2 * (k2 + r2 * T(k3)));
  const T xd = x * radial + T(2.0 * p1) * x * y + T(p2) * (r2 + T(2.0) * x * x);
  const T yd = y * radial + T(p1) * (r2 + T(2.0) * y * y) + T(2.0 * p2) * x * y;
  const T scale = T(1.0) + intrinsics[0];
  uv[0] = T(base.K(0, 0)) * scale * xd + T(base.K(0, 1)) * yd + T(base.K(0, 2));
  uv[1] = T(base.K(1, 1)) * scale * yd + T(base.K(1, 2));
  return true;
}

}  // namespace obscura::calibration
