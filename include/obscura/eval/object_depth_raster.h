// SPDX-License-Identifier: Apache-2.0
/// @file object_depth_raster.h
/// @brief A conservative per-camera bound on how far behind a point a ray can meet an object.
///
/// The revealed-set tests of revealed_occluder.h march the ray from a camera through a voxel X
/// beyond X, looking for a true object voxel. On a large scene (courtyard: 10^8 occluder voxels,
/// rays tens of metres long) nearly every march finds nothing. This raster answers, for camera i
/// and point X, an upper bound s_max(X) on the ray parameter s (ray C + s (X - C), s = 1 at X) of
/// any object cube the ray meets; s_max <= 1 means no object lies behind X on that ray, and the
/// march can be skipped; otherwise the march can stop at s_max. The bound never changes a test's
/// answer (it is exact as a filter, tested against the unfiltered marches).
///
/// Why it is conservative: every point of the ray from the camera centre C through X (s > 0) has
/// the normalised camera coordinates u(X) = (x/z, y/z) of X. The ray meets an object cube only if
/// u(X) lies in the cube's projection (the convex hull of its eight corners' normalised
/// coordinates, contained in their bounding rectangle), and there the ray's depth z = s z(X) is at
/// most the cube's largest corner depth. So a raster over normalised coordinates that keeps, per
/// cell, the largest corner depth of every cube (or of a box containing cubes) whose rectangle
/// touches the cell gives
/// s_max = z_max(cell of u(X)) / z(X). Lens distortion does not enter: the marches are straight
/// lines in the world. A camera that has an object cube reaching its z <= 0 half-space keeps no
/// raster (every bound is +infinity).
#pragma once

#include <openvdb/openvdb.h>

#include <Eigen/Core>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura::eval {

class ObjectDepthRaster {
 public:
  /// Rasterises `objects` (lattice `voxel_size_m`, voxel c covers [c - 1/2, c + 1/2) h per axis) for
  /// `camera`, on `max_cells_per_axis`² cells: one box per leaf node (its active voxels' bounding
  /// box) and per active tile, which contains those voxels' cubes, so the bound stays conservative.
  ObjectDepthRaster(const Camera& camera, const openvdb::BoolGrid& objects, double voxel_size_m,
                    int max_cells_per_axis = 1024);

  /// An upper bound on the ray parameter of every object cube met by the ray from the camera centre
  /// through `point_in_world` (s = 1 at the point). Values <= 1 mean none lies behind the point.
  /// +infinity when the raster cannot bound (the point or a cube is not in front of the camera).
  double MaxRayParameter(const Eigen::Vector3d& point_in_world) const;

 private:
  Camera camera_;
  bool bounded_ = false;  ///< false: every answer is +infinity.
  bool empty_ = true;     ///< no object cube at all: every answer is 0.
  double u0_ = 0, v0_ = 0, cell_u_ = 1, cell_v_ = 1;
  int cells_u_ = 0, cells_v_ = 0;
  std::vector<float> max_depth_m_;  ///< per cell, the largest corner depth; 0 = no cube.
};

/// One raster per camera (built in parallel).
std::vector<ObjectDepthRaster> BuildObjectDepthRasters(const std::vector<Camera>& cameras,
                                                       const openvdb::BoolGrid& objects, double voxel_size_m);

}  // namespace obscura::eval
