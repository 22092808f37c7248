// SPDX-License-Identifier: Apache-2.0
/// @file min_max_pyramid.h
/// @brief Per-view min/max mipmap of an evidence map: conservative bounds of the evidence over any
///        pixel rectangle in O(1) (a SIMD scan of at most 16 x 16 cells of one level).
///
/// Level 0 is the evidence map itself; level L holds, for each 2^L x 2^L pixel cell, the minimum and
/// maximum of level 0 over that cell (clipped at the image border), interleaved (min, max), so that
/// a row of cells is contiguous. A query picks the finest level at which
/// the rectangle spans at most kCellsPerAxis (16) cells per axis and combines those cells, so the
/// bounds are those of the rectangle grown to that level's cell grid: exact over rectangles up to
/// 16 x 16 pixels, and otherwise over a rectangle at most 2^L - 1 pixels wider on each side (L >= 1
/// only when the rectangle is wider than 16 pixels, so at most 32/15 ~ 2.1x wider per axis).
/// Always conservative (lo <= min, hi >= max over the rectangle); looseness only costs refinement
/// work in the hull, never correctness. Session 9: 16 cells per axis instead of 4 (tighter bounds), the cells of a row combined 4 floats per SSE load
/// with overlapping loads (min / max are idempotent), so the wider scan costs less than 4 x 4 scalar
/// look-ups did.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace obscura::volume_internal {

class MinMaxPyramid {
 public:
  /// Most cells per axis a query combines at its level.
  static constexpr int kCellsPerAxis = 16;

  /// `evidence` must be CV_32FC1 and outlive the pyramid (level 0 is not copied).
  explicit MinMaxPyramid(const cv::Mat& evidence);

  /// Bounds of the evidence over the pixel rectangle [x0, x1] x [y0, y1] (inclusive; the caller
  /// clips it to the image and guarantees x0 <= x1, y0 <= y1). Equal to the exact minimum and
  /// maximum over the rectangle grown to the cell grid of QueryLevel(x0, y0, x1, y1).
  void Query(int x0, int y0, int x1, int y1, float* lo, float* hi) const;

  /// The level a query of that rectangle reads: the finest L at which it spans at most
  /// kCellsPerAxis cells of 2^L pixels per axis.
  static int QueryLevel(int x0, int y0, int x1, int y1) {
    int level = 0;
    while (((x1 >> level) - (x0 >> level)) >= kCellsPerAxis || ((y1 >> level) - (y0 >> level)) >= kCellsPerAxis)
      ++level;
    return level;
  }

  float global_min() const { return global_min_; }
  float global_max() const { return global_max_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// Bytes of levels >= 1 (level 0 is the caller's map).
  size_t MemoryBytes() const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<float> min_max;  // interleaved (min, max) per cell, row-major
  };
  const cv::Mat evidence_;
  int width_ = 0, height_ = 0;
  std::vector<Level> levels_;  // levels_[L - 1] is level L >= 1
  float global_min_ = 0, global_max_ = 0;
};

}  // namespace obscura::volume_internal
