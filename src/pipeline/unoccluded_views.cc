// SPDX-License-Identifier: Apache-2.0
/// @file unoccluded_views.cc
/// @brief The min-views rule with known occluders (see the header).
#include "unoccluded_views.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace obscura {

long RestrictToUnoccludedViews(const std::vector<Camera>& cameras, const std::vector<ViewOcclusion>& occlusion,
                               int min_views, openvdb::FloatGrid* p_object) {
  if (min_views <= 0 || occlusion.empty()) return 0;
  bool any = false;
  for (const ViewOcclusion& o : occlusion) any = any || !o.Empty();
  if (!any) return 0;  // nothing hidden: the hull's own min_views rule already holds
  p_object->tree().voxelizeActiveTiles();
  const double h = p_object->voxelSize()[0];
  std::vector<openvdb::Coord> voxels;
  voxels.reserve(p_object->activeVoxelCount());
  for (auto it = p_object->cbeginValueOn(); it; ++it) voxels.push_back(it.getCoord());

  std::vector<char> clear(voxels.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, voxels.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const Eigen::Vector3d x(voxels[v].x() * h, voxels[v].y() * h, voxels[v].z() * h);
      int seeing = 0;
      for (size_t i = 0; i < cameras.size() && seeing < min_views; ++i) {
        const Camera& cam = cameras[i];
        const Eigen::Vector3d xc = cam.PointInCamera(x);
        Eigen::Vector2d px;
        if (!cam.ProjectFromCamera(xc, &px) || !cam.InImage(px)) continue;
        const ViewOcclusion& o = occlusion[i];
        if (!o.Empty()) {
          const int u = static_cast<int>(std::lround(px.x())), w = static_cast<int>(std::lround(px.y()));
          if (u >= 0 && w >= 0 && u < o.front_depth_m.cols && w < o.front_depth_m.rows &&
              xc.z() > o.front_depth_m.at<float>(w, u) && o.p_front.at<float>(w, u) >= kHiddenViewMinPFront)
            continue;  // hidden behind a known occluder
        }
        ++seeing;
      }
      clear[v] = seeing < min_views;
    }
  });
  auto acc = p_object->getAccessor();
  long cleared = 0;
  for (size_t v = 0; v < voxels.size(); ++v)
    if (clear[v]) {
      acc.setValueOff(voxels[v], p_object->background());
      ++cleared;
    }
  return cleared;
}

}  // namespace obscura
