// SPDX-License-Identifier: Apache-2.0
/// @file revealed_occluder.h
/// @brief The part of the true static occluder that the data can reveal.
///
/// The occluder of method part B (Sect. 3.1) is only observable where it hides a dynamic object:
/// a voxel X gains occluder evidence in view i at time t when a dynamic object lies behind X on
/// X's viewing line (X̌ of eqs. 6-11) and the pixel shows no silhouette. Recall is therefore
/// measured against the *revealed* occluder:
///
///   X (a true occluder voxel inside the volume) is revealed iff for some camera i and some frame
///   t, X's centre is in front of camera i and projects inside its image, and the half-line from
///   X's centre away from camera i's centre passes through a true object voxel of frame t (inside
///   the volume) beyond X's own voxel.
///
/// No visibility test is made between X and that object or between the camera and X (voxels
/// inside a thick occluder count when a person walks behind it: the method assigns them evidence
/// too). Because the occluder is static and the ray fixed, "some frame" is the same as "the union
/// of the true objects over all frames", so each (X, camera) ray is marched once through that
/// union: a 3D DDA (Amanatides & Woo 1987) over the union's lattice, clipped to the union's
/// bounding box, jumping over absent leaf nodes, and skipped or shortened where a per-camera depth raster of the union
/// (object_depth_raster.h) proves that no object lies behind the voxel.
#pragma once

#include <openvdb/openvdb.h>

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura::eval {

/// The smallest ray parameter s in [s_min, s_max) at which the ray origin + s * direction (world
/// coordinates) is inside an active voxel of `grid` (lattice of voxel size `voxel_size_m`, active
/// voxels within `grid_bbox`), or +infinity. With `skip_first_voxel` the voxel containing the point
/// at s_min is ignored. A 3D DDA (Amanatides & Woo 1987) clipped to the bounding box.
double FirstActiveAlongRay(const Eigen::Vector3d& origin_in_world, const Eigen::Vector3d& direction_in_world,
                           const openvdb::BoolGrid::ConstAccessor& grid, const openvdb::CoordBBox& grid_bbox,
                           double voxel_size_m, double s_min, double s_max, bool skip_first_voxel);

/// True if the half-line from `camera_center_in_world` through `point_in_world`, beyond the voxel
/// of `objects` that contains the point, passes through an active voxel of `objects` (a mask on
/// the outputs.md lattice of voxel size `voxel_size_m`). `s_bound` (ray parameter, 1 at the point):
/// a known bound beyond which no object lies on the ray (ObjectDepthRaster); the march stops there.
bool RayHitsObjectBehind(const Eigen::Vector3d& camera_center_in_world, const Eigen::Vector3d& point_in_world,
                         const openvdb::BoolGrid::ConstAccessor& objects, const openvdb::CoordBBox& objects_bbox,
                         double voxel_size_m, double s_bound = std::numeric_limits<double>::infinity());

/// True if camera `camera_center_in_world` sees an object *through* `point_in_world`: no voxel of
/// `blockers` (the true static occluder) lies on the segment from the camera to the point, and the
/// half-line beyond the point's voxel reaches a voxel of `objects` before any voxel of `blockers`.
/// The pixel then shows the object, and the point receives free-space evidence (eqs. 6-11).
/// `s_bound` as for RayHitsObjectBehind.
bool RaySeesObjectThroughPoint(const Eigen::Vector3d& camera_center_in_world, const Eigen::Vector3d& point_in_world,
                               const openvdb::BoolGrid::ConstAccessor& objects, const openvdb::CoordBBox& objects_bbox,
                               double objects_voxel_size_m, const openvdb::BoolGrid::ConstAccessor& blockers,
                               const openvdb::CoordBBox& blockers_bbox, double blockers_voxel_size_m,
                               double s_bound = std::numeric_limits<double>::infinity());

/// The revealed subset of `true_occluder_voxels` (a mask on the gt occluder lattice of voxel size
/// `occluder_voxel_size_m`), given the union of the true objects over all frames (`objects_union`,
/// a mask on its own lattice) and the cameras. Parallel over voxels unless `threaded` is false;
/// the result does not depend on it.
openvdb::BoolGrid::Ptr ComputeRevealedOccluder(const openvdb::BoolGrid& true_occluder_voxels,
                                               double occluder_voxel_size_m,
                                               const openvdb::BoolGrid& objects_union,
                                               const std::vector<Camera>& cameras, bool threaded = true);

/// The subset of `free_voxels` (free space, e.g. an arch's passage; lattice `voxel_size_m`) that the
/// data can reveal *as free*: some camera, in whose image the voxel's centre projects, sees a true
/// object through the voxel (RaySeesObjectThroughPoint, with `true_occluder_voxels` as blockers and
/// `objects_union` the true objects of all frames). Unlike the occluder test above, visibility is
/// required: free-space evidence needs the pixel to show the person. The static occluder is the
/// same in every frame, so the union over frames gives the same answer as testing frame by frame.
openvdb::BoolGrid::Ptr ComputeRevealedFree(const openvdb::BoolGrid& free_voxels, double voxel_size_m,
                                           const openvdb::BoolGrid& objects_union,
                                           const openvdb::BoolGrid& true_occluder_voxels,
                                           const std::vector<Camera>& cameras, bool threaded = true);

}  // namespace obscura::eval
