// SPDX-License-Identifier: Apache-2.0
/// @file projected_view.cc
/// @brief Camera preparation (validity radius) and conservative cell bounds (see projected_view.h).
#include "volume/projected_view.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace obscura::volume_internal {
namespace {

// Normalized radius^2 beyond which a distorted camera is treated as not seeing a point.
double ValidRadius2(const Camera& camera) {
  if (!camera.HasDistortion()) return std::numeric_limits<double>::infinity();
  // Largest undistorted radius on the image border (~128 samples per side pair), plus 10% in radius.
  double r2_border = 0;
  const int w = camera.image_width, h = camera.image_height;
  auto visit = [&](double u, double v) {
    const Eigen::Vector2d n = camera.UndistortPixel(Eigen::Vector2d(u, v));
    r2_border = std::max(r2_border, n.squaredNorm());
  };
  const int step = std::max(4, (w + h) / 64);
  for (int x = 0; x < w + step; x += step) {
    visit(std::min(x, w) - 0.5, -0.5);
    visit(std::min(x, w) - 0.5, h - 0.5);
  }
  for (int y = 0; y < h + step; y += step) {
    visit(-0.5, std::min(y, h) - 0.5);
    visit(w - 0.5, std::min(y, h) - 0.5);
  }
  double r_valid = 1.1 * std::sqrt(r2_border);
  // Clamp where r * (1 + k1 r^2 + k2 r^4 + k3 r^6) stops increasing (the polynomial folds back).
  const double k1 = camera.dist[0], k2 = camera.dist[1], k3 = camera.dist[4];
  const int kSteps = 2000;
  for (int s = 1; s <= kSteps; ++s) {
    const double r = r_valid * s / kSteps, r2 = r * r;
    const double slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + r2 * 7.0 * k3));
    if (slope <= 0.05) {
      r_valid = 0.99 * r;
      break;
    }
  }
  return r_valid * r_valid;
}

// Bound of the second derivatives of the distortion map inside the valid disc, with a factor 2 of
// safety: x r^2 k1 has second derivatives <= 6 |k1| r, x r^4 k2 <= 20 |k2| r^3, x r^6 k3 <= 42 |k3| r^5,
// and the tangential terms <= 6 (|p1| + |p2|).
double DistortionCurvature(const Camera& camera, double r2_valid) {
  if (!camera.HasDistortion()) return 0.0;
  const double r = std::sqrt(r2_valid);
  const double k1 = std::abs(camera.dist[0]), k2 = std::abs(camera.dist[1]), k3 = std::abs(camera.dist[4]);
  const double p = std::abs(camera.dist[2]) + std::abs(camera.dist[3]);
  return 2.0 * (6.0 * k1 * r + 20.0 * k2 * r * r * r + 42.0 * k3 * std::pow(r, 5) + 6.0 * p);
}

}  // namespace

cv::Mat ProjectedView::OccludedEvidence(const cv::Mat& evidence, const cv::Mat& p_front) {
  CV_Assert(evidence.type() == CV_32FC1 && p_front.type() == CV_32FC1 && evidence.size() == p_front.size());
  cv::Mat out(evidence.size(), CV_32FC1);
  for (int y = 0; y < evidence.rows; ++y) {
    const float* e = evidence.ptr<float>(y);
    const float* p = p_front.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < evidence.cols; ++x) {
      // Sect. 3.1.6: e' = log(p + (1 - p) e^e), the view is uninformative with probability p.
      const double pf = std::clamp(static_cast<double>(p[x]), 0.0, 1.0);
      o[x] = pf > 0.0 ? static_cast<float>(std::log(pf + (1.0 - pf) * std::exp(static_cast<double>(e[x])))) : e[x];
    }
  }
  return out;
}

ProjectedView::ProjectedView(const Camera& camera, const cv::Mat& evidence, double voxel_size_m,
                             const ViewOcclusion* occlusion)
    : a0_(camera.cam_from_world_R.col(0) * voxel_size_m),
      a1_(camera.cam_from_world_R.col(1) * voxel_size_m),
      a2_(camera.cam_from_world_R.col(2) * voxel_size_m),
      t_(camera.cam_from_world_t),
      fx_(camera.K(0, 0)),
      skew_(camera.K(0, 1)),
      cx_(camera.K(0, 2)),
      fy_(camera.K(1, 1)),
      cy_(camera.K(1, 2)),
      k1_(camera.dist[0]),
      k2_(camera.dist[1]),
      p1_(camera.dist[2]),
      p2_(camera.dist[3]),
      k3_(camera.dist[4]),
      distorted_(camera.HasDistortion()),
      r2_valid_(ValidRadius2(camera)),
      distortion_curvature_(DistortionCurvature(camera, r2_valid_)),
      width_(camera.image_width),
      height_(camera.image_height),
      evidence_(evidence.ptr<float>(0)),
      stride_(evidence.step1()),
      pyramid_(evidence) {
  kernel_camera_ = PixelKernelCamera{fx_,        skew_,      cx_,    fy_,     cy_,
                                     k1_,        k2_,        p1_,    p2_,     k3_,
                                     distorted_, r2_valid_,  Camera::kMinDepthM, width_, height_,
                                     static_cast<int>(stride_)};
  if (occlusion == nullptr || occlusion->Empty()) return;
  CV_Assert(occlusion->front_depth_m.type() == CV_32FC1 && occlusion->p_front.type() == CV_32FC1 &&
            occlusion->front_depth_m.size() == evidence.size() && occlusion->p_front.size() == evidence.size());
  // Same row stride as the evidence map, so that one pixel index serves all three maps.
  const cv::Range cols(0, evidence.cols);
  front_depth_mat_.create(evidence.rows, static_cast<int>(stride_), CV_32FC1);
  occluded_evidence_mat_.create(evidence.rows, static_cast<int>(stride_), CV_32FC1);
  cv::Mat front = front_depth_mat_.colRange(cols), occluded = occluded_evidence_mat_.colRange(cols);
  occlusion->front_depth_m.copyTo(front);
  OccludedEvidence(evidence, occlusion->p_front).copyTo(occluded);
  front_depth_ = front_depth_mat_.ptr<float>(0);
  occluded_evidence_ = occluded_evidence_mat_.ptr<float>(0);
  front_pyramid_ = std::make_unique<MinMaxPyramid>(front);
  occluded_pyramid_ = std::make_unique<MinMaxPyramid>(occluded);
}

bool ProjectedView::PixelOfNormalized(double nx, double ny, double* u, double* v) const {
  double dx = nx, dy = ny;
  if (distorted_) {
    const double r2 = nx * nx + ny * ny;
    if (r2 > r2_valid_) return false;
    const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    dx = nx * radial + 2.0 * p1_ * nx * ny + p2_ * (r2 + 2.0 * nx * nx);
    dy = ny * radial + p1_ * (r2 + 2.0 * ny * ny) + 2.0 * p2_ * nx * ny;
  }
  *u = fx_ * dx + skew_ * dy + cx_;
  *v = fy_ * dy + cy_;
  return true;
}

void ProjectedView::CellBounds(const Eigen::Vector3i& lo_ijk, const Eigen::Vector3i& hi_ijk,
                               double* lo, double* hi) const {
  const double global_lo = std::min(0.0f, pyramid_.global_min());
  const double global_hi = std::max(0.0f, pyramid_.global_max());
  // Corners of the box of the voxel centres: the hull evaluates each voxel at its centre, so the
  // convex hull of the centres (the index box [lo_ijk, hi_ijk]) is what must project into the
  // footprint, not the voxels' extents (+- 0.5): a 4^3 cell's footprint is 3/4 as wide per axis.
  const Eigen::Vector3d c0 = lo_ijk.cast<double>();
  const Eigen::Vector3d c1 = hi_ijk.cast<double>();
  Eigen::Vector3d corner_cam[8];
  int behind = 0;
  for (int c = 0; c < 8; ++c) {
    const double i = (c & 1) ? c1.x() : c0.x(), j = (c & 2) ? c1.y() : c0.y(),
                 k = (c & 4) ? c1.z() : c0.z();
    corner_cam[c] = a0_ * i + a1_ * j + a2_ * k + t_;
    if (!(corner_cam[c].z() > Camera::kMinDepthM)) ++behind;
  }
  if (behind == 8) {  // z is affine: the whole cube is behind the camera, no voxel is seen.
    *lo = *hi = 0.0;
    return;
  }
  if (behind > 0) {  // Straddles the camera plane: the footprint is unbounded.
    *lo = global_lo;
    *hi = global_hi;
    return;
  }
  double umin = std::numeric_limits<double>::infinity(), vmin = umin, umax = -umin, vmax = -umin;
  double nx_min = umin, ny_min = umin, nx_max = -umin, ny_max = -umin;
  int outside_radius = 0;
  if (!distorted_) {
    // Pinhole: one reciprocal per corner (the image of the cube is its corners' convex hull; the
    // rounding difference to Camera::Project's x / z is far below the 1e-6 px padding below).
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d& p = corner_cam[c];
      const double inv_z = 1.0 / p.z();
      const double nx = p.x() * inv_z, ny = p.y() * inv_z;
      const double u = fx_ * nx + skew_ * ny + cx_, v = fy_ * ny + cy_;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  } else {
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d& p = corner_cam[c];
      const double inv_z = 1.0 / p.z();
      const double nx = p.x() * inv_z, ny = p.y() * inv_z;
      nx_min = std::min(nx_min, nx);
      nx_max = std::max(nx_max, nx);
      ny_min = std::min(ny_min, ny);
      ny_max = std::max(ny_max, ny);
      double u, v;
      if (!PixelOfNormalized(nx, ny, &u, &v)) {
        ++outside_radius;
        continue;
      }
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  }
  if (outside_radius > 0) {
    // The normalized projection of the cube lies in the corners' normalized bounding box; if that
    // box misses the valid disc, no voxel of the cell is seen, else the footprint is unbounded.
    const double dx = std::max({0.0, nx_min, -nx_max}), dy = std::max({0.0, ny_min, -ny_max});
    if (dx * dx + dy * dy > r2_valid_) {
      *lo = *hi = 0.0;
    } else {
      *lo = global_lo;
      *hi = global_hi;
    }
    return;
  }
  double pad = 1e-6;
  if (distorted_) {
    // Chord error of the distortion map D over the cube's (convex) normalized image: a point of
    // the hull is a convex combination of corners, and |D(Σ λ q) - Σ λ D(q)| <= M diam^2 with M a
    // bound of D's second derivatives inside the valid disc (see distortion_curvature_).
    const double dx = nx_max - nx_min, dy = ny_max - ny_min;
    pad += distortion_curvature_ * (dx * dx + dy * dy) * std::max(fx_, fy_) + 1e-3;
  }
  umin -= pad;
  vmin -= pad;
  umax += pad;
  vmax += pad;
  // Nearest-pixel rectangle: pixel index floor(u + 0.5).
  const double fx0 = std::floor(umin + 0.5), fx1 = std::floor(umax + 0.5);
  const double fy0 = std::floor(vmin + 0.5), fy1 = std::floor(vmax + 0.5);
  if (fx1 < 0 || fy1 < 0 || fx0 > width_ - 1 || fy0 > height_ - 1) {
    *lo = *hi = 0.0;  // entirely outside the image
    return;
  }
  const bool partial = fx0 < 0 || fy0 < 0 || fx1 > width_ - 1 || fy1 > height_ - 1;
  const int x0 = static_cast<int>(std::max(fx0, 0.0)), y0 = static_cast<int>(std::max(fy0, 0.0));
  const int x1 = static_cast<int>(std::min(fx1, width_ - 1.0));
  const int y1 = static_cast<int>(std::min(fy1, height_ - 1.0));
  float mn, mx;
  pyramid_.Query(x0, y0, x1, y1, &mn, &mx);
  if (front_depth_ != nullptr) {
    // Sect. 3.1.6: which voxels of the cell lie behind the front occluder of their pixel.
    double z_min = corner_cam[0].z(), z_max = z_min;
    for (int c = 1; c < 8; ++c) {
      z_min = std::min(z_min, corner_cam[c].z());
      z_max = std::max(z_max, corner_cam[c].z());
    }
    float f_min, f_max;
    front_pyramid_->Query(x0, y0, x1, y1, &f_min, &f_max);
    if (!(z_max <= f_min)) {  // some voxel may be occluded
      float omn, omx;
      occluded_pyramid_->Query(x0, y0, x1, y1, &omn, &omx);
      if (z_min > f_max) {  // every voxel is occluded
        mn = omn;
        mx = omx;
      } else {
        mn = std::min(mn, omn);
        mx = std::max(mx, omx);
      }
    }
  }
  *lo = partial ? std::min(0.0f, mn) : mn;
  *hi = partial ? std::max(0.0f, mx) : mx;
}

}  // namespace obscura::volume_internal
