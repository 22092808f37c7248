// SPDX-License-Identifier: Apache-2.0
/// @file dominant_voxels.h
/// @brief Per-view dominant-voxel buffers of method part C (Sect. 3.2.1, Fig. 6): for every pixel
///        and every non-empty label k, the largest coarse probability p_k of a voxel on the pixel's
///        viewing line, and that voxel's camera depth.
///
/// Design: built once per view and frame by splatting every active voxel's footprint
/// (VoxelFootprint) into a buffer over the view's region of interest, never by marching a ray per
/// voxel (Sect. 6.2): O(V · footprint · labels) per view. Ties in p go to the nearer voxel (the
/// visible one). Labels whose p is below `p_min` at a voxel are not splatted. Views are built in
/// parallel; each view is serial, so the result does not depend on the thread count.
/// BuildDominantBufferBruteForce tests every voxel against every pixel: the test oracle.
#pragma once

#include <vector>

#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct DominantVoxel {
  float p = 0.f;        ///< max p_k on the line (0: none)
  float depth_m = 0.f;  ///< camera depth of the argmax voxel
};

/// One view: entries[((y - roi.y) * roi.width + (x - roi.x)) * (L - 1) + (k - 1)], k = 1..L-1.
struct DominantBuffer {
  cv::Rect roi;
  int image_width = 0;
  int num_labels = 0;  ///< |L|, including ∅
  std::vector<DominantVoxel> entries;
  /// The L - 1 entries of global pixel index (nullptr if outside roi).
  const DominantVoxel* AtPixel(int pixel_index) const {
    const int x = pixel_index % image_width, y = pixel_index / image_width;
    if (!roi.contains(cv::Point(x, y))) return nullptr;
    return entries.data() +
           (static_cast<size_t>(y - roi.y) * roi.width + (x - roi.x)) * (num_labels - 1);
  }
};

struct DominantBufferOptions {
  /// Probabilities below this are not splatted (a voxel that is surely not k is no occluder).
  double p_min = 0.01;
  /// Probabilities are splatted as min(p, p_cap); ties go to the nearer voxel, so with p_cap < 1
  /// the dominant voxel of a line becomes the nearest one with p >= p_cap (its front surface)
  /// instead of the argmax. 1 (default) = the paper's max. Measured on the two-person test with
  /// p_cap = refined.dominant_p_max = 0.95: label precision 0.80 instead of 0.98, so it stays off.
  /// In (0, 1].
  double p_cap = 1.0;
  bool Check(std::string* error) const;
};

/// Buffers of all views from the coarse posteriors (rows of |L| values, index 0 = ∅ skipped).
std::vector<DominantBuffer> BuildDominantBuffers(const std::vector<Camera>& cameras,
                                                 const ActiveVoxels& active,
                                                 const VoxelProjections& projections,
                                                 const LabelDistributions& coarse,
                                                 const DominantBufferOptions& options);

/// The same, into *buffers, reusing their storage (a frame's passes share each view's roi, so no
/// allocation after the first pass). Identical result.
void BuildDominantBuffersInto(const std::vector<Camera>& cameras, const ActiveVoxels& active,
                              const VoxelProjections& projections, const LabelDistributions& coarse,
                              const DominantBufferOptions& options, std::vector<DominantBuffer>* buffers);

/// The same buffer of view `view`, computed pixel by pixel over all voxels (oracle, O(P · V)).
DominantBuffer BuildDominantBufferBruteForce(const Camera& camera, int view,
                                             const ActiveVoxels& active,
                                             const VoxelProjections& projections,
                                             const LabelDistributions& coarse,
                                             const DominantBufferOptions& options);

}  // namespace obscura::multiobject
