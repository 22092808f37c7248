// SPDX-License-Identifier: Apache-2.0
/// @file sparse_labels.cc
/// @brief Projection of the active voxels into the views and the voxel footprint.
#include "obscura/multiobject/sparse_labels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace obscura::multiobject {

VoxelProjections ProjectVoxels(const std::vector<Camera>& cameras, const ActiveVoxels& active) {
  VoxelProjections out;
  const int n = static_cast<int>(cameras.size());
  out.num_views = n;
  const size_t count = active.size() * n;
  out.uv.assign(count, Eigen::Vector2f::Zero());
  out.depth_m.assign(count, -1.f);
  out.pixel.assign(count, -1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, active.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      Eigen::Vector2d px;
                      for (size_t v = r.begin(); v != r.end(); ++v) {
                        const Eigen::Vector3d x = active.Center(v);
                        for (int i = 0; i < n; ++i) {
                          const Camera& cam = cameras[i];
                          const Eigen::Vector3d xc = cam.PointInCamera(x);
                          if (!cam.ProjectFromCamera(xc, &px) || !cam.InImage(px)) continue;
                          const size_t idx = v * n + i;
                          out.uv[idx] = px.cast<float>();
                          out.depth_m[idx] = static_cast<float>(xc.z());
                          const int u = std::clamp(static_cast<int>(std::lround(px.x())), 0,
                                                   cam.image_width - 1);
                          const int w = std::clamp(static_cast<int>(std::lround(px.y())), 0,
                                                   cam.image_height - 1);
                          out.pixel[idx] = w * cam.image_width + u;
                        }
                      }
                    });
  // Regions of interest: bounding boxes of all footprints (views in parallel).
  out.roi.assign(n, cv::Rect());
  tbb::parallel_for(0, n, [&](int i) {
    int u0 = cameras[i].image_width, v0 = cameras[i].image_height, u1 = -1, v1 = -1;
    for (size_t v = 0; v < active.size(); ++v) {
      const size_t idx = v * n + i;
      if (out.depth_m[idx] <= 0.f) continue;
      const Footprint f = VoxelFootprint(cameras[i], out.uv[idx], out.depth_m[idx], active.voxel_size_m);
      u0 = std::min(u0, f.u0);
      v0 = std::min(v0, f.v0);
      u1 = std::max(u1, f.u1);
      v1 = std::max(v1, f.v1);
    }
    if (u1 >= u0 && v1 >= v0) out.roi[i] = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  });
  out.roi_index.assign(count, -1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, active.size(), 8192),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t v = r.begin(); v != r.end(); ++v)
                        for (int i = 0; i < n; ++i) {
                          const size_t idx = v * n + i;
                          const int px = out.pixel[idx];
                          if (px < 0) continue;
                          const int w = cameras[i].image_width;
                          const cv::Rect& roi = out.roi[i];
                          out.roi_index[idx] = (px / w - roi.y) * roi.width + (px % w - roi.x);
                        }
                    });
  return out;
}

ActiveVoxels SelectVoxels(const ActiveVoxels& active, const std::vector<uint32_t>& keep) {
  ActiveVoxels out;
  out.voxel_size_m = active.voxel_size_m;
  out.origin_m = active.origin_m;
  out.ijk.reserve(keep.size());
  for (uint32_t v : keep) out.ijk.push_back(active.ijk[v]);
  return out;
}

VoxelProjections SelectProjections(const VoxelProjections& projections, const std::vector<uint32_t>& keep) {
  VoxelProjections out;
  const size_t n = static_cast<size_t>(projections.num_views);
  out.num_views = projections.num_views;
  out.roi = projections.roi;
  out.uv.resize(keep.size() * n);
  out.depth_m.resize(keep.size() * n);
  out.pixel.resize(keep.size() * n);
  if (!projections.roi_index.empty()) out.roi_index.resize(keep.size() * n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, keep.size(), 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t j = r.begin(); j != r.end(); ++j) {
      const size_t from = static_cast<size_t>(keep[j]) * n, to = j * n;
      std::copy_n(projections.uv.begin() + from, n, out.uv.begin() + to);
      std::copy_n(projections.depth_m.begin() + from, n, out.depth_m.begin() + to);
      std::copy_n(projections.pixel.begin() + from, n, out.pixel.begin() + to);
      if (!out.roi_index.empty()) std::copy_n(projections.roi_index.begin() + from, n, out.roi_index.begin() + to);
    }
  });
  return out;
}

LabelDistributions SelectRows(const LabelDistributions& distributions, const std::vector<uint32_t>& keep) {
  LabelDistributions out;
  const size_t L = static_cast<size_t>(distributions.num_labels);
  out.num_labels = distributions.num_labels;
  out.p.resize(keep.size() * L);
  for (size_t j = 0; j < keep.size(); ++j)
    std::copy_n(distributions.p.begin() + keep[j] * L, L, out.p.begin() + j * L);
  return out;
}

bool SetRegionsOfInterest(const std::vector<Camera>& cameras, const std::vector<cv::Rect>& roi,
                          VoxelProjections* p) {
  const int n = p->num_views;
  if (static_cast<int>(roi.size()) != n || static_cast<int>(cameras.size()) != n) return false;
  for (int i = 0; i < n; ++i)
    if (p->roi[i].area() > 0 && (p->roi[i] & roi[i]) != p->roi[i]) return false;
  p->roi = roi;
  p->roi_index.assign(p->pixel.size(), -1);
  const size_t V = p->pixel.size() / std::max(n, 1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v)
      for (int i = 0; i < n; ++i) {
        const size_t idx = v * n + i;
        const int px = p->pixel[idx];
        if (px < 0) continue;
        const int w = cameras[i].image_width;
        p->roi_index[idx] = (px / w - roi[i].y) * roi[i].width + (px % w - roi[i].x);
      }
  });
  return true;
}

ActiveVoxels ActiveVoxelsInBox(const Eigen::Vector3i& index_min, const Eigen::Vector3i& index_max,
                               double voxel_size_m) {
  ActiveVoxels a;
  a.voxel_size_m = voxel_size_m;
  for (int k = index_min.z(); k <= index_max.z(); ++k)
    for (int j = index_min.y(); j <= index_max.y(); ++j)
      for (int i = index_min.x(); i <= index_max.x(); ++i) a.ijk.emplace_back(i, j, k);
  return a;
}

}  // namespace obscura::multiobject
