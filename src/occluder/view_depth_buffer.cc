// SPDX-License-Identifier: Apache-2.0
/// @file view_depth_buffer.cc
/// @brief Splatting, CSR assembly and staircase reduction of ViewDepthBuffer.
#include "obscura/occluder/view_depth_buffer.h"

#include <algorithm>
#include <cmath>

namespace obscura {

bool SplatFootprint(const Camera& camera, const Eigen::Vector3d& center_in_world,
                    double cell_size_m, SplatRect* rect) {
  const Eigen::Vector3d p_cam = camera.PointInCamera(center_in_world);
  Eigen::Vector2d uv;
  if (!camera.ProjectFromCamera(p_cam, &uv)) return false;
  const double f = std::max(camera.K(0, 0), camera.K(1, 1));
  const double r = f * 0.5 * cell_size_m / p_cam.z();
  int u0 = static_cast<int>(std::ceil(uv.x() - r)), u1 = static_cast<int>(std::floor(uv.x() + r));
  int v0 = static_cast<int>(std::ceil(uv.y() - r)), v1 = static_cast<int>(std::floor(uv.y() + r));
  // A footprint narrower than a pixel still covers the pixel that holds the centre.
  if (u1 < u0) u0 = u1 = static_cast<int>(std::lround(uv.x()));
  if (v1 < v0) v0 = v1 = static_cast<int>(std::lround(uv.y()));
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, camera.image_width - 1);
  v1 = std::min(v1, camera.image_height - 1);
  if (u1 < u0 || v1 < v0) return false;
  rect->u0 = u0;
  rect->u1 = u1;
  rect->v0 = v0;
  rect->v1 = v1;
  rect->depth_m = static_cast<float>(p_cam.z());
  return true;
}

bool PixelOfPoint(const Camera& camera, const Eigen::Vector3d& point_in_world, int* pixel_index,
                  float* depth_m) {
  const Eigen::Vector3d p_cam = camera.PointInCamera(point_in_world);
  Eigen::Vector2d uv;
  if (!camera.ProjectFromCamera(p_cam, &uv)) return false;
  const long u = std::lround(uv.x()), v = std::lround(uv.y());
  if (u < 0 || v < 0 || u >= camera.image_width || v >= camera.image_height) return false;
  *pixel_index = static_cast<int>(v * camera.image_width + u);
  *depth_m = static_cast<float>(p_cam.z());
  return true;
}

void ViewDepthBuffer::Build(const Camera& camera, const ProbabilityCells& cells) {
  width_ = camera.image_width;
  height_ = camera.image_height;
  const size_t num_pixels = static_cast<size_t>(width_) * height_;
  rects_.resize(cells.size());
  counts_.assign(num_pixels + 1, 0);
  // Pass 1: footprints and per-pixel counts.
  for (size_t c = 0; c < cells.size(); ++c) {
    SplatRect& r = rects_[c];
    if (!SplatFootprint(camera, cells.centers_in_world[c].cast<double>(), cells.cell_size_m, &r)) {
      r.u1 = r.u0 - 1;
      continue;
    }
    for (int v = r.v0; v <= r.v1; ++v)
      for (int u = r.u0; u <= r.u1; ++u) ++counts_[static_cast<size_t>(v) * width_ + u + 1];
  }
  for (size_t i = 0; i < num_pixels; ++i) counts_[i + 1] += counts_[i];
  splat_entries_ = counts_[num_pixels];
  raw_.resize(splat_entries_);
  // Pass 2: fill (counts_[pix] is advanced as the write cursor, then restored below).
  std::vector<uint32_t>& cursor = counts_;
  for (size_t c = 0; c < cells.size(); ++c) {
    const SplatRect& r = rects_[c];
    if (r.u1 < r.u0) continue;
    const Entry e{r.depth_m, cells.p[c]};
    for (int v = r.v0; v <= r.v1; ++v)
      for (int u = r.u0; u <= r.u1; ++u) raw_[cursor[static_cast<size_t>(v) * width_ + u]++] = e;
  }
  // cursor[pix] now holds the end of pixel pix, i.e. the start of pix + 1.
  front_offsets_.assign(num_pixels + 1, 0);
  back_offsets_.assign(num_pixels + 1, 0);
  front_.clear();
  back_.clear();
  uint32_t begin = 0;
  for (size_t pix = 0; pix < num_pixels; ++pix) {
    const uint32_t end = cursor[pix];
    if (end > begin) {
      Entry* first = raw_.data() + begin;
      Entry* last = raw_.data() + end;
      std::sort(first, last, [](const Entry& a, const Entry& b) {
        return a.depth_m < b.depth_m || (a.depth_m == b.depth_m && a.p < b.p);
      });
      // Prefix maximum: ascending depth, strictly increasing p.
      float running = 0.0f;
      for (Entry* e = first; e != last; ++e)
        if (e->p > running) {
          running = e->p;
          front_.push_back(*e);
        }
      // Suffix maximum: scanned from the back, stored ascending.
      const size_t back_begin = back_.size();
      running = 0.0f;
      for (Entry* e = last; e != first;) {
        --e;
        if (e->p > running) {
          running = e->p;
          back_.push_back(*e);
        }
      }
      std::reverse(back_.begin() + back_begin, back_.end());
    }
    front_offsets_[pix + 1] = static_cast<uint32_t>(front_.size());
    back_offsets_[pix + 1] = static_cast<uint32_t>(back_.size());
    begin = end;
  }
  BuildCoverageTiles();
}

void ViewDepthBuffer::BuildCoverageTiles() {
  const int t = kCoverageTilePx;
  tiles_x_ = (width_ + t - 1) / t;
  tiles_y_ = (height_ + t - 1) / t;
  const size_t stride = static_cast<size_t>(tiles_x_) + 1;
  tile_sat_.assign(stride * (static_cast<size_t>(tiles_y_) + 1), 0);
  covered_bits_.assign((static_cast<size_t>(width_) * height_ + 63) / 64, 0);
  // Mark covered pixels, and covered tiles at (ty + 1, tx + 1), then integrate.
  for (int v = 0; v < height_; ++v) {
    const size_t row = static_cast<size_t>(v) * width_;
    uint32_t* sat_row = tile_sat_.data() + (static_cast<size_t>(v / t) + 1) * stride + 1;
    for (int u = 0; u < width_; ++u)
      if (front_offsets_[row + u] != front_offsets_[row + u + 1]) {
        sat_row[u / t] = 1;
        covered_bits_[(row + u) >> 6] |= uint64_t{1} << ((row + u) & 63);
      }
  }
  for (int ty = 1; ty <= tiles_y_; ++ty) {
    uint32_t* r = tile_sat_.data() + static_cast<size_t>(ty) * stride;
    const uint32_t* up = r - stride;
    uint32_t run = 0;
    for (int tx = 1; tx <= tiles_x_; ++tx) {
      run += r[tx];
      r[tx] = up[tx] + run;
    }
  }
}

bool ViewDepthBuffer::AnyCoveredIn(int u0, int u1, int v0, int v1) const {
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, width_ - 1);
  v1 = std::min(v1, height_ - 1);
  if (u1 < u0 || v1 < v0 || tile_sat_.empty()) return false;
  const int t = kCoverageTilePx;
  const size_t stride = static_cast<size_t>(tiles_x_) + 1;
  const size_t tx0 = static_cast<size_t>(u0 / t), tx1 = static_cast<size_t>(u1 / t) + 1;
  const size_t ty0 = static_cast<size_t>(v0 / t), ty1 = static_cast<size_t>(v1 / t) + 1;
  const uint32_t sum = tile_sat_[ty1 * stride + tx1] + tile_sat_[ty0 * stride + tx0] -
                       tile_sat_[ty0 * stride + tx1] - tile_sat_[ty1 * stride + tx0];
  return sum > 0;
}

size_t ViewDepthBuffer::memory_bytes() const {
  return (front_offsets_.capacity() + back_offsets_.capacity() + counts_.capacity()) *
             sizeof(uint32_t) +
         (front_.capacity() + back_.capacity() + raw_.capacity()) * sizeof(Entry) +
         rects_.capacity() * sizeof(SplatRect) + tile_sat_.capacity() * sizeof(uint32_t) +
         covered_bits_.capacity() * sizeof(uint64_t);
}

}  // namespace obscura
