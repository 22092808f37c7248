// SPDX-License-Identifier: Apache-2.0
/// @file min_max_pyramid.h
/// @brief Per-view min/max mipmap of an evidence map: conservative bounds of the evidence over any
///        pixel rectangle in O(1) (at most 4 x 4 cell look-ups).
///
/// Level 0 is the evidence map itself; level L holds, for each 2^L x 2^L pixel cell, the minimum and
/// maximum of level 0 over that cell (clipped at the image border). A query picks the finest level
/// at which the rectangle spans at most 4 cells per axis and combines those cells, so the bounds
/// are exact at level 0 and otherwise cover at most a 2x-enlarged rectangle: always conservative
/// (lo <= min, hi >= max over the rectangle), occasionally loose. Looseness only costs refinement
/// work in the hull, never correctness.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace obscura::volume_internal {

class MinMaxPyramid {
 public:
  /// `evidence` must be CV_32FC1 and outlive the pyramid (level 0 is not copied).
  explicit MinMaxPyramid(const cv::Mat& evidence);

  /// Bounds of the evidence over the pixel rectangle [x0, x1] x [y0, y1] (inclusive; the caller
  /// clips it to the image and guarantees x0 <= x1, y0 <= y1).
  void Query(int x0, int y0, int x1, int y1, float* lo, float* hi) const;

  float global_min() const { return global_min_; }
  float global_max() const { return global_max_; }
  int width() const { return width_; }
  int height() const { return height_; }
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
