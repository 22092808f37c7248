// SPDX-License-Identifier: Apache-2.0
/// @file frame_counts.h
/// @brief Voxel counts of one frame: true and predicted label sizes, their overlaps, ghost voxels.
///
/// Everything is counted on the ground truth's lattice, inside the scene volume's index box, with
/// tiles counted as the voxels they cover. A true object voxel is an active voxel of the gt
/// `label` grid whose rounded value is > 0; a predicted foreground voxel is an active voxel of the
/// predicted `label` grid (already sampled at gt voxel centres, see lattice.h) whose rounded value
/// is not 0 (k >= 1 for object k, -1 for the unidentified label U). All metrics of one frame
/// (IoUs, label precision, ghost volume) follow from these counts and a label matching.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <map>
#include <utility>

namespace obscura::eval {

struct FrameCounts {
  int frame = 0;
  /// True label t (> 0) -> its voxels in the volume.
  std::map<int, std::int64_t> true_voxels;
  /// True label t -> sum of the index coordinates of its voxels (centroid = sum / count * h).
  std::map<int, openvdb::Vec3d> true_index_sum;
  /// Predicted label (k >= 1, or -1 for U) -> its voxels in the volume.
  std::map<int, std::int64_t> predicted_voxels;
  /// (predicted label, true label) -> voxels with both; true label 0 = no true object there.
  std::map<std::pair<int, int>, std::int64_t> overlap;
  /// Predicted foreground voxels whose centre is farther than the ghost distance from the centre
  /// of every true object voxel.
  std::int64_t ghost_voxels = 0;

  std::int64_t TrueForeground() const;
  std::int64_t PredictedForeground() const;
  /// Voxels that are foreground in both (any labels).
  std::int64_t ForegroundIntersection() const;
};

/// Counts one frame. `truth` and `predicted` share the lattice of voxel size `voxel_size_m`;
/// `box` is the volume's index box on it. `ghost_distance_m` is the ghost radius (0.10 m in the
/// evaluation): a predicted voxel is a ghost when no true object voxel in `box` lies within that
/// Euclidean distance (centre to centre).
FrameCounts CountFrame(const openvdb::FloatGrid& truth, const openvdb::FloatGrid& predicted,
                       const openvdb::CoordBBox& box, double voxel_size_m, double ghost_distance_m);

/// Active voxels of `truth` in `box` with a positive label, as a topology mask (used to build the
/// union of all true objects over time for the revealed-occluder set).
openvdb::BoolGrid::Ptr TrueForegroundMask(const openvdb::FloatGrid& truth, const openvdb::CoordBBox& box);

}  // namespace obscura::eval
