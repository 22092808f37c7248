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
/// Per finest voxel X (eq. 24 in log-odds form):
///   logit p(G = 1 | I) = logit p(G = 1) + Σ_i E_i(x_i),
/// x_i the pixel nearest to the projection of X's centre (Camera::Project); a view where X is
/// behind the camera or projects outside the image contributes 0.
///
/// Coarse-to-fine design (docs/volume.md): the volume is tiled by cells of the coarsest size,
/// aligned to multiples of that size in index space. A cell is bounded conservatively: its 8 corners
/// are projected into every view, the nearest-pixel rectangle of their bounding box is looked up in
/// a per-view min/max pyramid (O(1) per view), and the per-view minima / maxima are summed into
/// bounds [lo, hi] of every contained voxel's log-odds. Then
///   - sigmoid(hi) < p_min_stored                         -> empty (background, the common case);
///   - the bounds do not straddle p = 0.5 and the implied posterior interval is narrow (see
///     HullOptions) -> a tile (active, one value: the midpoint of the posterior interval);
///   - otherwise the cell is split into 8 children, down to 4^3 blocks that are evaluated exactly
///     (views whose footprint over the block is uniform add a constant; only the others are
///     projected per voxel). A full leaf whose exact values satisfy the tile rule becomes a tile.
/// Hence sparse and dense agree exactly on the set p >= 0.5 (for pinhole cameras) and to within
/// the tile error elsewhere. `dense = true` evaluates and stores every finest voxel: the oracle.
///
/// Threading: cells above leaf size are classified level by level (tbb::parallel_for), leaf-sized
/// cells (8^3 voxels = one VDB leaf) are refined independently and their leaves attached serially in
/// a fixed order, so the result does not depend on the thread count.
#pragma once

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/volume/view_occlusion.h"

namespace obscura {

struct HullOptions {
  /// Size of the coarsest cells, metres. Rounded to the nearest power-of-two multiple of
  /// VolumeSpec::voxel_size_m; each finer level halves it (e.g. 1.28 -> 0.64 -> ... -> 0.02).
  /// Coarse cells make empty space cheap (most of a large scene is skipped at this level).
  double coarsest_voxel_size_m = 1.28;
  /// Prior p(G = 1) of a voxel being occupied before any view, in (0, 1).
  double p_object_prior = 0.5;
  /// Added to logit(p_object_prior): the fusion rule's prior term (SilhouetteSensorOptions::
  /// PriorLogitOffset(): c = log(P_d / (1 - P_d)) for consistent fusion, 0 for eq. (24) as printed).
  double logit_offset = 0.0;
  /// A voxel seen (in front of the camera, inside the image) by fewer views than this is not
  /// inferable from silhouettes: it is left empty (background 0) instead of keeping the prior.
  /// 0 disables the rule. 2 is the least for any triangulation of a silhouette.
  int min_views = 2;
  /// Posterior probabilities below this are stored as background (0) to keep the grid sparse
  /// (0.05: the sensor's false-alarm level; 0.01 keeps the faint "inside 3-4 of 9 views" region
  /// and costs ~1.4x the memory on plaza, see docs/volume.md).
  double p_min_stored = 0.05;
  /// Refinement band: a cell whose posterior interval lies entirely above p_uncertain_high
  /// (surely inside) or entirely below p_uncertain_low (surely almost empty) becomes a tile; one
  /// that reaches into [p_uncertain_low, p_uncertain_high] is refined unless its interval is
  /// narrower than 2 * max_tile_error_p. Tiles never straddle p = 0.5.
  double p_uncertain_low = 0.05;
  double p_uncertain_high = 0.95;
  /// Largest |p_tile - p_voxel| allowed for tiles made inside the refinement band. Together with
  /// the band, every tile value is within max(max_tile_error_p, p_uncertain_low / 2,
  /// (1 - p_uncertain_high) / 2) of the exact per-voxel posterior (0.025 with the defaults).
  double max_tile_error_p = 0.025;
  /// Leaf collapse: after the exact evaluation of a leaf (8^3 voxels), the leaf becomes one tile
  /// (its voxels' midpoint value) when the exact posteriors of all its voxels, stored or not, lie
  /// within LeafTileErrorP() = max(max_tile_error_p, p_min_stored) of it and on one side of 0.5:
  /// the error the grid already has (tiles; voxels below p_min_stored read 0), at a fraction of the
  /// memory (a leaf costs 2.2 kB, a tile nothing). false: only full leaves whose values lie within
  /// max_tile_error_p collapse. The p >= 0.5 set is unchanged either way.
  bool collapse_leaves = true;
  /// Evaluate and store every finest voxel of the volume (test oracle / benchmark baseline).
  bool dense = false;
  /// Use TBB; false = serial. The result is identical either way.
  bool threaded = true;
  /// Returns false and sets *error if a value is out of range.
  bool Check(std::string* error) const;
  /// Largest |p_tile - p_voxel| of a collapsed leaf (see collapse_leaves).
  double LeafTileErrorP() const;
};

struct HullStats {
  /// Cells bounded (or, for the last entry, finest voxels evaluated exactly) per level, coarsest
  /// first; the last entry is the finest level (voxel_size_m).
  std::vector<long> voxels_evaluated_per_level;
  /// Cell size of each level, metres (same order).
  std::vector<double> level_voxel_size_m;
  long active_voxels = 0;   // active voxels at the finest level (tiles counted by their voxel count)
  long active_tiles = 0;
  long leaf_nodes = 0;
  size_t memory_bytes = 0;  // grid memory (openvdb memUsage)
  double seconds = 0;
  /// Wall seconds of the phases of `seconds` (docs/volume.md, "Session 9: refinement"): per-view
  /// preparation (pyramids), the cells above leaf size (level by level), the leaf-sized cells, the
  /// serial assembly of leaves and tiles, the seen-voxel restriction (min_views), the statistics.
  double prepare_s = 0, coarse_s = 0, leaves_s = 0, assembly_s = 0, seen_s = 0, stats_s = 0;
};

struct HullResult {
  openvdb::FloatGrid::Ptr p_object;  // name "p_object_1", background 0, transform voxel_size_m
  HullStats stats;
};

/// Computes p(G = 1 | I) for every voxel of `volume`. `evidence[i]` (CV_32FC1, finite) belongs to
/// `cameras[i]` and must have its image size; throws InputError naming the camera otherwise, and
/// on invalid options. A voxel that projects outside a view gets no evidence from it.
HullResult ComputeProbabilisticHull(const std::vector<Camera>& cameras,
                                    const std::vector<cv::Mat>& evidence, const VolumeSpec& volume,
                                    const HullOptions& options);

/// Occluder-aware variant (Sect. 3.1.6; view_occlusion.h): `occlusion` is empty (no occluder
/// known: identical to the overload above) or has one entry per camera; an entry may be Empty()
/// (nothing known to hide anything in that view). Sparse and dense agree as without occlusion:
/// the coarse bounds account for the occluded part of each footprint conservatively.
HullResult ComputeProbabilisticHull(const std::vector<Camera>& cameras,
                                    const std::vector<cv::Mat>& evidence, const VolumeSpec& volume,
                                    const HullOptions& options,
                                    const std::vector<ViewOcclusion>& occlusion);

}  // namespace obscura
