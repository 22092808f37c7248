// SPDX-License-Identifier: Apache-2.0
/// @file dominant_voxels.cc
/// @brief Splatting of the coarse label probabilities into per-view max-projection buffers.
#include "obscura/multiobject/dominant_voxels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace obscura::multiobject {

bool DominantBufferOptions::Check(std::string* error) const {
  if (!(p_min >= 0.0 && p_min < 1.0)) {
    if (error) *error = "dominant p_min must be in [0, 1)";
    return false;
  }
  if (!(p_cap > 0.0 && p_cap <= 1.0)) {
    if (error) *error = "dominant p_cap must be in (0, 1]";
    return false;
  }
  return true;
}

namespace {
inline void Offer(DominantVoxel* e, float p, float depth) {
  // Max p; ties to the nearer voxel (the visible one).
  if (p > e->p || (p == e->p && p > 0.f && depth < e->depth_m)) {
    e->p = p;
    e->depth_m = depth;
  }
}

DominantBuffer EmptyBuffer(const Camera& camera, const cv::Rect& roi, int L) {
  DominantBuffer b;
  b.roi = roi;
  b.image_width = camera.image_width;
  b.num_labels = L;
  b.entries.assign(static_cast<size_t>(roi.area()) * (L - 1), DominantVoxel{});
  return b;
}
}  // namespace

std::vector<DominantBuffer> BuildDominantBuffers(const std::vector<Camera>& cameras,
                                                 const ActiveVoxels& active,
                                                 const VoxelProjections& projections,
                                                 const LabelDistributions& coarse,
                                                 const DominantBufferOptions& options) {
  std::vector<DominantBuffer> buffers;
  BuildDominantBuffersInto(cameras, active, projections, coarse, options, &buffers);
  return buffers;
}

void BuildDominantBuffersInto(const std::vector<Camera>& cameras, const ActiveVoxels& active,
                              const VoxelProjections& projections, const LabelDistributions& coarse,
                              const DominantBufferOptions& options, std::vector<DominantBuffer>* out) {
  static_assert(std::is_trivially_copyable_v<DominantVoxel>, "zeroed with memset");
  const int n = static_cast<int>(cameras.size());
  const int L = coarse.num_labels;
  const float p_min = static_cast<float>(options.p_min);
  const float p_cap = static_cast<float>(options.p_cap);
  std::vector<DominantBuffer>& buffers = *out;
  buffers.resize(n);
  // The labels each voxel splats (p >= p_min), listed once for all views: most voxels carry one or
  // two labels, so the per-pixel loop touches only those.
  const size_t V = active.size();
  std::vector<uint8_t> count(V, 0);
  std::vector<uint8_t> labels(V * static_cast<size_t>(L - 1));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const float* p = coarse.Row(v);
      uint8_t c = 0;
      for (int k = 1; k < L; ++k)
        if (p[k] >= p_min && p[k] > 0.f) labels[v * (L - 1) + c++] = static_cast<uint8_t>(k);
      count[v] = c;
    }
  });
  tbb::parallel_for(0, n, [&](int i) {
    // The view's storage is reused from the previous build (passes of one frame share the roi):
    // no fresh allocation, one memset (all-zero bits = DominantVoxel{}).
    DominantBuffer& b = buffers[i];
    b.roi = projections.roi[i];
    b.image_width = cameras[i].image_width;
    b.num_labels = L;
    b.entries.resize(static_cast<size_t>(b.roi.area()) * (L - 1));
    if (!b.entries.empty()) std::memset(static_cast<void*>(b.entries.data()), 0, b.entries.size() * sizeof(DominantVoxel));
    const cv::Rect roi = b.roi;
    for (size_t v = 0; v < V; ++v) {
      const int c = count[v];
      if (c == 0) continue;
      const size_t idx = v * n + i;
      const float depth = projections.depth_m[idx];
      if (depth <= 0.f) continue;
      const float* p = coarse.Row(v);
      const uint8_t* ks = &labels[v * (L - 1)];
      const Footprint f = VoxelFootprint(cameras[i], projections.uv[idx], depth, active.voxel_size_m);
      for (int y = f.v0; y <= f.v1; ++y) {
        DominantVoxel* row = b.entries.data() +
                             (static_cast<size_t>(y - roi.y) * roi.width + (f.u0 - roi.x)) * (L - 1);
        for (int x = f.u0; x <= f.u1; ++x, row += L - 1)
          for (int j = 0; j < c; ++j) Offer(row + (ks[j] - 1), std::min(p[ks[j]], p_cap), depth);
      }
    }
  });
}

DominantBuffer BuildDominantBufferBruteForce(const Camera& camera, int view,
                                             const ActiveVoxels& active,
                                             const VoxelProjections& projections,
                                             const LabelDistributions& coarse,
                                             const DominantBufferOptions& options) {
  const int n = projections.num_views;
  const int L = coarse.num_labels;
  const float p_min = static_cast<float>(options.p_min);
  const float p_cap = static_cast<float>(options.p_cap);
  DominantBuffer b = EmptyBuffer(camera, projections.roi[view], L);
  const cv::Rect roi = b.roi;
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      DominantVoxel* e =
          b.entries.data() + (static_cast<size_t>(y - roi.y) * roi.width + (x - roi.x)) * (L - 1);
      for (size_t v = 0; v < active.size(); ++v) {
        const size_t idx = v * n + view;
        const float depth = projections.depth_m[idx];
        if (depth <= 0.f) continue;
        if (!VoxelFootprint(camera, projections.uv[idx], depth, active.voxel_size_m).Contains(x, y))
          continue;
        const float* p = coarse.Row(v);
        for (int k = 1; k < L; ++k)
          if (p[k] >= p_min && p[k] > 0.f) Offer(e + (k - 1), std::min(p[k], p_cap), depth);
      }
    }
  return b;
}

}  // namespace obscura::multiobject
