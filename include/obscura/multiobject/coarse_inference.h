// SPDX-License-Identifier: Apache-2.0
/// @file coarse_inference.h
/// @brief Coarse multi-label inference, eq. (24): p(G = l | I) ∝ p(G = l) Π_i 𝒫_l(I_i), without
///        occlusion reasoning, at the active voxels (Sect. 4.1).
///
/// x_i is the pixel nearest to the projection of the voxel centre; views that do not see the voxel
/// contribute nothing. The product is a sum of logs; each voxel's distribution is normalized over
/// the |L| labels. TBB over voxels; the result does not depend on the thread count.
#pragma once

#include <vector>

#include "obscura/multiobject/mixed_pixel_terms.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

/// priors: per voxel p(G = l) (rows sum to 1). terms[i]: view i. Returns the posteriors.
LabelDistributions ComputeCoarsePosteriors(const VoxelProjections& projections,
                                           const std::vector<MixedPixelTerms>& terms,
                                           const LabelDistributions& priors);

}  // namespace obscura::multiobject
