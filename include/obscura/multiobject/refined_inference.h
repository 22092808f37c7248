// SPDX-License-Identifier: Apache-2.0
/// @file refined_inference.h
/// @brief Refined multi-label inference with inter-object occlusion, eqs. (13)–(23).
///
/// For voxel X, view i and hypothesis G = l, the dominant voxels of the non-empty labels k on X's
/// viewing line (DominantBuffer, with P_i^k = min(p_k, dominant_p_max) as the prior 𝒫(G_i^k) of
/// eq. 14) are taken in visibility (depth) order. Those within `exclusion_m` of X's own depth are
/// X's own neighbourhood, not occluders, and are dropped. The silhouette term is that of the first
/// non-empty voxel on the line (eqs. 16–18), marginalized front to back by the recursion (21)–(23):
///   l ≠ ∅:  f_i(l) = Σ_{front j, k_j ≠ l} [Π_{j' < j} (1 − P_j')] P_j 𝒫_{k_j}(I_i)
///                    + [Π_{front, k_j ≠ l} (1 − P_j)] 𝒫_l(I_i)      (label l skipped, eq. 15)
///   l = ∅:  the same walk over all dominant voxels, in front of and behind X, ending in 𝒫_∅(I_i).
/// Refined posterior (eq. 20): p(G = l | I) ∝ p(G = l) Π_i f_i(l), in log space, normalized.
///
/// Departure from the paper (documented in docs/multiobject.md): P_i^k is capped at
/// `dominant_p_max` < 1 (default 0.95). With P = 1 a voxel inside object k, hidden behind k's own front surface in
/// every view, gets f_i(k) = f_i(∅) in all views and falls back to its prior; the cap keeps the
/// interior observable (a dominant voxel is never certain) without changing the ordering logic.
///
/// Passes: see RefinedInferenceOptions::passes.
/// Three implementations of one pass: ComputeRefinedPosteriors (buffers, production),
/// ComputeRefinedPosteriorsBruteForce (dominant voxels found by testing every active voxel's
/// footprint against X's pixel: exact oracle of the buffers) and ComputeRefinedPosteriorsRayMarch
/// (the paper's literal definition: a ray marched through X's pixel centre, looking up the voxel
/// that holds each sample; agrees up to footprint discretization).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "obscura/multiobject/dominant_voxels.h"
#include "obscura/multiobject/mixed_pixel_terms.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct RefinedInferenceOptions {
  /// Upper bound on the prior P_i^k of a dominant voxel (see the file comment). In (0, 1].
  double dominant_p_max = 0.95;
  /// Dominant voxels closer than this to X's depth (metres along the camera axis) are X's own
  /// neighbourhood. Default: 0 = 0.75 voxel sizes (set at use).
  double exclusion_m = 0;
  /// Dominant voxels with P below this are ignored.
  double p_min = 0.01;
  /// Refinement passes (>= 1). Pass 1 takes its dominant voxels from the coarse posteriors (the
  /// paper); each further pass takes them from the previous pass. The coarse posteriors are
  /// ambiguous exactly where objects occlude each other (a voxel of object 1 seen through object 2
  /// gets a high coarse p_2), and such a voxel then acts as a false dominant voxel of label 2 on
  /// the lines through object 1; re-extracting the dominant voxels from the refined result removes
  /// it. Departure from the paper, see docs/multiobject.md.
  int passes = 3;
  bool Check(std::string* error) const;
};

/// One voxel's per-view term: log f_i(l) for every label, given the dominant voxels of the L - 1
/// non-empty labels on its line (entries with p < p_min absent), X's depth and the pixel's mixed
/// terms. Adds log f_i(l) to log_f[l].
void AccumulateViewTerms(const DominantVoxel* dominant, int num_labels, float depth_m,
                         const float* pixel_terms, double dominant_p_max, double exclusion_m,
                         double p_min, double* log_f);

/// The same view's terms f_i(l) themselves (linear), written to f[0 .. num_labels). Shared by all
/// implementations (they multiply them over the views, eq. 20).
void ViewTerms(const DominantVoxel* dominant, int num_labels, float depth_m, const float* pixel_terms,
               double dominant_p_max, double exclusion_m, double p_min, double* f);

LabelDistributions ComputeRefinedPosteriors(const VoxelProjections& projections,
                                            const std::vector<MixedPixelTerms>& terms,
                                            const std::vector<DominantBuffer>& buffers,
                                            const LabelDistributions& priors,
                                            const RefinedInferenceOptions& options,
                                            double voxel_size_m);

/// `options.passes` passes: buffers from `coarse`, refine, then (passes - 1) times buffers from the
/// last result and refine again. *last_buffers (optional) receives the last pass's buffers.
LabelDistributions ComputeRefinedPosteriorsIterated(const std::vector<Camera>& cameras,
                                                    const ActiveVoxels& active,
                                                    const VoxelProjections& projections,
                                                    const std::vector<MixedPixelTerms>& terms,
                                                    const LabelDistributions& coarse,
                                                    const LabelDistributions& priors,
                                                    const RefinedInferenceOptions& options,
                                                    const DominantBufferOptions& dominant_options,
                                                    std::vector<DominantBuffer>* last_buffers = nullptr);

LabelDistributions ComputeRefinedPosteriorsBruteForce(
    const std::vector<Camera>& cameras, const ActiveVoxels& active,
    const VoxelProjections& projections, const std::vector<MixedPixelTerms>& terms,
    const LabelDistributions& coarse, const LabelDistributions& priors,
    const RefinedInferenceOptions& options, const DominantBufferOptions& dominant_options);

/// step_m: ray-march step (e.g. voxel_size_m / 2); the ray spans depths (0, max_depth_m].
LabelDistributions ComputeRefinedPosteriorsRayMarch(
    const std::vector<Camera>& cameras, const ActiveVoxels& active,
    const VoxelProjections& projections, const std::vector<MixedPixelTerms>& terms,
    const LabelDistributions& coarse, const LabelDistributions& priors,
    const RefinedInferenceOptions& options, const DominantBufferOptions& dominant_options,
    double step_m, double max_depth_m);

}  // namespace obscura::multiobject
