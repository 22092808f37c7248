// SPDX-License-Identifier: Apache-2.0
/// @file frontier.h
/// @brief Epipolar tangency at frontier points (Sinha & Pollefeys, IJCV 2010; docs/calibration.md,
///        "Refinement", eqs. C3 and C4): the residual that refinement minimises.
///
/// A contour point c of view i is a frontier point for view j when the plane tangent to the
/// silhouette cone of i along c's ray contains camera j's centre (the tangent line at c passes
/// through the epipole e_ij): per blob, the two contour points whose epipolar planes (about the
/// baseline C_i C_j) have the extreme angles, the outer epipolar tangents. Its ray then touches the object at a frontier point, and the epipolar
/// line of c in view j must be tangent to silhouette j: the minimum of d_j along c's ray is zero.
/// The residual is that minimum, two-sided (eq. C4); by the envelope theorem its derivative is that
/// of d_j at the minimising depth, held fixed during a solve.
#pragma once

#include <vector>

#include "obscura/calibration/camera_parameters.h"
#include "obscura/calibration/contour_samples.h"
#include "obscura/calibration/silhouette_field.h"

namespace obscura::calibration {

/// Undistorts normalized distorted coordinates with the corrected intrinsics by fixed-point
/// iteration (as cv::undistortPoints), templated for jets.
template <typename T>
void UndistortCorrected(const Camera& base, const T* intrinsics, const T& xd, const T& yd, T* x, T* y) {
  const T k1 = T(base.dist[0]) + intrinsics[1], k2 = T(base.dist[1]) + intrinsics[2];
  const double p1 = base.dist[2], p2 = base.dist[3], k3 = base.dist[4];
  *x = xd;
  *y = yd;
  for (int it = 0; it < 12; ++it) {
    const T r2 = *x * *x + *y * *y;
    const T radial = T(1.0) + r2 * (k1 + r2 * (k2 + r2 * T(k3)));
    const T dx = T(2.0 * p1) * *x * *y + T(p2) * (r2 + T(2.0) * *x * *x);
    const T dy = T(p1) * (r2 + T(2.0) * *y * *y) + T(2.0 * p2) * *x * *y;
    *x = (xd - dx) / radial;
    *y = (yd - dy) / radial;
  }
}

/// Eq. C3: the point at camera-frame depth z on the ray of pixel c of the corrected camera.
template <typename T>
void PointOnRay(const Camera& base, const T* pose, const T* intrinsics, const Eigen::Vector2d& c, double z, T* X) {
  const T scale = T(1.0) + intrinsics[0];
  const T yd = (T(c.y()) - T(base.K(1, 2))) / (T(base.K(1, 1)) * scale);
  const T xd = (T(c.x()) - T(base.K(0, 2)) - T(base.K(0, 1)) * yd) / (T(base.K(0, 0)) * scale);
  T x, y;
  UndistortCorrected(base, intrinsics, xd, yd, &x, &y);
  // x_cam = Exp(omega) R_0 (X - C), so X = C + R_0^T Exp(-omega) x_cam.
  const T x_cam[3] = {x * T(z), y * T(z), T(z)};
  const T minus_omega[3] = {-pose[0], -pose[1], -pose[2]};
  T p[3];
  ceres::AngleAxisRotatePoint(minus_omega, x_cam, p);
  const Eigen::Vector3d c0 = base.CenterInWorld();
  for (int r = 0; r < 3; ++r)
    X[r] = T(c0[r]) + pose[3 + r] + T(base.cam_from_world_R(0, r)) * p[0] + T(base.cam_from_world_R(1, r)) * p[1] +
           T(base.cam_from_world_R(2, r)) * p[2];
}

/// Eq. C4: r = d_j(pi_j(X_i(c, z))) / sigma (blocks: pose_i, intrinsics_i, pose_j, intrinsics_j).
struct FrontierCost {
  const Camera* base_i = nullptr;
  const Camera* base_j = nullptr;
  const SilhouetteField* field_j = nullptr;
  Eigen::Vector2d pixel;
  double depth = 1.0;  // camera-frame depth of the frontier point along c's ray, held fixed
  double inv_sigma_px = 1.0;

  template <typename T>
  bool operator()(const T* pose_i, const T* intr_i, const T* pose_j, const T* intr_j, T* residual) const {
    T X[3], uv[2];
    PointOnRay(*base_i, pose_i, intr_i, pixel, depth, X);
    residual[0] = T(0.0);
    if (!ProjectCorrected(*base_j, pose_j, intr_j, X, uv)) return true;
    T d;
    if (!field_j->Sample(uv[0], uv[1], &d)) return true;
    residual[0] = d * T(inv_sigma_px);
    return true;
  }
};

struct FrontierTerm {
  int sample = 0;      // index into the samples (the one nearest the frontier)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // the frontier on the contour, between samples
  int other_view = 0;  // j
  double depth = 0.0;  // camera-frame depth in view i of the frontier point
  double value_px = 0.0;  // the residual's value (signed distance in view j) when found
};

struct FrontierOptions {
  double window_m = 0.3;     // the minimum of d_j is searched this far around the rim point
  double max_abs_px = 20.0;  // terms whose |value| exceeds this are left out (not the same object)
  double max_neighbour_px = 2.5;  // consecutive samples farther apart do not bracket a frontier
  bool Check(std::string* error) const;
};

/// The frontier terms with the given cameras: per frame, view i, blob contour and other view j, the
/// two outer epipolar tangent points (to a fraction of a sample), each with its rim point (eq. C5)
/// and the depth minimising d_j within window_m of it.
std::vector<FrontierTerm> FindFrontierTerms(const std::vector<Camera>& cameras, const std::vector<FrameSilhouettes>& frames,
                                            const std::vector<ContourSample>& samples, const VolumeSpec& volume,
                                            const RaySearchOptions& search, const FrontierOptions& options);

}  // namespace obscura::calibration
