// SPDX-License-Identifier: Apache-2.0
/// @file pixel_footprint.cc
/// @brief Per-row pixel spans of the projection of the reconstruction volume (pixel_footprint.h).
#include "obscura/appearance/pixel_footprint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace obscura {

long PixelFootprint::PixelCount(const cv::Size& size) const {
  long n = 0;
  for (int y = 0; y < size.height; ++y) {
    int b = 0, e = 0;
    Span(y, size.width, &b, &e);
    n += e - b;
  }
  return n;
}

void PixelFootprint::FillOutside(cv::Mat* map, float value) const {
  CV_Assert(map != nullptr && map->type() == CV_32FC1 && FitsRows(map->rows));
  if (Whole()) return;
  for (int y = 0; y < map->rows; ++y) {
    int b = 0, e = 0;
    Span(y, map->cols, &b, &e);
    float* row = map->ptr<float>(y);
    std::fill(row, row + b, value);
    std::fill(row + e, row + map->cols, value);
  }
}

PixelFootprint VolumeFootprint(const Camera& camera, const VolumeSpec& volume, double pad_px) {
  PixelFootprint whole;
  const int w = camera.image_width, h = camera.image_height;
  if (camera.HasDistortion() || w <= 0 || h <= 0) return whole;
  // The 8 corners in the camera frame; any at depth <= 0 (or on the camera plane): whole image.
  std::array<Eigen::Vector2d, 8> px;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? volume.max_m.x() : volume.min_m.x(),
                                 (c & 2) ? volume.max_m.y() : volume.min_m.y(),
                                 (c & 4) ? volume.max_m.z() : volume.min_m.z());
    const Eigen::Vector3d p = camera.PointInCamera(corner);
    if (!(p.z() > 1e-6)) return whole;
    if (!camera.ProjectFromCamera(p, &px[c])) return whole;
  }
  PixelFootprint out;
  out.x_begin.assign(h, 0);
  out.x_end.assign(h, 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int y = 0; y < h; ++y) {
    // Row y holds the pixel centres of v in [y - 0.5, y + 0.5): the band, padded.
    const double v0 = y - 0.5 - pad_px, v1 = y + 0.5 + pad_px;
    double u_min = kInf, u_max = -kInf;
    for (int a = 0; a < 8; ++a)
      for (int b = a; b < 8; ++b) {  // b == a: the corner itself
        const Eigen::Vector2d& p = px[a];
        const Eigen::Vector2d& q = px[b];
        // Parameter range of p + t (q - p), t in [0, 1], with v in [v0, v1].
        double t0 = 0, t1 = 1;
        const double dv = q.y() - p.y();
        if (std::abs(dv) < 1e-12) {
          if (p.y() < v0 || p.y() > v1) continue;
        } else {
          double ta = (v0 - p.y()) / dv, tb = (v1 - p.y()) / dv;
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          if (t0 > t1) continue;
        }
        const double ua = p.x() + t0 * (q.x() - p.x()), ub = p.x() + t1 * (q.x() - p.x());
        u_min = std::min({u_min, ua, ub});
        u_max = std::max({u_max, ua, ub});
      }
    if (!(u_min <= u_max)) continue;  // the box does not reach this row
    // Pixel (int)(u + 0.5) for u in [u_min - pad, u_max + pad].
    const double lo = std::floor(u_min - pad_px + 0.5), hi = std::floor(u_max + pad_px + 0.5) + 1;
    out.x_begin[y] = static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(w)));
    out.x_end[y] = static_cast<int>(std::clamp(hi, 0.0, static_cast<double>(w)));
  }
  return out;
}

}  // namespace obscura
