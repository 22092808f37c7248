// SPDX-License-Identifier: Apache-2.0
/// @file probabilistic_hull.h
/// @brief The probabilistic visual hull (method part A, eq. 24) on a sparse OpenVDB FloatGrid,
///        evaluated coarse-to-fine.
///
/// Input: per view, an evidence map (CV_32FC1, log 𝒫_1 - log 𝒫_∅ per pixel; see
/// appearance/silhouette_sensor.h). Output: p(G = 1 | I) per voxel at the finest level, in a
/// FloatGrid with background 0 and the lattice of shared/spec/outputs.md (voxel (i,j,k) centred at
/// (i,j,k) * voxel_size_m).
///
/// Coarse-to-fine design: a coarse voxel (e.g. 16 cm) is evaluated conservatively over its pixel
/// footprint in every view (lower and upper bounds of the evidence over the footprint, from
/// summed-area tables / min-max pyramids); if even the upper bound says "surely empty" it stays
/// empty (background), if even the lower bound says "surely inside" it becomes a tile; only
/// voxels whose footprint straddles a silhouette boundary or whose posterior is uncertain are split
/// into 8 children, down to the finest level. `dense = true` evaluates every finest voxel at its
/// centre: the test oracle.
#pragma once

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura {

struct HullOptions {
  /// Voxel size of the coarsest level, metres; each finer level halves it down to
  /// VolumeSpec::voxel_size_m (e.g. 0.16 -> 0.08 -> 0.04 -> 0.02). Rounded to a power-of-two
  /// multiple of the finest size.
  double coarsest_voxel_size_m = 0.16;
  /// Prior p(G = 1) of a voxel being occupied before any view.
  double p_object_prior = 0.5;
  /// Posterior probabilities below this are stored as background (0) to keep the grid sparse.
  double p_min_stored = 0.01;
  /// A voxel whose posterior lies within [p_uncertain_low, p_uncertain_high] is refined even when
  /// its footprint is uniform.
  double p_uncertain_low = 0.05;
  double p_uncertain_high = 0.95;
  /// Evaluate every finest voxel (test oracle / baseline for benchmarks).
  bool dense = false;
  /// Use TBB; false = serial (deterministic order for tests).
  bool threaded = true;
  bool Check(std::string* error) const;
};

struct HullStats {
  std::vector<long> voxels_evaluated_per_level;  // coarsest first
  long active_voxels = 0;   // active voxels at the finest level (tiles counted by their voxel count)
  long active_tiles = 0;
  long leaf_nodes = 0;
  size_t memory_bytes = 0;  // grid memory (openvdb memUsage)
  double seconds = 0;
};

struct HullResult {
  openvdb::FloatGrid::Ptr p_object;  // name "p_object_1", background 0
  HullStats stats;
};

/// Computes p(G = 1 | I) for every voxel of `volume`. `evidence[i]` belongs to `cameras[i]` and must
/// have its image size. A voxel that projects outside a view gets no evidence from it.
HullResult ComputeProbabilisticHull(const std::vector<Camera>& cameras,
                                    const std::vector<cv::Mat>& evidence, const VolumeSpec& volume,
                                    const HullOptions& options);

}  // namespace obscura
