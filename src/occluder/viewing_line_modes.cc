// SPDX-License-Identifier: Apache-2.0
/// @file viewing_line_modes.cc
/// @brief Buffered, brute-force and ray-marched viewing-line modes (Sect. 3.1.1).
#include "obscura/occluder/viewing_line_modes.h"

#include <algorithm>

namespace obscura {

std::vector<ViewingLineMode> ComputeViewingLineModes(const std::vector<Camera>& cameras,
                                                     const ProbabilityCells& cells,
                                                     const std::vector<Eigen::Vector3d>& queries,
                                                     double exclusion_m) {
  const size_t n = cameras.size();
  std::vector<ViewingLineMode> modes(queries.size() * n);
  ViewDepthBuffer buffer;
  for (size_t i = 0; i < n; ++i) {
    buffer.Build(cameras[i], cells);
    for (size_t q = 0; q < queries.size(); ++q) {
      int pix;
      float depth;
      if (!PixelOfPoint(cameras[i], queries[q], &pix, &depth)) continue;
      ViewingLineMode& m = modes[q * n + i];
      m.seen = true;
      m.p_front = buffer.MaxInFront(pix, depth - static_cast<float>(exclusion_m));
      m.p_back = buffer.MaxBehind(pix, depth + static_cast<float>(exclusion_m));
    }
  }
  return modes;
}

std::vector<ViewingLineMode> ComputeViewingLineModesBruteForce(
    const std::vector<Camera>& cameras, const ProbabilityCells& cells,
    const std::vector<Eigen::Vector3d>& queries, double exclusion_m) {
  const size_t n = cameras.size();
  std::vector<ViewingLineMode> modes(queries.size() * n);
  for (size_t i = 0; i < n; ++i) {
    const Camera& cam = cameras[i];
    for (size_t q = 0; q < queries.size(); ++q) {
      int pix;
      float depth;
      if (!PixelOfPoint(cam, queries[q], &pix, &depth)) continue;
      const int u = pix % cam.image_width, v = pix / cam.image_width;
      ViewingLineMode& m = modes[q * n + i];
      m.seen = true;
      for (size_t c = 0; c < cells.size(); ++c) {
        SplatRect r;
        if (!SplatFootprint(cam, cells.centers_in_world[c].cast<double>(), cells.cell_size_m, &r))
          continue;
        if (u < r.u0 || u > r.u1 || v < r.v0 || v > r.v1) continue;
        if (r.depth_m < depth - static_cast<float>(exclusion_m)) m.p_front = std::max(m.p_front, cells.p[c]);
        if (r.depth_m > depth + static_cast<float>(exclusion_m)) m.p_back = std::max(m.p_back, cells.p[c]);
      }
    }
  }
  return modes;
}

std::vector<ViewingLineMode> ComputeViewingLineModesRayMarch(
    const std::vector<Camera>& cameras,
    const std::function<float(const Eigen::Vector3d& point_in_world)>& p_at,
    const std::vector<Eigen::Vector3d>& queries, double exclusion_m, double step_m,
    double max_depth_m) {
  const size_t n = cameras.size();
  std::vector<ViewingLineMode> modes(queries.size() * n);
  for (size_t i = 0; i < n; ++i) {
    const Camera& cam = cameras[i];
    for (size_t q = 0; q < queries.size(); ++q) {
      int pix;
      float depth;
      if (!PixelOfPoint(cam, queries[q], &pix, &depth)) continue;
      ViewingLineMode& m = modes[q * n + i];
      m.seen = true;
      const Eigen::Vector2d uv(pix % cam.image_width, pix / cam.image_width);
      const Ray ray = cam.PixelRay(uv);
      // Depth along the optical axis grows by dz_per_m per metre along the ray.
      const double dz_per_m = (cam.cam_from_world_R * ray.direction_in_world).z();
      if (dz_per_m <= 0) continue;
      for (double s = step_m * 0.5; s * dz_per_m < max_depth_m; s += step_m) {
        const double z = s * dz_per_m;
        const Eigen::Vector3d point = ray.origin_in_world + s * ray.direction_in_world;
        const float p = p_at(point);
        if (p <= 0.0f) continue;
        if (z < depth - exclusion_m) m.p_front = std::max(m.p_front, p);
        if (z > depth + exclusion_m) m.p_back = std::max(m.p_back, p);
      }
    }
  }
  return modes;
}

}  // namespace obscura
