// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

#include "obscura/core/error.h"

namespace obscura {

CoverageSummary ComputeCoverage(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                const CoverageOptions& options) {
  const Eigen::Vector3i lo = volume.IndexMin(), dims = volume.Dims();
  Eigen::Vector3i n, stride;
  for (int a = 0; a < 3; ++a) {
    n[a] = std::min(dims[a], options.max_samples_per_axis);
    stride[a] = std::max(1, dims[a] / std::max(1, n[a]));
    n[a] = std::max(1, (dims[a] + stride[a] - 1) / stride[a]);
  }
  const size_t nc = cameras.size();
  // Accumulator: [per-camera counts..., >=2, >=3, all, samples]
  using Acc = std::vector<long>;
  const Acc zero(nc + 4, 0);
  Acc total = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, n.z()), zero,
      [&](const tbb::blocked_range<int>& r, Acc acc) {
        for (int kz = r.begin(); kz < r.end(); ++kz)
          for (int ky = 0; ky < n.y(); ++ky)
            for (int kx = 0; kx < n.x(); ++kx) {
              const Eigen::Vector3i ijk = lo + Eigen::Vector3i(kx, ky, kz).cwiseProduct(stride);
              const Eigen::Vector3d p = volume.VoxelCenter(ijk);
              size_t seen = 0;
              for (size_t c = 0; c < nc; ++c) {
                Eigen::Vector2d px;
                if (cameras[c].Project(p, &px) && cameras[c].InImage(px)) {
                  ++acc[c];
                  ++seen;
                }
              }
              acc[nc] += seen >= 2;
              acc[nc + 1] += seen >= 3;
              acc[nc + 2] += seen == nc;
              ++acc[nc + 3];
            }
        return acc;
      },
      [](Acc a, const Acc& b) {
        for (size_t i = 0; i < a.size(); ++i) a[i] += b[i];
        return a;
      });
  CoverageSummary s;
  s.samples = total[nc + 3];
  const double inv = s.samples > 0 ? 1.0 / s.samples : 0.0;
  for (size_t c = 0; c < nc; ++c) s.fraction_seen_by_camera.push_back(total[c] * inv);
  s.fraction_seen_by_at_least_2 = total[nc] * inv;
  s.fraction_seen_by_at_least_3 = total[nc + 1] * inv;
  s.fraction_seen_by_all = total[nc + 2] * inv;
  return s;
}

void CheckEveryCameraSeesTheVolume(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                   const std::string& where) {
  const CoverageSummary s = ComputeCoverage(cameras, volume);
  for (size_t c = 0; c < cameras.size(); ++c) {
    if (s.fraction_seen_by_camera[c] > 0) continue;
    const Camera& cam = cameras[c];
    bool any_in_front = false;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(corner & 1 ? volume.max_m.x() : volume.min_m.x(),
                              corner & 2 ? volume.max_m.y() : volume.min_m.y(),
                              corner & 4 ? volume.max_m.z() : volume.min_m.z());
      any_in_front = any_in_front || (cam.cam_from_world_R * p + cam.cam_from_world_t).z() > 0;
    }
    throw InputError(where + ": camera '" + cam.name + "' " +
                     (any_in_front ? "sees none of the volume (every sampled voxel projects outside its " +
                                         std::to_string(cam.image_width) + "x" + std::to_string(cam.image_height) +
                                         " image)"
                                   : std::string("faces away from the volume (all of it is behind the camera)")) +
                     ": check its calibration (R, t, K) and the scene's 'volume'");
  }
}

}  // namespace obscura
