// SPDX-License-Identifier: Apache-2.0
/// @file pixel_footprint.h
/// @brief The pixels of a view that the reconstruction volume can project to: one span per image
///        row. The likelihood maps are evaluated there only (the cameras are fixed, so it is
///        computed once per camera); elsewhere every map holds the "background" value of
///        docs/appearance.md ("Footprint of the volume").
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura {

struct PixelFootprint {
  /// Row y holds the pixels x in [x_begin[y], x_end[y]) (none where x_begin >= x_end). Empty
  /// vectors: the whole image.
  std::vector<int> x_begin, x_end;

  bool Whole() const { return x_begin.empty(); }
  /// The span of row y of an image `width` pixels wide, clamped to [0, width].
  void Span(int y, int width, int* begin, int* end) const {
    if (Whole()) {
      *begin = 0;
      *end = width;
      return;
    }
    *begin = std::max(0, std::min(width, x_begin[y]));
    *end = std::max(*begin, std::min(width, x_end[y]));
  }
  bool Contains(int x, int y) const {
    if (Whole()) return true;
    return x >= x_begin[y] && x < x_end[y];
  }
  /// Pixels inside, for an image of `size`.
  long PixelCount(const cv::Size& size) const;
  /// Sets every pixel of the CV_32FC1 `map` outside the footprint to `value`.
  void FillOutside(cv::Mat* map, float value) const;
  /// True if the footprint has one span per row of an image with `rows` rows (or is whole).
  bool FitsRows(int rows) const {
    return Whole() || (static_cast<int>(x_begin.size()) == rows && static_cast<int>(x_end.size()) == rows);
  }
};

/// The pixels nearest to the projection of any point of the box [volume.min_m, volume.max_m]
/// (every voxel centre of any lattice of the volume lies in it), padded by `pad_px` pixels on each
/// side of each row and above and below. Nearest pixel as the hull's: (int)(u + 0.5), (int)(v + 0.5).
///
/// Pinhole cameras with the whole box in front of them (every corner at depth > 0): the image of
/// the box is the convex hull of its 8 projected corners, and its extent over each row's band
/// v in [y - 0.5, y + 0.5) is that of the 28 corner-to-corner segments (which lie inside the hull
/// and contain its boundary): exact up to the pad. Otherwise (lens distortion, a box that reaches
/// the camera plane) the whole image.
PixelFootprint VolumeFootprint(const Camera& camera, const VolumeSpec& volume, double pad_px = 2.0);

}  // namespace obscura
