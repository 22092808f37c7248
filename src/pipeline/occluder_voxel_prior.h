// SPDX-License-Identifier: Apache-2.0
/// @file occluder_voxel_prior.h
/// @brief Private to the pipeline: the p(O) p(G | O) factor of Sect. 3.1.6 at the voxel itself, applied
///        to the occluder-aware hull.
///
/// The occluder-aware hull (view_occlusion.h) handles the occluders *in front of* X: a view whose
/// ray to X passes a reliable occluder says nothing about X. The paper's posterior also sums over X
/// itself being an occluder voxel,
///   p(G | I) ∝ Σ_O p(O) p(G | O) Π_i E_i(O, G),   p(G = 1 | O = 0) = π, p(G = 1 | O = 1) = P_go,
/// and when O = 1 every view that sees X sees the occluder there (a background pixel), so
/// E_i(1, G) = E_i(0, 0) for both G. With r = Π_i E_i(0, 1) / E_i(0, 0) the hull's likelihood ratio
/// (logit p_hull = logit π + log r, whatever the fusion rule), the posterior odds are
///   [p_O P_go + (1 - p_O) π r] / [p_O (1 - P_go) + (1 - p_O) (1 - π)].
/// p_O = 0 leaves the hull's posterior unchanged; p_O -> 1 gives P_go whatever the views say.
///
/// Without this factor a reliable occluder's interior, which every view sees only through the
/// occluder's front (so every view is silenced there), keeps the fusion rule's "no objection"
/// posterior: with consistent or robust fusion that is P_d, and the hull fills every occluder.
#pragma once

#include <openvdb/openvdb.h>

#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"

namespace obscura {

/// logit p(G = 1 | I) with the voxel's own occluder probability p_occluder folded in (formula
/// above). logit_hull: the hull's posterior logit; p_object_prior: π.
double OccluderVoxelPosteriorLogit(double logit_hull, double p_occluder, double p_object_prior,
                                   double p_dynamic_given_occluder);

struct OccluderVoxelPriorSummary {
  long map_voxels = 0;       ///< reliable map voxels used (R > reliability_min, p >= p_occluder_min)
  long voxels_changed = 0;   ///< dynamic-grid voxels whose posterior was lowered
  long voxels_cleared = 0;   ///< of those, now below p_min_stored (removed from the sparse grid)
};

/// Applies the factor to every stored voxel of `p_object` (the hull's posterior, lattice convention:
/// voxel ijk centred at ijk * voxel size) whose centre lies in a reliable occluder voxel of `map`
/// (the same voxels, with the same p(O), that BuildViewOcclusion splats; soft_reliability weights
/// it alike). Tiles touched are split. Voxels whose posterior
/// drops below p_min_stored become background (0, inactive), as the hull stores them.
OccluderVoxelPriorSummary ApplyOccluderVoxelPrior(const OccluderMap& map, const OcclusionPriorOptions& options,
                                                  double p_object_prior, double p_min_stored,
                                                  openvdb::FloatGrid* p_object);

}  // namespace obscura
