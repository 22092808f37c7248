// SPDX-License-Identifier: Apache-2.0
/// @file camera.h
/// @brief Pinhole camera with OpenCV's 5-parameter distortion (k1 k2 p1 p2 k3).
///
/// Convention (shared/spec/dataset-format.md): x_cam = R * X_world + t ("cam_from_world"), the
/// camera looks along +z, image x right, y down, (u, v) = K * distort(x_cam / z), and pixel (0, 0)
/// is the centre of the top-left pixel. This is exactly cv::projectPoints.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace obscura {

/// A ray in world coordinates: origin (the camera centre) and unit direction.
struct Ray {
  Eigen::Vector3d origin_in_world;
  Eigen::Vector3d direction_in_world;  // unit length
};

struct Camera {
  std::string name;
  int image_width = 0;   // pixels
  int image_height = 0;  // pixels
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  /// OpenCV distortion coefficients k1 k2 p1 p2 k3.
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();
  /// World -> camera rotation (orthonormal, det +1).
  Eigen::Matrix3d cam_from_world_R = Eigen::Matrix3d::Identity();
  /// World -> camera translation, metres.
  Eigen::Vector3d cam_from_world_t = Eigen::Vector3d::Zero();

  /// Smallest camera-frame depth (metres) that is still "in front of" the camera.
  static constexpr double kMinDepthM = 1e-9;

  bool HasDistortion() const { return !dist.isZero(0.0); }

  Eigen::Vector3d PointInCamera(const Eigen::Vector3d& point_in_world) const {
    return cam_from_world_R * point_in_world + cam_from_world_t;
  }
  Eigen::Vector3d CenterInWorld() const { return -cam_from_world_R.transpose() * cam_from_world_t; }

  /// Applies distortion to normalized image coordinates (x/z, y/z).
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
  /// Inverts Distort iteratively (as cv::undistortPoints); returns normalized coordinates. Where
  /// a strong barrel distortion folds back before the point (no preimage on the inner sheet),
  /// returns the closest reachable point, the fold, in the same direction.
  Eigen::Vector2d Undistort(const Eigen::Vector2d& normalized_distorted) const;

  /// Projects a world point. Returns false (and leaves *pixel untouched) if the point is behind
  /// the camera or on its centre plane; such points are never projected.
  bool Project(const Eigen::Vector3d& point_in_world, Eigen::Vector2d* pixel) const;
  /// Projects a camera-frame point (z must be > kMinDepthM, else returns false).
  bool ProjectFromCamera(const Eigen::Vector3d& point_in_camera, Eigen::Vector2d* pixel) const;
  /// Convenience form of Project.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_world) const;

  /// Pixel (u, v) -> undistorted normalized coordinates (x/z, y/z).
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  /// Viewing ray through pixel (u, v), in world coordinates.
  Ray PixelRay(const Eigen::Vector2d& pixel) const;

  /// True if the pixel centre lies inside the image ([-0.5, w-0.5) x [-0.5, h-0.5)).
  bool InImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < image_width - 0.5 &&
           pixel.y() < image_height - 0.5;
  }

  /// 3x4 projection matrix K [R | t] (ignores distortion).
  Eigen::Matrix<double, 3, 4> ProjectionMatrix() const;

  /// Throws InputError (naming `context` and this camera) if K is singular or not upper
  /// triangular with a positive focal length, R is not a rotation, values are not finite, or the
  /// image size is not positive.
  void Validate(const std::string& context) const;
};

}  // namespace obscura
