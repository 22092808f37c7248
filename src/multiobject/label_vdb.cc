// SPDX-License-Identifier: Apache-2.0
/// @file label_vdb.cc
/// @brief The only OpenVDB-heavy unit of the module: active voxels from a hull grid, and the
///        dynamic.vdb grids (p_object_<k>, p_unknown, label) from the sparse posteriors.
#include <openvdb/openvdb.h>

#include <string>

#include "obscura/multiobject/multi_object_tracker.h"
#include "obscura/volume/label_grid.h"

namespace obscura::multiobject {

ActiveVoxels ActiveVoxelsFromGrid(const openvdb::FloatGrid& grid, double p_active,
                                  double voxel_size_m) {
  ActiveVoxels a;
  a.voxel_size_m = voxel_size_m;
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    if (*it < p_active) continue;
    if (it.isVoxelValue()) {
      const openvdb::Coord c = it.getCoord();
      a.ijk.emplace_back(c.x(), c.y(), c.z());
    } else {
      const openvdb::CoordBBox box = it.getBoundingBox();
      for (auto c = box.begin(); c; ++c) a.ijk.emplace_back((*c).x(), (*c).y(), (*c).z());
    }
  }
  return a;
}

DynamicFrameGrids BuildMultiObjectGrids(const MultiObjectFrameResult& result, double p_min_stored,
                                        double label_threshold) {
  const auto xform = openvdb::math::Transform::createLinearTransform(result.active.voxel_size_m);
  const int m = static_cast<int>(result.label_ids.size());
  const int L = result.refined.num_labels;
  auto make = [&](int label_index, const std::string& name) {
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.f);
    g->setTransform(xform->copy());
    g->setName(name);
    g->setGridClass(openvdb::GRID_UNKNOWN);
    auto acc = g->getAccessor();
    for (size_t v = 0; v < result.active.size(); ++v) {
      const float p = result.refined.Row(v)[label_index];
      if (p < p_min_stored) continue;
      const Eigen::Vector3i& c = result.active.ijk[v];
      acc.setValue(openvdb::Coord(c.x(), c.y(), c.z()), p);
    }
    return g;
  };
  DynamicFrameGrids out;
  out.frame = result.frame;
  out.time_s = result.time_s;
  std::vector<openvdb::FloatGrid::ConstPtr> objects;
  for (int k = 1; k <= m; ++k) {
    out.p_object.push_back(make(k, "p_object_" + std::to_string(result.label_ids[k - 1])));
    objects.push_back(out.p_object.back());
  }
  out.p_unknown = make(L - 1, "p_unknown");
  out.label = BuildLabelGrid(objects, out.p_unknown, label_threshold);
  // BuildLabelGrid writes k = position in the list (1..m); map positions to label ids.
  bool identity = true;
  for (int k = 1; k <= m; ++k) identity &= result.label_ids[k - 1] == k;
  if (!identity)
    for (auto it = out.label->beginValueOn(); it; ++it) {
      const int k = static_cast<int>(*it);
      if (k >= 1 && k <= m) it.setValue(static_cast<float>(result.label_ids[k - 1]));
    }
  return out;
}

}  // namespace obscura::multiobject
