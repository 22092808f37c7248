// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_field.cc
/// @brief Signed distance transform of a mask, cropped to the silhouettes' box plus far_px.
#include "obscura/calibration/silhouette_field.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace obscura::calibration {

namespace {

/// Eq. C1b: signed distance of pixel (x, y) to the zero crossing of `level` towards its 4-neighbours
/// of the other sign, t_x and t_y the crossings' fractions along each axis, d = t_x t_y / |(t_x, t_y)|
/// (the distance to a straight edge through both crossings). False if no neighbour changes sign.
bool SubPixelDistance(const cv::Mat& level, int x, int y, double* d) {
  const float l = level.at<float>(y, x);
  const bool inside = l > 0;
  double t[2] = {0, 0};
  bool crossed[2] = {false, false};
  const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
  for (int k = 0; k < 4; ++k) {
    const int xx = x + dx[k], yy = y + dy[k];
    if (xx < 0 || yy < 0 || xx >= level.cols || yy >= level.rows) continue;
    const float m = level.at<float>(yy, xx);
    if ((m > 0) == inside) continue;
    const double frac = std::clamp(double(l) / (double(l) - double(m)), 0.0, 1.0);
    const int axis = k < 2 ? 0 : 1;
    t[axis] = crossed[axis] ? std::min(t[axis], frac) : frac;
    crossed[axis] = true;
  }
  if (!crossed[0] && !crossed[1]) return false;
  double dist;
  if (crossed[0] && crossed[1]) dist = t[0] * t[1] / std::max(std::hypot(t[0], t[1]), 1e-12);
  else dist = crossed[0] ? t[0] : t[1];
  *d = inside ? -dist : dist;
  return true;
}

}  // namespace

SilhouetteField::SilhouetteField(const cv::Mat& mask, double far_px, const cv::Mat& level)
    : width_(mask.cols), height_(mask.rows), far_px_(far_px) {
  cv::Mat fg = mask > 0;
  const cv::Rect box = cv::boundingRect(fg);
  const int margin = static_cast<int>(far_px) + 3;
  roi_ = box.area() > 0 ? cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
                              cv::Rect(0, 0, width_, height_)
                        : cv::Rect(0, 0, std::min(width_, 4), std::min(height_, 4));
  cv::Mat inside, outside;
  // Distance of each pixel to the nearest pixel of the other label; the boundary lies half-way.
  cv::distanceTransform(fg, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat bg = fg == 0;
  cv::distanceTransform(bg, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  sdf_.create(roi_.height, roi_.width, CV_64FC1);
  for (int r = 0; r < roi_.height; ++r) {
    const int y = r + roi_.y;
    const unsigned char* f = fg.ptr<unsigned char>(y);
    const float* in = inside.ptr<float>(y);
    const float* out = outside.ptr<float>(y);
    double* s = sdf_.ptr<double>(r);
    for (int c = 0; c < roi_.width; ++c) {
      const int x = c + roi_.x;
      // With no foreground at all, `outside` is huge everywhere: the clamp keeps it at far_px.
      double d = f[x] ? -(in[x] - 0.5) : (out[x] - 0.5);
      double sub;
      if (!level.empty() && std::abs(d) < 1.0 && (level.at<float>(y, x) > 0) == (f[x] != 0) &&
          SubPixelDistance(level, x, y, &sub))
        d = sub;
      s[c] = std::clamp(d, -far_px, far_px);
    }
  }
  grid_ = std::make_unique<ceres::Grid2D<double, 1>>(sdf_.ptr<double>(), 0, roi_.height, 0, roi_.width);
  interpolator_ = std::make_unique<ceres::BiCubicInterpolator<ceres::Grid2D<double, 1>>>(*grid_);
}

}  // namespace obscura::calibration
