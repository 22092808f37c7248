// SPDX-License-Identifier: Apache-2.0
/// @file projected_view.h
/// @brief One view prepared for the hull: camera in index coordinates, evidence map and its min/max
///        pyramid; per-voxel nearest-pixel look-up and conservative per-cell evidence bounds.
///
/// Index coordinates: voxel (i,j,k) has its centre at world (i,j,k) * voxel_size_m, so
/// x_cam = R * voxel_size_m * ijk + t = A * ijk + t. The per-voxel projection reproduces
/// Camera::Project (same distortion and K formulas, double precision) with one documented
/// restriction: with lens distortion, points whose undistorted normalized radius exceeds
/// `r2_valid` (the image border's radius plus 10%, clamped where the radial polynomial stops being
/// monotone) count as outside the view, so that distortion polynomials cannot fold far-away points
/// back into the image.
///
/// Cell bounds: the 8 corners of the box of the cell's voxel centres (index box [lo, hi], not the
/// voxels' extents +- 0.5: every voxel is evaluated at its centre) are projected; with a pinhole the
/// projection of that box is the convex hull of its corners, so the nearest pixel of every contained
/// voxel centre lies in the nearest-pixel rectangle of the corners' bounding box (exact, padded by
/// 1e-6 px for rounding).
/// With distortion the image of a cube is only approximately its corners' bounding box: the box is
/// padded by the chord error of the distortion map, M * diam^2 * f + 0.001 px, diam the cube's
/// normalized image diameter and M a bound (x2 safety) of the distortion's second derivatives
/// inside the valid disc; this is a Taylor bound, not an exact one. A cell partly outside the image, or partly outside r2_valid,
/// includes 0 in its bounds; a cell straddling the camera plane gets the view's global bounds.
///
/// Occlusion (Sect. 3.1.6, obscura/volume/view_occlusion.h): with a non-empty ViewOcclusion, a
/// voxel whose camera depth z exceeds front_depth_m at its pixel gets the occluded term
/// e' = log(p + (1 - p) e^e) (precomputed per pixel) instead of e. Cell bounds: z is affine, so the
/// cell's depth range [z_min, z_max] is that of its corners; with [f_min, f_max] the range of
/// front_depth_m over the footprint (a second min/max pyramid), z_max <= f_min means no voxel is
/// occluded (bounds of e), z_min > f_max means all are (bounds of e'), otherwise the union. e' lies
/// between e and 0 pixel by pixel, so the view's global bounds (which include 0) still cover it.
#pragma once

#include <Eigen/Core>

#include <memory>

#include "obscura/core/camera.h"
#include "obscura/volume/view_occlusion.h"
#include "volume/min_max_pyramid.h"
#include "volume/voxel_pixel_kernel.h"

namespace obscura::volume_internal {

class ProjectedView {
 public:
  /// `occlusion` may be null or Empty() (no occluder known in this view); otherwise its maps must
  /// have the evidence map's size and type CV_32FC1 (the caller validates).
  ProjectedView(const Camera& camera, const cv::Mat& evidence, double voxel_size_m,
                const ViewOcclusion* occlusion = nullptr);

  /// The occluded evidence map e' = log(p + (1 - p) exp(e)) of `evidence` under `p_front`
  /// (Sect. 3.1.6; e where p = 0). CV_32FC1.
  static cv::Mat OccludedEvidence(const cv::Mat& evidence, const cv::Mat& p_front);

  /// Evidence at the pixel nearest to the projection of the camera-frame point (x, y, z), or 0 if
  /// it is behind the camera or outside the image.
  inline float EvidenceAt(double x, double y, double z) const;

  /// Bounds of the evidence (0 included for voxels outside the view) over the voxels whose centres
  /// lie in the index-space box [lo_ijk, hi_ijk] (inclusive voxel indices).
  void CellBounds(const Eigen::Vector3i& lo_ijk, const Eigen::Vector3i& hi_ijk, double* lo,
                  double* hi) const;

  /// Camera-frame point of index-space position ijk: A * ijk + t. Row base + k step form, so that
  /// every caller computes bit-identical values for the same voxel.
  Eigen::Vector3d RowBase(int i, int j) const { return a0_ * i + a1_ * j + t_; }
  const Eigen::Vector3d& a0() const { return a0_; }
  const Eigen::Vector3d& a1() const { return a1_; }
  const Eigen::Vector3d& a2() const { return a2_; }
  const Eigen::Vector3d& t() const { return t_; }

  const MinMaxPyramid& pyramid() const { return pyramid_; }
  bool occluded() const { return front_depth_ != nullptr; }

  /// The camera for NearestPixelRow (same numbers as EvidenceAt) and the evidence map it indexes.
  const PixelKernelCamera& kernel_camera() const { return kernel_camera_; }
  const float* evidence() const { return evidence_; }

 private:
  /// Pixel (u, v) of the normalized point (nx, ny) = (x / z, y / z); false outside r2_valid.
  bool PixelOfNormalized(double nx, double ny, double* u, double* v) const;

  Eigen::Vector3d a0_, a1_, a2_, t_;  // columns of A = R * voxel_size_m, and t
  double fx_, skew_, cx_, fy_, cy_;
  double k1_, k2_, p1_, p2_, k3_;
  bool distorted_;
  double r2_valid_;
  double distortion_curvature_;  // M of the footprint padding
  int width_, height_;
  const float* evidence_;
  size_t stride_;  // floats per row
  MinMaxPyramid pyramid_;
  // Occlusion (null / empty when none): front depth per pixel, e' per pixel, and their pyramids.
  const float* front_depth_ = nullptr;
  const float* occluded_evidence_ = nullptr;
  cv::Mat front_depth_mat_, occluded_evidence_mat_;
  std::unique_ptr<MinMaxPyramid> front_pyramid_, occluded_pyramid_;
  PixelKernelCamera kernel_camera_;
};

inline float ProjectedView::EvidenceAt(double x, double y, double z) const {
  if (!(z > Camera::kMinDepthM)) return 0.0f;
  const double inv_z = 1.0 / z;
  const double nx = x * inv_z, ny = y * inv_z;
  double dx = nx, dy = ny;
  if (distorted_) {
    // Camera::Distort, term by term.
    const double r2 = nx * nx + ny * ny;
    if (r2 > r2_valid_) return 0.0f;
    const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    dx = nx * radial + 2.0 * p1_ * nx * ny + p2_ * (r2 + 2.0 * nx * nx);
    dy = ny * radial + p1_ * (r2 + 2.0 * ny * ny) + 2.0 * p2_ * nx * ny;
  }
  const double u = fx_ * dx + skew_ * dy + cx_;
  const double v = fy_ * dy + cy_;
  // Nearest pixel; inside iff the pixel centre is in [-0.5, w - 0.5) x [-0.5, h - 0.5).
  if (!(u >= -0.5 && v >= -0.5 && u < width_ - 0.5 && v < height_ - 0.5)) return 0.0f;
  const int ix = static_cast<int>(u + 0.5), iy = static_cast<int>(v + 0.5);
  const size_t idx = static_cast<size_t>(iy) * stride_ + ix;
  // Sect. 3.1.6: behind the view's front occluder the silhouette term is the occluded mixture.
  if (front_depth_ != nullptr && z > front_depth_[idx]) return occluded_evidence_[idx];
  return evidence_[idx];
}

}  // namespace obscura::volume_internal
