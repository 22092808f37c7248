// SPDX-License-Identifier: Apache-2.0
/// @file occluder_score.h
/// @brief Precision and recall of an estimated static occluder map against the true occluder.
///
/// Predicted occluder voxels (on the map's own lattice, inside the scene volume): `raw` are the
/// active voxels of `p_occluder` above the probability threshold (0.5); `reliable` additionally
/// need `reliability` above the reliability threshold (0.8, the conservative occluder of eq. 12).
///
/// - precision: the fraction of predicted voxels within one map voxel of the true occluder, i.e.
///   whose 3x3x3 map-voxel neighbourhood contains a map voxel that touches the truth (its centre
///   lies in a true voxel, or it contains a true voxel's centre: this works for maps finer or
///   coarser than the gt lattice).
/// - recall: the fraction of revealed true voxels (revealed_occluder.h) that lie within one map
///   voxel of a predicted voxel: the map voxel containing the true voxel's centre, or one of its 26
///   neighbours, is predicted. `recall_all` is the same against every true occluder voxel.
/// Undefined ratios (no predicted voxel, empty truth) are empty optionals.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/volume_spec.h"

namespace obscura::eval {

struct OccluderThresholds {
  /// A voxel is a (raw) predicted occluder voxel when p_occluder > this.
  double p_occluder = 0.5;
  /// ... and a reliable one when, in addition, reliability > this (eq. 12).
  double reliability = 0.8;
};

struct OccluderSetScore {
  std::int64_t predicted_voxels = 0;
  double predicted_m3 = 0;
  std::optional<double> precision;
  std::optional<double> recall;      // against the revealed occluder
  std::optional<double> recall_all;  // against the whole true occluder
};

struct OccluderScore {
  double map_voxel_size_m = 0;
  double truth_voxel_size_m = 0;
  std::int64_t truth_voxels = 0;
  std::int64_t revealed_voxels = 0;
  double truth_m3 = 0;
  double revealed_m3 = 0;
  OccluderSetScore raw;
  OccluderSetScore reliable;
  std::vector<std::string> warnings;
};

/// Map-lattice mask (voxel `map_voxel_size_m`) of the map voxels within one map voxel of the truth:
/// those that touch a true voxel (centre inside one, or containing one's centre) and their 26
/// neighbours. A predicted voxel in it counts as correct for precision.
openvdb::BoolGrid::Ptr TruthWithinOneMapVoxel(const openvdb::BoolGrid& true_occluder, double truth_voxel_size_m,
                                              double map_voxel_size_m);

/// `true_occluder` and `revealed` are masks on the gt occluder lattice (voxel size
/// `truth_voxel_size_m`), already restricted to the volume; `p_occluder` and `reliability` are the
/// grids of occluder/occluder.vdb (same lattice as each other).
OccluderScore ScoreOccluder(const openvdb::FloatGrid& p_occluder, const openvdb::FloatGrid& reliability,
                            const openvdb::BoolGrid& true_occluder, const openvdb::BoolGrid& revealed,
                            double truth_voxel_size_m, const VolumeSpec& volume,
                            const OccluderThresholds& thresholds);

}  // namespace obscura::eval
