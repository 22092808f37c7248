// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/camera.h"

#include <Eigen/LU>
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

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& nd) const {
  if (!HasDistortion()) return nd;
  // Fixed-point iteration as in cv::undistortPoints, followed by Newton polishing with a
  // numerical Jacobian so that Distort(Undistort(p)) == p to ~1e-12 within the image.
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
  for (int it = 0; it < 5; ++it) {
    const Eigen::Vector2d r = Distort(n) - nd;
    if (r.norm() < 1e-14) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (Distort(n + Eigen::Vector2d(h, 0)) - Distort(n - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) = (Distort(n + Eigen::Vector2d(0, h)) - Distort(n - Eigen::Vector2d(0, h))) / (2 * h);
    if (std::abs(J.determinant()) < 1e-12) break;
    n -= J.inverse() * r;
  }
  return n;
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
