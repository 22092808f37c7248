// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_field.h
/// @brief Signed distance to one view's silhouette boundary, in pixels, sampled with a C1 bicubic
///        interpolation that also takes Ceres jets (docs/calibration.md, "Refinement", eq. C1).
///
/// d(u) < 0 inside the silhouette, > 0 outside, 0 on the boundary (half-way between a foreground
/// and a background pixel centre). Only a crop around the silhouettes is stored: outside it the
/// field is the clamp value `far_px` (no gradient). Outside the image the field is unknown and
/// Sample returns false (consumers treat the point as consistent: nothing was observed there).
#pragma once

#include <ceres/cubic_interpolation.h>

#include <memory>
#include <opencv2/core.hpp>

namespace obscura::calibration {

class SilhouetteField {
 public:
  SilhouetteField() = default;
  /// `mask`: 8UC1, non-zero = silhouette. Distances are clamped to [-far_px, far_px].
  /// `level` (optional, CV_32FC1, > 0 inside): a continuous map whose zero crossing is the boundary
  /// (a soft mask minus one half, an evidence map's log-odds): next to the boundary the distance is
  /// taken from it to a fraction of a pixel (eq. C1b), where its sign agrees with the mask.
  SilhouetteField(const cv::Mat& mask, double far_px, const cv::Mat& level = cv::Mat());
  SilhouetteField(const SilhouetteField&) = delete;
  SilhouetteField& operator=(const SilhouetteField&) = delete;
  SilhouetteField(SilhouetteField&&) = default;
  SilhouetteField& operator=(SilhouetteField&&) = default;

  int Width() const { return width_; }
  int Height() const { return height_; }
  double FarPx() const { return far_px_; }
  bool Empty() const { return width_ == 0; }

  /// Signed distance at pixel (u, v) (pixel centres at integers). False outside the image
  /// [-0.5, w - 0.5) x [-0.5, h - 0.5); *d is then left untouched.
  template <typename T>
  bool Sample(const T& u, const T& v, T* d) const {
    const double us = Scalar(u), vs = Scalar(v);
    if (!(us >= -0.5 && vs >= -0.5 && us < width_ - 0.5 && vs < height_ - 0.5)) return false;
    if (us < roi_.x + 1 || vs < roi_.y + 1 || us > roi_.x + roi_.width - 2 || vs > roi_.y + roi_.height - 2) {
      *d = T(far_px_);
      return true;
    }
    interpolator_->Evaluate(v - T(roi_.y), u - T(roi_.x), d);
    return true;
  }
  /// The double form, for searches.
  double SampleOr(double u, double v, double outside) const {
    double d = outside;
    Sample(u, v, &d);
    return d;
  }

 private:
  template <typename T>
  static double Scalar(const T& x) { return x.a; }
  static double Scalar(double x) { return x; }

  int width_ = 0, height_ = 0;
  double far_px_ = 0.0;
  cv::Rect roi_;
  cv::Mat sdf_;  // CV_64FC1 crop (roi_), continuous
  std::unique_ptr<ceres::Grid2D<double, 1>> grid_;
  std::unique_ptr<ceres::BiCubicInterpolator<ceres::Grid2D<double, 1>>> interpolator_;
};

}  // namespace obscura::calibration
