// SPDX-License-Identifier: Apache-2.0
/// @file block_inference.cc
/// @brief 2x2x2 blocks of the active voxels, the settled-block rule, block rows to voxel rows.
#include "obscura/multiobject/block_inference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace obscura::multiobject {

bool BlockRefinementOptions::Check(std::string* error) const {
  if (!(settled_p > 0.0 && settled_p <= 1.0)) {
    if (error) *error = "blocks.settled_p must be in (0, 1]";
    return false;
  }
  if (fine_passes < 1) {
    if (error) *error = "blocks.fine_passes must be >= 1";
    return false;
  }
  return true;
}

namespace {
inline int FloorHalf(int x) { return x >= 0 ? x / 2 : -((-x + 1) / 2); }

/// Index of lattice cells: dense over the bounding box when it is small, else hashed.
class LatticeIndex {
 public:
  explicit LatticeIndex(const std::vector<Eigen::Vector3i>& cells) {
    if (cells.empty()) return;
    lo_ = hi_ = cells.front();
    for (const auto& c : cells) {
      lo_ = lo_.cwiseMin(c);
      hi_ = hi_.cwiseMax(c);
    }
    const Eigen::Vector3i lo = lo_ - Eigen::Vector3i::Ones(), hi = hi_ + Eigen::Vector3i::Ones();
    lo_ = lo;
    size_ = hi - lo + Eigen::Vector3i::Ones();
    const double cellsd = double(size_.x()) * size_.y() * size_.z();
    dense_ = cellsd <= double(1 << 24);  // 64 MB of int32
    if (dense_) dense_index_.assign(static_cast<size_t>(cellsd), -1);
  }
  void Set(const Eigen::Vector3i& c, int32_t value) {
    if (dense_) dense_index_[Offset(c)] = value;
    else hashed_[Key(c)] = value;
  }
  /// -1 if absent.
  int32_t Get(const Eigen::Vector3i& c) const {
    if (dense_) {
      if ((c.array() < lo_.array()).any() || (c.array() >= (lo_ + size_).array()).any()) return -1;
      return dense_index_[Offset(c)];
    }
    const auto it = hashed_.find(Key(c));
    return it == hashed_.end() ? -1 : it->second;
  }

 private:
  size_t Offset(const Eigen::Vector3i& c) const {
    const Eigen::Vector3i d = c - lo_;
    return (static_cast<size_t>(d.z()) * size_.y() + d.y()) * size_.x() + d.x();
  }
  static uint64_t Key(const Eigen::Vector3i& c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.x()) & 0x1FFFFF) << 42) |
           (static_cast<uint64_t>(static_cast<uint32_t>(c.y()) & 0x1FFFFF) << 21) |
           (static_cast<uint64_t>(static_cast<uint32_t>(c.z()) & 0x1FFFFF));
  }
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), hi_ = Eigen::Vector3i::Zero(), size_ = Eigen::Vector3i::Zero();
  bool dense_ = true;
  std::vector<int32_t> dense_index_;
  std::unordered_map<uint64_t, int32_t> hashed_;
};

int Argmax(const float* p, int L) { return static_cast<int>(std::max_element(p, p + L) - p); }
}  // namespace

VoxelBlocks GroupIntoBlocks(const ActiveVoxels& voxels) {
  VoxelBlocks out;
  out.blocks.voxel_size_m = 2.0 * voxels.voxel_size_m;
  out.blocks.origin_m = voxels.origin_m + Eigen::Vector3d::Constant(0.5 * voxels.voxel_size_m);
  std::vector<Eigen::Vector3i> parent(voxels.size());
  for (size_t v = 0; v < voxels.size(); ++v) {
    const Eigen::Vector3i& c = voxels.ijk[v];
    parent[v] = Eigen::Vector3i(FloorHalf(c.x()), FloorHalf(c.y()), FloorHalf(c.z()));
  }
  LatticeIndex index(parent);
  out.block_of.resize(voxels.size());
  for (size_t v = 0; v < voxels.size(); ++v) {
    int32_t b = index.Get(parent[v]);
    if (b < 0) {
      b = static_cast<int32_t>(out.blocks.ijk.size());
      out.blocks.ijk.push_back(parent[v]);
      index.Set(parent[v], b);
    }
    out.block_of[v] = static_cast<uint32_t>(b);
  }
  return out;
}

std::vector<uint8_t> SettledBlocks(const ActiveVoxels& blocks, const LabelDistributions& posteriors,
                                   double settled_p) {
  const int L = posteriors.num_labels;
  const size_t B = blocks.size();
  std::vector<uint8_t> settled(B, 0);
  if (B == 0 || L == 0) return settled;
  std::vector<uint8_t> argmax(B);
  for (size_t b = 0; b < B; ++b) argmax[b] = static_cast<uint8_t>(Argmax(posteriors.Row(b), L));
  LatticeIndex index(blocks.ijk);
  for (size_t b = 0; b < B; ++b) index.Set(blocks.ijk[b], static_cast<int32_t>(b));
  const float p_settled = static_cast<float>(settled_p);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, B, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t b = r.begin(); b != r.end(); ++b) {
      const int a = argmax[b];
      if (posteriors.Row(b)[a] < p_settled) continue;
      bool uniform = true;
      for (int dz = -1; dz <= 1 && uniform; ++dz)
        for (int dy = -1; dy <= 1 && uniform; ++dy)
          for (int dx = -1; dx <= 1 && uniform; ++dx) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const int32_t nb = index.Get(blocks.ijk[b] + Eigen::Vector3i(dx, dy, dz));
            const int label = nb < 0 ? 0 : argmax[nb];  // inactive: ∅
            uniform = label == a;
          }
      settled[b] = uniform;
    }
  });
  return settled;
}

LabelDistributions BlockRowsToVoxels(const LabelDistributions& rows, const std::vector<uint32_t>& block_of,
                                     const std::vector<uint32_t>& voxels) {
  LabelDistributions out;
  const size_t L = static_cast<size_t>(rows.num_labels);
  out.num_labels = rows.num_labels;
  out.p.resize(voxels.size() * L);
  for (size_t j = 0; j < voxels.size(); ++j)
    std::copy_n(rows.p.begin() + block_of[voxels[j]] * L, L, out.p.begin() + j * L);
  return out;
}

std::vector<cv::Rect> VoxelRegionsAroundBlocks(const std::vector<Camera>& cameras,
                                               const VoxelProjections& bp, double voxel_size_m) {
  const int n = bp.num_views;
  std::vector<cv::Rect> roi(n);
  const size_t B = n > 0 ? bp.depth_m.size() / n : 0;
  for (int i = 0; i < n; ++i) {
    if (bp.roi[i].area() == 0) continue;
    float z_min = std::numeric_limits<float>::max();
    for (size_t b = 0; b < B; ++b) {
      const float z = bp.depth_m[b * n + i];
      if (z > 0.f) z_min = std::min(z_min, z);
    }
    const double f = std::max(cameras[i].K(0, 0), cameras[i].K(1, 1));
    const int margin = static_cast<int>(std::ceil(1.5 * f * voxel_size_m / z_min)) + 1;
    cv::Rect r(bp.roi[i].x - margin, bp.roi[i].y - margin, bp.roi[i].width + 2 * margin,
               bp.roi[i].height + 2 * margin);
    roi[i] = r & cv::Rect(0, 0, cameras[i].image_width, cameras[i].image_height);
  }
  return roi;
}

}  // namespace obscura::multiobject
