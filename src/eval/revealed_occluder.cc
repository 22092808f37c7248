// SPDX-License-Identifier: Apache-2.0
/// @file revealed_occluder.cc
/// @brief Revealed-occluder set by per-voxel, per-camera DDA ray marching (see the header).
#include "obscura/eval/revealed_occluder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <string>

#include "obscura/eval/lattice.h"
#include "obscura/eval/object_depth_raster.h"

namespace obscura::eval {

double FirstActiveAlongRay(const Eigen::Vector3d& origin_in_world, const Eigen::Vector3d& direction_in_world,
                           const openvdb::BoolGrid::ConstAccessor& grid, const openvdb::CoordBBox& grid_bbox,
                           double voxel_size_m, double s_min, double s_max, bool skip_first_voxel) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (grid_bbox.empty() || !(s_min < s_max)) return kInf;
  // Index space of the lattice: voxel c covers [c - 1/2, c + 1/2) per axis. Ray o + s d.
  const Eigen::Vector3d o = origin_in_world / voxel_size_m;
  const Eigen::Vector3d d = direction_in_world / voxel_size_m;
  double s_enter = s_min, s_exit = s_max;
  for (int a = 0; a < 3; ++a) {
    const double lo = grid_bbox.min()[a] - 0.5, hi = grid_bbox.max()[a] + 0.5;
    if (d[a] == 0) {
      if (o[a] < lo || o[a] >= hi) return kInf;
      continue;
    }
    double s0 = (lo - o[a]) / d[a], s1 = (hi - o[a]) / d[a];
    if (s0 > s1) std::swap(s0, s1);
    s_enter = std::max(s_enter, s0);
    s_exit = std::min(s_exit, s1);
  }
  if (!(s_enter < s_exit)) return kInf;

  const bool starts_at_s_min = s_enter == s_min;
  const Eigen::Vector3d start = o + d * s_enter;
  int cell[3], step[3];
  double s_next[3], s_delta[3];
  for (int a = 0; a < 3; ++a) {
    cell[a] = static_cast<int>(std::floor(start[a] + 0.5));
    if (d[a] > 0) {
      step[a] = 1;
      s_next[a] = (cell[a] + 0.5 - o[a]) / d[a];
      s_delta[a] = 1.0 / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      s_next[a] = (cell[a] - 0.5 - o[a]) / d[a];
      s_delta[a] = -1.0 / d[a];
    } else {
      step[a] = 0;
      s_next[a] = kInf;
      s_delta[a] = kInf;
    }
  }
  // One DDA step into the next cell; false when that cell starts at or beyond s_exit.
  double s_cell = s_enter;
  auto advance = [&]() {
    const int a = s_next[0] < s_next[1] ? (s_next[0] < s_next[2] ? 0 : 2) : (s_next[1] < s_next[2] ? 1 : 2);
    if (s_next[a] >= s_exit) return false;
    s_cell = s_next[a];
    cell[a] += step[a];
    s_next[a] += s_delta[a];
    return true;
  };
  // The voxel at s_min is skipped on request; a voxel entered later (also through the box face) is not.
  if (!(skip_first_voxel && starts_at_s_min) && grid.isValueOn(openvdb::Coord(cell[0], cell[1], cell[2])))
    return s_enter;
  if (!advance()) return kInf;
  using LeafT = openvdb::BoolTree::LeafNodeType;
  constexpr int kLeafMask = static_cast<int>(LeafT::DIM) - 1;
  while (true) {
    const openvdb::Coord ijk(cell[0], cell[1], cell[2]);
    if (const LeafT* leaf = grid.probeConstLeaf(ijk)) {
      if (leaf->isValueOn(ijk)) return s_cell;
      if (!advance()) return kInf;
      continue;
    }
    if (grid.isValueOn(ijk)) return s_cell;  // an active tile
    // No leaf here: every cell of this leaf's box is inactive, so jump to the first cell past the box.
    // The crossings of axis a out of the box: 8 - (cell & 7) forward, (cell & 7) + 1 backward.
    double s_leave = kInf;
    int n_leave[3] = {0, 0, 0}, a_leave = 0;
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      n_leave[a] = step[a] > 0 ? kLeafMask + 1 - (cell[a] & kLeafMask) : (cell[a] & kLeafMask) + 1;
      const double s_a = s_next[a] + (n_leave[a] - 1) * s_delta[a];
      if (s_a < s_leave) s_leave = s_a, a_leave = a;
    }
    if (s_leave >= s_exit) return kInf;
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      int k = a == a_leave ? n_leave[a]
                           : (s_next[a] <= s_leave ? static_cast<int>(std::floor((s_leave - s_next[a]) / s_delta[a])) + 1 : 0);
      k = std::min(k, n_leave[a]);  // rounding never carries past this axis's own exit
      cell[a] += step[a] * k;
      s_next[a] += k * s_delta[a];
    }
    s_cell = s_leave;
  }
}

bool RayHitsObjectBehind(const Eigen::Vector3d& camera_center_in_world, const Eigen::Vector3d& point_in_world,
                         const openvdb::BoolGrid::ConstAccessor& objects, const openvdb::CoordBBox& objects_bbox,
                         double voxel_size_m, double s_bound) {
  // s = 1 at the point, s > 1 behind it; the point's own voxel is not "behind" it.
  if (!(s_bound > 1.0)) return false;
  return FirstActiveAlongRay(camera_center_in_world, point_in_world - camera_center_in_world, objects, objects_bbox,
                             voxel_size_m, 1.0, s_bound, true) < std::numeric_limits<double>::infinity();
}

bool RaySeesObjectThroughPoint(const Eigen::Vector3d& camera_center_in_world, const Eigen::Vector3d& point_in_world,
                               const openvdb::BoolGrid::ConstAccessor& objects, const openvdb::CoordBBox& objects_bbox,
                               double objects_voxel_size_m, const openvdb::BoolGrid::ConstAccessor& blockers,
                               const openvdb::CoordBBox& blockers_bbox, double blockers_voxel_size_m,
                               double s_bound) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(s_bound > 1.0)) return false;
  const Eigen::Vector3d d = point_in_world - camera_center_in_world;
  // Nothing static between the camera and the point (s in [0, 1))...
  if (FirstActiveAlongRay(camera_center_in_world, d, blockers, blockers_bbox, blockers_voxel_size_m, 0.0, 1.0,
                          false) < kInf)
    return false;
  // ...and an object behind the point before the first static voxel behind it.
  const double s_blocked =
      FirstActiveAlongRay(camera_center_in_world, d, blockers, blockers_bbox, blockers_voxel_size_m, 1.0, kInf, true);
  return FirstActiveAlongRay(camera_center_in_world, d, objects, objects_bbox, objects_voxel_size_m, 1.0,
                             std::min(s_blocked, s_bound), true) < kInf;
}

namespace {

openvdb::BoolGrid::Ptr EmptyMask(double voxel_size_m, const std::string& name) {
  auto mask = openvdb::BoolGrid::create(false);
  mask->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size_m));
  mask->setName(name);
  return mask;
}

/// The voxels of `voxels` (lattice `voxel_size_m`) whose centre projects into some camera's image
/// and passes `ray_test(camera_center, point, s_bound)` for that camera, where s_bound is the
/// camera's ObjectDepthRaster bound for `objects` (no object behind the point beyond it). Parallel
/// over voxels unless `threaded` is false; the result does not depend on it. `make_test` builds one
/// test per task (it owns the task's grid accessors).
template <typename MakeTest>
openvdb::BoolGrid::Ptr RevealedByAnyCamera(const openvdb::BoolGrid& voxels_grid, double voxel_size_m,
                                           const std::string& name, const std::vector<Camera>& cameras,
                                           const openvdb::BoolGrid& objects, double objects_voxel_size_m,
                                           bool threaded, const MakeTest& make_test) {
  openvdb::BoolGrid::Ptr revealed = EmptyMask(voxel_size_m, name);
  std::vector<openvdb::Coord> voxels;
  ForEachActiveVoxel(voxels_grid, voxels_grid.evalActiveVoxelBoundingBox(),
                     [&](const openvdb::Coord& ijk, bool) { voxels.push_back(ijk); });
  if (voxels.empty()) return revealed;
  std::vector<Eigen::Vector3d> centers;
  for (const Camera& camera : cameras) centers.push_back(camera.CenterInWorld());
  const std::vector<ObjectDepthRaster> rasters = BuildObjectDepthRasters(cameras, objects, objects_voxel_size_m);
  std::vector<char> is_revealed(voxels.size(), 0);

  auto body = [&](const tbb::blocked_range<size_t>& range) {
    auto ray_test = make_test();
    for (size_t v = range.begin(); v != range.end(); ++v) {
      const Eigen::Vector3d x(voxels[v].x() * voxel_size_m, voxels[v].y() * voxel_size_m,
                              voxels[v].z() * voxel_size_m);
      for (size_t c = 0; c < cameras.size(); ++c) {
        Eigen::Vector2d pixel;
        const double s_bound = rasters[c].MaxRayParameter(x);
        if (!(s_bound > 1.0)) continue;  // no object behind x on this camera's ray
        if (!cameras[c].Project(x, &pixel) || !cameras[c].InImage(pixel)) continue;
        if (ray_test(centers[c], x, s_bound)) {
          is_revealed[v] = 1;
          break;
        }
      }
    }
  };
  const tbb::blocked_range<size_t> all(0, voxels.size(), 256);
  if (threaded) tbb::parallel_for(all, body);
  else body(all);

  auto acc = revealed->getAccessor();
  for (size_t v = 0; v < voxels.size(); ++v)
    if (is_revealed[v]) acc.setValueOn(voxels[v], true);
  return revealed;
}

}  // namespace

openvdb::BoolGrid::Ptr ComputeRevealedOccluder(const openvdb::BoolGrid& true_occluder_voxels,
                                               double occluder_voxel_size_m,
                                               const openvdb::BoolGrid& objects_union,
                                               const std::vector<Camera>& cameras, bool threaded) {
  if (objects_union.empty()) return EmptyMask(occluder_voxel_size_m, "revealed_occluder");
  const double objects_voxel_size_m = LatticeVoxelSize(objects_union, "objects union");
  const openvdb::CoordBBox objects_bbox = objects_union.evalActiveVoxelBoundingBox();
  return RevealedByAnyCamera(true_occluder_voxels, occluder_voxel_size_m, "revealed_occluder", cameras, objects_union,
                             objects_voxel_size_m, threaded, [&] {
    return [objects = objects_union.getConstAccessor(), &objects_bbox, objects_voxel_size_m](
               const Eigen::Vector3d& center, const Eigen::Vector3d& x, double s_bound) {
      return RayHitsObjectBehind(center, x, objects, objects_bbox, objects_voxel_size_m, s_bound);
    };
  });
}

openvdb::BoolGrid::Ptr ComputeRevealedFree(const openvdb::BoolGrid& free_voxels, double voxel_size_m,
                                           const openvdb::BoolGrid& objects_union,
                                           const openvdb::BoolGrid& true_occluder_voxels,
                                           const std::vector<Camera>& cameras, bool threaded) {
  if (objects_union.empty()) return EmptyMask(voxel_size_m, "revealed_free");
  const double objects_voxel_size_m = LatticeVoxelSize(objects_union, "objects union");
  const openvdb::CoordBBox objects_bbox = objects_union.evalActiveVoxelBoundingBox();
  const double occluder_voxel_size_m = true_occluder_voxels.empty()
                                           ? voxel_size_m
                                           : LatticeVoxelSize(true_occluder_voxels, "true occluder");
  const openvdb::CoordBBox occluder_bbox = true_occluder_voxels.evalActiveVoxelBoundingBox();
  return RevealedByAnyCamera(free_voxels, voxel_size_m, "revealed_free", cameras, objects_union, objects_voxel_size_m,
                             threaded, [&] {
    return [objects = objects_union.getConstAccessor(), occluder = true_occluder_voxels.getConstAccessor(),
            &objects_bbox, &occluder_bbox, objects_voxel_size_m, occluder_voxel_size_m](
               const Eigen::Vector3d& center, const Eigen::Vector3d& x, double s_bound) {
      return RaySeesObjectThroughPoint(center, x, objects, objects_bbox, objects_voxel_size_m, occluder,
                                       occluder_bbox, occluder_voxel_size_m, s_bound);
    };
  });
}

}  // namespace obscura::eval
