// SPDX-License-Identifier: Apache-2.0
/// @file view_depth_buffer.h
/// @brief A per-view max-projection buffer with depth: for every pixel, the maximum probability
///        of the voxels in front of, and behind, any query depth.
///
/// Design (method part B / Sect. 6.2): the viewing-line modes X̂ and X̌ of every voxel X are read
/// from this buffer, built once per view and frame, never by marching a ray per voxel. Each
/// occupied cell (a cube of side cell_size_m with probability p) is splatted into the image as the
/// square footprint of its centre's projection, half-width r = f (cell_size_m / 2) / z pixels
/// (at least the pixel holding the centre), with its camera depth z. Per pixel the splats are
/// sorted by depth and reduced to two staircases: the prefix maximum (ascending depth, increasing
/// p) and the suffix maximum (ascending depth, non-increasing p). A query "max p in front of depth
/// d" is the last prefix step with depth < d; "max p behind d" is the first suffix step with
/// depth > d. Storage is CSR (offsets per pixel); buffers are reused across frames, so memory stays
/// flat. A coarse coverage table (tiles of kCoverageTilePx^2 pixels, summed-area) answers "is any
/// pixel of this rectangle covered?" in O(1), so callers can skip whole image regions (and the
/// lattice voxels that project there) exactly. SplatFootprint() is the single definition of a cell's footprint, shared with the
/// brute-force reference of viewing_line_modes.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura {

/// Cells to splat: centres in world metres and probabilities, all of side cell_size_m.
struct ProbabilityCells {
  double cell_size_m = 0.04;
  std::vector<Eigen::Vector3f> centers_in_world;
  std::vector<float> p;
  void Clear() { centers_in_world.clear(); p.clear(); }
  size_t size() const { return p.size(); }
};

/// The pixel rectangle [u0, u1] x [v0, v1] (clipped to the image) and camera depth of a cell.
struct SplatRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
  float depth_m = 0;
};

/// Footprint of a cube of side cell_size_m centred at center_in_world. Returns false if the
/// centre is behind the camera or the footprint misses the image.
bool SplatFootprint(const Camera& camera, const Eigen::Vector3d& center_in_world,
                    double cell_size_m, SplatRect* rect);

/// Pixel index (row-major) of the pixel that holds `point_in_world`, its camera depth; false if
/// the point is behind the camera or outside the image.
bool PixelOfPoint(const Camera& camera, const Eigen::Vector3d& point_in_world, int* pixel_index,
                  float* depth_m);

class ViewDepthBuffer {
 public:
  /// Rebuilds the buffer for `camera` from `cells` (reusing memory).
  void Build(const Camera& camera, const ProbabilityCells& cells);

  int width() const { return width_; }
  int height() const { return height_; }
  /// True when no cell covers the pixel. Reads a 1-bit-per-pixel map (115 KB for 1280x720, cache
  /// resident), not the offsets: the occluder update asks this for every voxel and view.
  bool Empty(int pixel_index) const {
    return ((covered_bits_[static_cast<size_t>(pixel_index) >> 6] >> (pixel_index & 63)) & 1u) == 0;
  }
  /// max p over cells covering the pixel with depth < depth_m (0 if none).
  float MaxInFront(int pixel_index, float depth_m) const {
    const Entry* first = front_.data() + front_offsets_[pixel_index];
    const Entry* last = front_.data() + front_offsets_[pixel_index + 1];
    float best = 0.0f;
    for (const Entry* e = first; e != last && e->depth_m < depth_m; ++e) best = e->p;
    return best;
  }
  /// max p over cells covering the pixel with depth > depth_m (0 if none).
  float MaxBehind(int pixel_index, float depth_m) const {
    const Entry* first = back_.data() + back_offsets_[pixel_index];
    const Entry* last = back_.data() + back_offsets_[pixel_index + 1];
    for (const Entry* e = first; e != last; ++e)
      if (e->depth_m > depth_m) return e->p;
    return 0.0f;
  }
  /// Camera depth of the nearest cell with p > 0 covering the pixel; false if none.
  bool NearestDepth(int pixel_index, float* depth_m) const {
    if (Empty(pixel_index)) return false;
    *depth_m = front_[front_offsets_[pixel_index]].depth_m;
    return true;
  }
  /// Conservative and O(1): false only if no pixel of [u0, u1] x [v0, v1] (clipped to the image)
  /// is covered; true if a coverage tile the rectangle touches holds a covered pixel.
  bool AnyCoveredIn(int u0, int u1, int v0, int v1) const;
  /// Side of the coverage tiles, pixels.
  static constexpr int kCoverageTilePx = 4;
  /// Total splat entries before the staircase reduction (the rasterization work).
  size_t splat_entries() const { return splat_entries_; }
  size_t memory_bytes() const;

 private:
  struct Entry {
    float depth_m;
    float p;
  };
  int width_ = 0, height_ = 0;
  size_t splat_entries_ = 0;
  std::vector<uint32_t> front_offsets_, back_offsets_;
  std::vector<Entry> front_, back_;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint32_t> tile_sat_;  // (tiles_y_ + 1) x (tiles_x_ + 1) summed covered-tile counts
  std::vector<uint64_t> covered_bits_;  // bit pix: front_offsets_[pix] != front_offsets_[pix + 1]
  void BuildCoverageTiles();
  // Scratch, kept between frames.
  std::vector<SplatRect> rects_;
  std::vector<uint32_t> counts_;
  std::vector<Entry> raw_;
};

}  // namespace obscura
