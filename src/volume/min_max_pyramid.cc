// SPDX-License-Identifier: Apache-2.0
/// @file min_max_pyramid.cc
/// @brief Construction and rectangle queries of the min/max mipmap (see min_max_pyramid.h).
#include "volume/min_max_pyramid.h"

#include <algorithm>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace obscura::volume_internal {
namespace {

#if defined(__SSE2__)
// Lane-wise min and max of the floats [row + begin, row + last + 4) of rows y0..y1 (`stride` floats
// apart), as 4-float loads from `begin` on, the last one at `last` (overlapping: min / max are
// idempotent, so the overlap changes nothing and nothing outside the range is read). last >= begin.
inline void ScanRows(const float* plane, size_t stride, int y0, int y1, int begin, int last, __m128* vmn,
                     __m128* vmx) {
  *vmn = _mm_set1_ps(std::numeric_limits<float>::infinity());
  *vmx = _mm_set1_ps(-std::numeric_limits<float>::infinity());
  for (int y = y0; y <= y1; ++y) {
    const float* row = plane + static_cast<size_t>(y) * stride;
    const float* end = row + last;
    for (const float* p = row + begin; p < end; p += 4) {
      const __m128 a = _mm_loadu_ps(p);
      *vmn = _mm_min_ps(*vmn, a);
      *vmx = _mm_max_ps(*vmx, a);
    }
    const __m128 b = _mm_loadu_ps(end);
    *vmn = _mm_min_ps(*vmn, b);
    *vmx = _mm_max_ps(*vmx, b);
  }
}
#endif

// Min and max over the pixels [x0, x1] x [y0, y1] of level 0 (the evidence map, `stride` floats
// per row). A row of n >= 4 pixels is covered by 4-pixel loads from x0 on, the last one at x1 - 3
// (overlapping; min / max are idempotent, so the overlap changes nothing): exact, no mask, no read
// outside the rectangle.
inline void ScanPixels(const float* plane, size_t stride, int x0, int y0, int x1, int y1, float* lo, float* hi) {
  float mn = std::numeric_limits<float>::infinity(), mx = -mn;
#if defined(__SSE2__)
  if (x1 - x0 >= 3) {
    __m128 vmn, vmx;
    ScanRows(plane, stride, y0, y1, x0, x1 - 3, &vmn, &vmx);
    // Horizontal reduction of the 4 lanes.
    vmn = _mm_min_ps(vmn, _mm_shuffle_ps(vmn, vmn, _MM_SHUFFLE(1, 0, 3, 2)));
    vmn = _mm_min_ps(vmn, _mm_shuffle_ps(vmn, vmn, _MM_SHUFFLE(2, 3, 0, 1)));
    vmx = _mm_max_ps(vmx, _mm_shuffle_ps(vmx, vmx, _MM_SHUFFLE(1, 0, 3, 2)));
    vmx = _mm_max_ps(vmx, _mm_shuffle_ps(vmx, vmx, _MM_SHUFFLE(2, 3, 0, 1)));
    *lo = _mm_cvtss_f32(vmn);
    *hi = _mm_cvtss_f32(vmx);
    return;
  }
#endif
  for (int y = y0; y <= y1; ++y) {
    const float* row = plane + static_cast<size_t>(y) * stride;
    for (int x = x0; x <= x1; ++x) {
      mn = std::min(mn, row[x]);
      mx = std::max(mx, row[x]);
    }
  }
  *lo = mn;
  *hi = mx;
}

// Min and max over the cells [cx0, cx1] x [cy0, cy1] of a level stored as interleaved (min, max)
// pairs, `stride` floats per row (a row of cells is contiguous). Loads of 2 cells
// (4 floats) at even offsets from cell cx0, the last one at cell cx1 - 1 (overlapping: min / max
// are idempotent), so even lanes are minima and odd lanes maxima, and nothing outside the
// rectangle's cells is read.
inline void ScanPairs(const float* min_max, size_t stride, int cx0, int cy0, int cx1, int cy1, float* lo, float* hi) {
  float mn = std::numeric_limits<float>::infinity(), mx = -mn;
#if defined(__SSE2__)
  if (cx1 > cx0) {
    __m128 vmn, vmx;
    ScanRows(min_max, stride, cy0, cy1, 2 * cx0, 2 * cx1 - 2, &vmn, &vmx);
    // Minima in lanes 0 and 2, maxima in lanes 1 and 3.
    *lo = _mm_cvtss_f32(_mm_min_ss(vmn, _mm_shuffle_ps(vmn, vmn, _MM_SHUFFLE(2, 2, 2, 2))));
    *hi = _mm_cvtss_f32(_mm_max_ss(_mm_shuffle_ps(vmx, vmx, _MM_SHUFFLE(1, 1, 1, 1)),
                                   _mm_shuffle_ps(vmx, vmx, _MM_SHUFFLE(3, 3, 3, 3))));
    return;
  }
#endif
  for (int cy = cy0; cy <= cy1; ++cy) {
    const float* row = min_max + static_cast<size_t>(cy) * stride;
    for (int cx = cx0; cx <= cx1; ++cx) {
      mn = std::min(mn, row[2 * cx]);
      mx = std::max(mx, row[2 * cx + 1]);
    }
  }
  *lo = mn;
  *hi = mx;
}

}  // namespace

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
  const int level = QueryLevel(x0, y0, x1, y1);
  if (level == 0) {
    ScanPixels(evidence_.ptr<float>(0), evidence_.step1(), x0, y0, x1, y1, lo, hi);
    return;
  }
  const Level& l = levels_[static_cast<size_t>(level) - 1];
  ScanPairs(l.min_max.data(), 2 * static_cast<size_t>(l.width), x0 >> level, y0 >> level, x1 >> level, y1 >> level,
            lo, hi);
}

size_t MinMaxPyramid::MemoryBytes() const {
  size_t bytes = 0;
  for (const Level& l : levels_) bytes += l.min_max.size() * sizeof(float);
  return bytes;
}

}  // namespace obscura::volume_internal
