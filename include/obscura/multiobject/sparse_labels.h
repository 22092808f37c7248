// SPDX-License-Identifier: Apache-2.0
/// @file sparse_labels.h
/// @brief The sparse multi-label volume of method part C: the active voxels, their projections
///        into every view, and per-voxel distributions over the labels {∅, 1..m, U}.
///
/// Design: the label posteriors are evaluated only at the "active" voxels, those where the
/// single-label probabilistic hull (part A) is non-negligible, so every per-frame cost is
/// O(n · m · V_active) (Sect. 6.2). Active voxels are a flat list of lattice indices (voxel
/// (i,j,k) centred at (i,j,k) · voxel_size_m, shared/spec/outputs.md); distributions are rows of
/// `num_labels` floats in label-index order: 0 = ∅, 1..m = objects (in the tracker's order),
/// m + 1 = U. The projections of all active voxels are computed once per frame and shared by the
/// coarse inference, the dominant-voxel buffers and the refined inference.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura::multiobject {

/// Label indices: 0 = ∅, 1..m = objects, m + 1 = U.
struct LabelLayout {
  int num_objects = 0;  ///< m
  static constexpr int kEmpty = 0;
  int Count() const { return num_objects + 2; }  ///< |L|
  int Unknown() const { return num_objects + 1; }
};

/// The voxels where labels are evaluated.
struct ActiveVoxels {
  double voxel_size_m = 0.02;
  std::vector<Eigen::Vector3i> ijk;
  /// World position of lattice index (0,0,0): zero for the voxel lattice (shared/spec/outputs.md);
  /// 2x2x2 blocks of it (block_inference.h) are centred half a voxel further. Localization and
  /// discovery read only voxel lattices (origin zero).
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  size_t size() const { return ijk.size(); }
  Eigen::Vector3d Center(size_t v) const { return origin_m + ijk[v].cast<double>() * voxel_size_m; }
};

/// Per-voxel rows of `num_labels` floats (priors or posteriors), row v at p[v * num_labels].
struct LabelDistributions {
  int num_labels = 0;
  std::vector<float> p;
  void Resize(size_t voxels, int labels) {
    num_labels = labels;
    p.assign(voxels * static_cast<size_t>(labels), 0.f);
  }
  size_t voxels() const { return num_labels > 0 ? p.size() / num_labels : 0; }
  float* Row(size_t v) { return p.data() + v * num_labels; }
  const float* Row(size_t v) const { return p.data() + v * num_labels; }
};

/// Projection of every active voxel centre into every view.
struct VoxelProjections {
  int num_views = 0;
  /// Index v * num_views + i: sub-pixel position and camera depth (depth_m < 0: not seen, i.e.
  /// behind the camera or outside the image).
  std::vector<Eigen::Vector2f> uv;
  std::vector<float> depth_m;
  /// Per view: pixel index (row-major) of the nearest pixel, -1 if not seen.
  std::vector<int32_t> pixel;
  /// Per view: the bounding rectangle of all footprints (see Footprint), clipped to the image.
  std::vector<cv::Rect> roi;
  /// Index v * num_views + i: the nearest pixel's index inside roi[i], (y - roi.y) * roi.width +
  /// (x - roi.x), -1 if not seen: the row of the per-view buffers laid out over roi[i] (mixed
  /// pixel terms, dominant voxels) without a division per lookup.
  std::vector<int32_t> roi_index;
  bool Seen(size_t v, int view) const { return depth_m[v * num_views + view] > 0.f; }
};

/// Pixel rectangle [u0, u1] x [v0, v1] (inclusive, clipped to the image) covered by a voxel of
/// side voxel_size_m whose centre projects at `uv` with camera depth `depth_m`: every pixel whose
/// centre lies within the half-widths fx·s/(2z), fy·s/(2z) of `uv`, and always the nearest pixel.
/// This is the single definition of "X lies on the viewing line of pixel q" used by the
/// dominant-voxel buffers and their brute-force reference.
struct Footprint {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
  bool Contains(int u, int v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};
/// Inline: it is evaluated per voxel, view and splat (the buffers' inner loop).
inline Footprint VoxelFootprint(const Camera& camera, const Eigen::Vector2f& uv, float depth_m,
                                double voxel_size_m) {
  Footprint f;
  const double ru = camera.K(0, 0) * voxel_size_m / (2.0 * depth_m);
  const double rv = camera.K(1, 1) * voxel_size_m / (2.0 * depth_m);
  const int nu = static_cast<int>(std::lround(uv.x())), nv = static_cast<int>(std::lround(uv.y()));
  f.u0 = std::min(nu, static_cast<int>(std::ceil(uv.x() - ru)));
  f.u1 = std::max(nu, static_cast<int>(std::floor(uv.x() + ru)));
  f.v0 = std::min(nv, static_cast<int>(std::ceil(uv.y() - rv)));
  f.v1 = std::max(nv, static_cast<int>(std::floor(uv.y() + rv)));
  f.u0 = std::max(f.u0, 0);
  f.v0 = std::max(f.v0, 0);
  f.u1 = std::min(f.u1, camera.image_width - 1);
  f.v1 = std::min(f.v1, camera.image_height - 1);
  return f;
}

/// Projects every active voxel into every camera (TBB over voxels).
VoxelProjections ProjectVoxels(const std::vector<Camera>& cameras, const ActiveVoxels& active);

/// The rows `keep` (ascending voxel indices) of each: the active voxels, their projections (the
/// regions of interest stay those of the full set, so buffers laid out over them remain valid) and
/// per-voxel distributions. Used to drop the voxels the coarse inference has decided (see
/// MultiObjectOptions::decided_empty_p).
ActiveVoxels SelectVoxels(const ActiveVoxels& active, const std::vector<uint32_t>& keep);
VoxelProjections SelectProjections(const VoxelProjections& projections, const std::vector<uint32_t>& keep);
LabelDistributions SelectRows(const LabelDistributions& distributions, const std::vector<uint32_t>& keep);

/// Lays the projections' per-view buffers out over `roi` instead (roi[i] must contain
/// projections->roi[i], i.e. every footprint; checked: false, and nothing changed, if not) and
/// recomputes roi_index. Used so that voxels and their 2x2x2 blocks share one layout of the mixed
/// pixel terms.
bool SetRegionsOfInterest(const std::vector<Camera>& cameras, const std::vector<cv::Rect>& roi,
                          VoxelProjections* projections);

/// Every voxel of the lattice box [index_min, index_max] (tests: a dense active set).
ActiveVoxels ActiveVoxelsInBox(const Eigen::Vector3i& index_min, const Eigen::Vector3i& index_max,
                               double voxel_size_m);

}  // namespace obscura::multiobject
