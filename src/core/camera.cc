// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/camera.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "obscura/core/error.h"

namespace obscura {

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& n) const {
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {xd, yd};
}

namespace {

/// Central-difference Jacobian of Camera::Distort at n.
Eigen::Matrix2d DistortJacobian(const Camera& cam, const Eigen::Vector2d& n) {
  const double h = 1e-7;
  Eigen::Matrix2d J;
  J.col(0) = (cam.Distort(n + Eigen::Vector2d(h, 0)) - cam.Distort(n - Eigen::Vector2d(h, 0))) / (2 * h);
  J.col(1) = (cam.Distort(n + Eigen::Vector2d(0, h)) - cam.Distort(n - Eigen::Vector2d(0, h))) / (2 * h);
  return J;
}

/// Newton steps on Distort(n) = nd that only accept steps which reduce the residual and stay on
/// the orientation-preserving sheet (det J > 0). Returns the best point found.
Eigen::Vector2d PolishUndistort(const Camera& cam, const Eigen::Vector2d& nd, Eigen::Vector2d n, int iterations) {
  double r = (cam.Distort(n) - nd).norm();
  for (int it = 0; it < iterations && r > 1e-15; ++it) {
    const Eigen::Matrix2d J = DistortJacobian(cam, n);
    if (!(J.determinant() > 1e-12)) break;
    const Eigen::Vector2d step = J.inverse() * (cam.Distort(n) - nd);
    bool improved = false;
    for (double damping = 1.0; damping > 1e-4; damping *= 0.5) {
      const Eigen::Vector2d candidate = n - damping * step;
      const double rc = (cam.Distort(candidate) - nd).norm();
      if (candidate.allFinite() && rc < r && DistortJacobian(cam, candidate).determinant() > 0) {
        n = candidate;
        r = rc;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  return n;
}

}  // namespace

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& nd) const {
  if (!HasDistortion()) return nd;
  // Fast path: fixed-point iteration as in cv::undistortPoints, then Newton polishing, so that
  // Distort(Undistort(p)) == p to ~1e-12 within the image.
  Eigen::Vector2d n = nd;
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  for (int it = 0; it < 20; ++it) {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    if (std::abs(radial) < 1e-12) break;
    n = {(nd.x() - dx) / radial, (nd.y() - dy) / radial};
  }
  if (n.allFinite()) n = PolishUndistort(*this, nd, n, 5);
  // Accept only a true inverse on the inner sheet of the distortion (det J > 0): beyond the fold
  // of a strong barrel distortion (e.g. image corners of a calibration extrapolated past its
  // data) the fixed-point iteration diverges or lands on the outer sheet.
  if (n.allFinite() && (Distort(n) - nd).norm() < 1e-12 && DistortJacobian(*this, n).determinant() > 0) return n;

  // Safeguarded path: march outwards from the centre along nd's direction while the distortion
  // still grows, bracket the crossing of |nd| (or stop at the fold, the closest reachable point),
  // bisect, then polish in 2D with residual-decreasing steps.
  const double target = nd.norm();
  if (target == 0.0) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d dir = nd / target;
  auto reach = [&](double s) { return Distort(s * dir).dot(dir); };
  const double h = 1e-3 * std::max(target, 1e-6);
  double lo = 0.0, hi = 0.0, g_prev = 0.0;
  bool crossed = false;
  for (int k = 1; k <= 100000; ++k) {
    const double s = k * h, g = reach(s);
    if (!std::isfinite(g) || g <= g_prev) break;  // the fold: distortion stops growing
    lo = (k - 1) * h;
    hi = s;
    g_prev = g;
    if (g >= target) {
      crossed = true;
      break;
    }
  }
  double s = hi;
  if (crossed) {
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (reach(mid) < target ? lo : hi) = mid;
    }
    s = 0.5 * (lo + hi);
  }
  return PolishUndistort(*this, nd, s * dir, 20);
}

bool Camera::ProjectFromCamera(const Eigen::Vector3d& p, Eigen::Vector2d* pixel) const {
  if (!(p.z() > kMinDepthM)) return false;
  const Eigen::Vector2d n = Distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  *pixel = Eigen::Vector2d(K(0, 0) * n.x() + K(0, 1) * n.y() + K(0, 2), K(1, 1) * n.y() + K(1, 2));
  return true;
}

bool Camera::Project(const Eigen::Vector3d& point_in_world, Eigen::Vector2d* pixel) const {
  return ProjectFromCamera(PointInCamera(point_in_world), pixel);
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& point_in_world) const {
  Eigen::Vector2d px;
  if (!Project(point_in_world, &px)) return std::nullopt;
  return px;
}

Eigen::Vector2d Camera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const double y = (pixel.y() - K(1, 2)) / K(1, 1);
  const double x = (pixel.x() - K(0, 2) - K(0, 1) * y) / K(0, 0);
  return Undistort(Eigen::Vector2d(x, y));
}

Ray Camera::PixelRay(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = UndistortPixel(pixel);
  Ray ray;
  ray.origin_in_world = CenterInWorld();
  ray.direction_in_world = (cam_from_world_R.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  return ray;
}

Eigen::Matrix<double, 3, 4> Camera::ProjectionMatrix() const {
  Eigen::Matrix<double, 3, 4> Rt;
  Rt.leftCols<3>() = cam_from_world_R;
  Rt.col(3) = cam_from_world_t;
  return K * Rt;
}

void Camera::Validate(const std::string& context) const {
  auto fail = [&](const std::string& what) {
    std::ostringstream os;
    os << context << ": camera '" << name << "': " << what;
    throw InputError(os.str());
  };
  if (image_width <= 0 || image_height <= 0)
    fail("image_width and image_height must be positive, got " + std::to_string(image_width) + "x" +
         std::to_string(image_height));
  if (!K.allFinite()) fail("K contains NaN or inf");
  if (!dist.allFinite()) fail("dist contains NaN or inf");
  if (!cam_from_world_R.allFinite()) fail("R contains NaN or inf");
  if (!cam_from_world_t.allFinite()) fail("t contains NaN or inf");
  if (std::abs(K.determinant()) < 1e-12 || K(0, 0) <= 0 || K(1, 1) <= 0)
    fail("K is singular or has a non-positive focal length (expected fx, fy > 0)");
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || std::abs(K(2, 2) - 1.0) > 1e-9)
    fail("K must be upper triangular with K(2,2) = 1");
  const double orth_err = (cam_from_world_R * cam_from_world_R.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (orth_err > 1e-5) fail("R is not orthonormal (|R R^T - I| = " + std::to_string(orth_err) + ", expected < 1e-5)");
  if (cam_from_world_R.determinant() < 0) fail("R has determinant -1 (a reflection, expected a rotation)");
}

}  // namespace obscura
