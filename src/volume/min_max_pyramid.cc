// SPDX-License-Identifier: Apache-2.0
/// @file min_max_pyramid.cc
/// @brief Construction and rectangle queries of the min/max mipmap (see min_max_pyramid.h).
#include "volume/min_max_pyramid.h"

#include <algorithm>

namespace obscura::volume_internal {

MinMaxPyramid::MinMaxPyramid(const cv::Mat& evidence)
    : evidence_(evidence), width_(evidence.cols), height_(evidence.rows) {
  CV_Assert(evidence.type() == CV_32FC1 && width_ > 0 && height_ > 0);
  // Level 1 from the image, then each level from the one below.
  int w = (width_ + 1) / 2, h = (height_ + 1) / 2;
  {
    Level l1;
    l1.width = w;
    l1.height = h;
    l1.min_max.resize(2 * static_cast<size_t>(w) * h);
    for (int cy = 0; cy < h; ++cy) {
      const float* r0 = evidence_.ptr<float>(2 * cy);
      const float* r1 = evidence_.ptr<float>(std::min(2 * cy + 1, height_ - 1));
      float* out = &l1.min_max[2 * static_cast<size_t>(cy) * w];
      for (int cx = 0; cx < w; ++cx) {
        const int x0 = 2 * cx, x1 = std::min(2 * cx + 1, width_ - 1);
        const float a = r0[x0], b = r0[x1], c = r1[x0], d = r1[x1];
        out[2 * cx] = std::min(std::min(a, b), std::min(c, d));
        out[2 * cx + 1] = std::max(std::max(a, b), std::max(c, d));
      }
    }
    levels_.push_back(std::move(l1));
  }
  while (w > 1 || h > 1) {
    const Level& below = levels_.back();
    Level next;
    next.width = (w + 1) / 2;
    next.height = (h + 1) / 2;
    next.min_max.resize(2 * static_cast<size_t>(next.width) * next.height);
    for (int cy = 0; cy < next.height; ++cy) {
      const int y0 = 2 * cy, y1 = std::min(2 * cy + 1, h - 1);
      for (int cx = 0; cx < next.width; ++cx) {
        const int x0 = 2 * cx, x1 = std::min(2 * cx + 1, w - 1);
        const float* p00 = &below.min_max[2 * (static_cast<size_t>(y0) * w + x0)];
        const float* p01 = &below.min_max[2 * (static_cast<size_t>(y0) * w + x1)];
        const float* p10 = &below.min_max[2 * (static_cast<size_t>(y1) * w + x0)];
        const float* p11 = &below.min_max[2 * (static_cast<size_t>(y1) * w + x1)];
        float* out = &next.min_max[2 * (static_cast<size_t>(cy) * next.width + cx)];
        out[0] = std::min(std::min(p00[0], p01[0]), std::min(p10[0], p11[0]));
        out[1] = std::max(std::max(p00[1], p01[1]), std::max(p10[1], p11[1]));
      }
    }
    w = next.width;
    h = next.height;
    levels_.push_back(std::move(next));
  }
  global_min_ = levels_.back().min_max[0];
  global_max_ = levels_.back().min_max[1];
}

void MinMaxPyramid::Query(int x0, int y0, int x1, int y1, float* lo, float* hi) const {
  int level = 0;
  while (((x1 >> level) - (x0 >> level)) > 3 || ((y1 >> level) - (y0 >> level)) > 3) ++level;
  float mn = 0, mx = 0;
  if (level == 0) {
    mn = mx = evidence_.ptr<float>(y0)[x0];
    for (int y = y0; y <= y1; ++y) {
      const float* row = evidence_.ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        mn = std::min(mn, row[x]);
        mx = std::max(mx, row[x]);
      }
    }
  } else {
    const Level& l = levels_[static_cast<size_t>(level) - 1];
    const int cx0 = x0 >> level, cx1 = x1 >> level, cy0 = y0 >> level, cy1 = y1 >> level;
    mn = l.min_max[2 * (static_cast<size_t>(cy0) * l.width + cx0)];
    mx = l.min_max[2 * (static_cast<size_t>(cy0) * l.width + cx0) + 1];
    for (int cy = cy0; cy <= cy1; ++cy) {
      const float* row = &l.min_max[2 * static_cast<size_t>(cy) * l.width];
      for (int cx = cx0; cx <= cx1; ++cx) {
        mn = std::min(mn, row[2 * cx]);
        mx = std::max(mx, row[2 * cx + 1]);
      }
    }
  }
  *lo = mn;
  *hi = mx;
}

size_t MinMaxPyramid::MemoryBytes() const {
  size_t bytes = 0;
  for (const Level& l : levels_) bytes += l.min_max.size() * sizeof(float);
  return bytes;
}

}  // namespace obscura::volume_internal
