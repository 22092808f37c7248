// SPDX-License-Identifier: Apache-2.0
/// @file block_inference.h
/// @brief Coarse-to-fine labels (issue 6, speed): eqs. (13)–(24) are first evaluated on 2x2x2
///        blocks of the active voxels, and only the voxels of blocks whose label decision is not
///        settled are evaluated again at voxel resolution.
///
/// A block is the lattice cell I = floor(ijk / 2) of the voxel lattice: side 2s, centre
/// (2I + 0.5)s (ActiveVoxels::origin_m = 0.5s), active when one of its 8 voxels is active. Every
/// part of the inference works unchanged on blocks (priors at the block centre, eq. 24 at the
/// centre's pixel, dominant buffers splatted with the block's footprint, the refined passes with
/// the exclusion band scaled to the block). A block is **settled** when its argmax label l has
/// p_l >= settled_p and each of its 26 neighbours has the same argmax (an inactive neighbour
/// counts as ∅): its decision is uniform over a 6x6x6-voxel neighbourhood, so no label boundary
/// passes through it. Settled blocks give their voxels the block posterior (settled ∅ voxels
/// leave the active set, as decided voxels do); the voxels of unsettled blocks (label boundaries,
/// silhouette boundaries, uncertain regions) are re-evaluated at voxel resolution with dominant
/// buffers splatted from all kept voxels (MultiObjectTracker, docs/multiobject.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct BlockRefinementOptions {
  /// false: every active voxel is evaluated at voxel resolution (the full evaluation).
  bool enabled = true;
  /// A block's argmax probability from which its decision is final (with the neighbourhood rule
  /// of the file comment). Same level as MultiObjectOptions::decided_empty_p: 1 − settled_p is
  /// the probability mass a settled block leaves to the other labels. In (0, 1].
  double settled_p = 0.99;
  /// Voxel-resolution refinement passes over the unsettled voxels (>= 1): buffers from the current
  /// posteriors of all kept voxels, then eqs. (13)–(23) at each unsettled voxel.
  int fine_passes = 1;
  bool Check(std::string* error) const;
};

/// The 2x2x2 blocks of a voxel set.
struct VoxelBlocks {
  ActiveVoxels blocks;             ///< voxel_size_m = 2s, origin_m = (s/2, s/2, s/2)
  std::vector<uint32_t> block_of;  ///< per voxel of the input set: its block's index
};

/// Blocks in order of first appearance in `voxels` (deterministic).
VoxelBlocks GroupIntoBlocks(const ActiveVoxels& voxels);

/// Per block: 1 when settled (file comment), given the block posteriors (rows of |L| values).
std::vector<uint8_t> SettledBlocks(const ActiveVoxels& blocks, const LabelDistributions& posteriors,
                                   double settled_p);

/// Voxel rows from their blocks' rows: out.Row(j) = rows.Row(block_of[voxels[j]]).
LabelDistributions BlockRowsToVoxels(const LabelDistributions& rows, const std::vector<uint32_t>& block_of,
                                     const std::vector<uint32_t>& voxels);

/// Per view, a region of interest that holds every footprint of the blocks' voxels: the blocks'
/// regions grown by 1.5 · f · s / z_min + 1 pixels (z_min the nearest block depth in the view; a
/// voxel's footprint reaches at most (√3/2 + 1/2) f s / z from its block's centre pixel, the
/// block's own footprint f s / z). Clipped to the image.
std::vector<cv::Rect> VoxelRegionsAroundBlocks(const std::vector<Camera>& cameras,
                                               const VoxelProjections& block_projections,
                                               double voxel_size_m);

}  // namespace obscura::multiobject
