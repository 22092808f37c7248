// SPDX-License-Identifier: Apache-2.0
/// @file occluder_concavity.h
/// @brief Is the free space inside a true occluder's extent (an arch's passage, the space under a
///        bench) recovered as free by the occluder map?
///
/// Precision (occluder_score.h) only says how much of the predicted occluder is near the truth; a
/// map that fills an arch's passage loses little precision when the arch is large. This score looks
/// at that space directly:
///
/// - **components**: the connected components (26-neighbourhood) of the true occluder voxels;
/// - **concavity** of a component: the voxels of its axis-aligned bounding box (inside the volume)
///   that are not occluder: for an arch its passage, for a bench the space under the seat, for a
///   pillar only the corners of its box;
/// - **revealed** concavity: the concavity voxels the data can tell are free: a true object
///   occupied the voxel in some frame, or some camera sees a true object through the voxel, with
///   no true occluder between the camera and the object (ComputeRevealedFree of
///   revealed_occluder.h: the pixel shows the person, and the method receives free-space
///   evidence there; space the occluder itself hides from every camera is not revealed);
/// - scored are the revealed concavity voxels whose map voxel (the one containing the voxel's
///   centre) is not within one map voxel of the true occluder (the tolerance of the precision).
///   `raw_occluder_fraction` / `reliable_occluder_fraction`: the share of them the map calls
///   occluder (p > 0.5 / and reliability > 0.8): 0 is perfect. `observed_free_fraction`: the share
///   that is active in the map (received evidence) with p <= 0.5: 1 is perfect.
#pragma once

#include <openvdb/openvdb.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/eval/occluder_score.h"

namespace obscura::eval {

struct ConcavityCounts {
  std::int64_t concavity_voxels = 0;  // on the truth lattice
  std::int64_t revealed_voxels = 0;   // revealed concavity voxels (truth lattice)
  std::int64_t scored_voxels = 0;     // revealed, and farther than one map voxel from the occluder
  std::int64_t raw_occluder = 0, reliable_occluder = 0, observed_free = 0;
  std::optional<double> raw_occluder_fraction;
  std::optional<double> reliable_occluder_fraction;
  std::optional<double> observed_free_fraction;
};

struct ConcavityComponent {
  Eigen::Vector3d min_world_m = Eigen::Vector3d::Zero();  // bounding box of the component (voxel faces)
  Eigen::Vector3d max_world_m = Eigen::Vector3d::Zero();
  std::int64_t occluder_voxels = 0;
  ConcavityCounts counts;
};

struct ConcavityScore {
  double truth_voxel_size_m = 0;
  ConcavityCounts total;
  double revealed_m3 = 0;
  std::vector<ConcavityComponent> components;  // in order of their lowest voxel (x, then y, then z)
};

/// The 26-connected components of `mask` (active voxels), each as a list of voxel coordinates.
std::vector<std::vector<openvdb::Coord>> ConnectedComponents(const openvdb::BoolGrid& mask);

/// Scores the map (`p_occluder`, `reliability` of occluder.vdb) in the concavities of
/// `true_occluder` (truth lattice, voxel `truth_voxel_size_m`, restricted to `volume`).
/// `objects_union` is the union of the true objects over the scored frames (its own lattice);
/// `threaded` as in ComputeRevealedOccluder (the result does not depend on it).
ConcavityScore ScoreOccluderConcavities(const openvdb::FloatGrid& p_occluder, const openvdb::FloatGrid& reliability,
                                        const openvdb::BoolGrid& true_occluder, double truth_voxel_size_m,
                                        const openvdb::BoolGrid& objects_union, const std::vector<Camera>& cameras,
                                        const VolumeSpec& volume, const OccluderThresholds& thresholds,
                                        bool threaded = true);

}  // namespace obscura::eval
