// SPDX-License-Identifier: Apache-2.0
/// @file occlusion_prior.h
/// @brief Occluder-aware dynamic inference (Sect. 3.1.6): reliable occluder voxels in front of X
///        make a view's silhouette evidence at X uninformative, so a person behind a pillar keeps
///        the part the pillar hides.
///
/// Paper: p(G | I) ∝ Σ_O p(O) p(G | O) Π_i Σ_ô p(Ô_i = ô) E(first non-empty of (ô, 0), (O, G)),
/// with Ô_i the most probable reliable occluder voxel in front of X in view i, p(G = 1 | O = 0)
/// = 0.5 and p(G = 1 | O = 1) = P_go. Only reliable voxels (R > reliability_min) are used; any
/// other voxel counts as p(O) = 0 (no occlusion cue).
///
/// How the pipeline wires it (docs/occluder.md): once per frame (or whenever the map changed),
/// build one FrontOccluderBuffer per view from the map. While evaluating the hull, for voxel X
/// and view i with evidence e_i = log 𝒫_1 - log 𝒫_∅ at X's pixel, replace e_i by
/// OcclusionAwareEvidence(e_i, buffer_i.PFront(pixel, depth_i(X))). That is the paper's view term
/// divided by its value for G = 0, exactly, when P_fa = 1 - P_d (the pipeline's sensor):
///   [p E(1,0) + (1-p) E(0,1)] / [p E(1,0) + (1-p) E(0,0)] = p + (1 - p) exp(e_i).
/// With p -> 1 the view says nothing; with p = 0 the evidence is unchanged. If X itself is a
/// reliable occluder, OcclusionAwareLogOdds() also applies the p(O) p(G | O) prior.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/view_depth_buffer.h"
#include "obscura/volume/view_occlusion.h"

namespace obscura {

struct OcclusionPriorOptions {
  /// Only voxels with R above this are used as occluders (Sect. 5.1.1: 0.8).
  double reliability_min = 0.8;
  /// Reliable voxels with p(O) below this are not splatted (their effect is small and they are
  /// mostly carved free space).
  double p_occluder_min = 0.5;
  /// P_go: p(G = 1 | O = 1) at X.
  double p_dynamic_given_occluder = 0.01;
  /// Soft reliability: a reliable voxel hides with p(Ô) = p(O) w(R), w = (R - reliability_min) /
  /// (1 - reliability_min) (0 at the threshold, 1 at R = 1), instead of p(O): a voxel just past
  /// the cut silences a view only a little (docs/occluder.md, "Occluder-aware dynamic inference").
  /// Off by default in the library; `obscura reconstruct --occluder-prior-soft` turns it on.
  bool soft_reliability = false;
  bool Check(std::string* error) const;
};

/// Per view: for every pixel, the max p(O) of reliable occluder voxels in front of a depth.
class FrontOccluderBuffer {
 public:
  /// One buffer per camera from the reliable voxels of `map`.
  static std::vector<FrontOccluderBuffer> Build(const OccluderMap& map,
                                                const std::vector<Camera>& cameras,
                                                const OcclusionPriorOptions& options = {});
  /// p(Ô) for a point at camera depth depth_m on pixel pixel_index (row-major): max p(O) of
  /// reliable occluder voxels covering the pixel with depth < depth_m - resolution / 2.
  float PFront(int pixel_index, float depth_m) const {
    return buffer_.Empty(pixel_index) ? 0.0f : buffer_.MaxInFront(pixel_index, depth_m - exclusion_m_);
  }
  /// Same, projecting a world point (0 when it is outside the image).
  float PFrontOfPoint(const Camera& camera, const Eigen::Vector3d& point_in_world) const;
  long num_cells() const { return num_cells_; }

 private:
  ViewDepthBuffer buffer_;
  float exclusion_m_ = 0;
  long num_cells_ = 0;
};

/// The Sect. 3.1.6 view term for the pipeline's evidence e = log 𝒫_1 - log 𝒫_∅ (P_fa = 1 - P_d):
/// log(p + (1 - p) exp(e)), with p = p(Ô) of the reliable occluder in front.
float OcclusionAwareEvidence(float evidence, float p_front_occluder);

/// One view's inputs to the general form.
struct OcclusionAwareView {
  double foreground_share = 0;  ///< m at X's pixel (foreground_share.h)
  double p_front_occluder = 0;  ///< p(Ô) from FrontOccluderBuffer
};

/// logit p(G = 1 | I) of Sect. 3.1.6 in full: p_occluder_here = p(O) at X (0 unless X is a
/// reliable occluder voxel), P_d / P_fa from `model`, p(G = 1 | O = 0) = 0.5 and
/// p(G = 1 | O = 1) = options.p_dynamic_given_occluder.
double OcclusionAwareLogOdds(const OccluderModelOptions& model, const OcclusionPriorOptions& options,
                             double p_occluder_here, const std::vector<OcclusionAwareView>& views);

/// The per-view occlusion input of the occluder-aware hull (volume/view_occlusion.h) from the
/// reliable voxels of `map` (R > reliability_min, p(O) >= p_occluder_min): per pixel, the camera
/// depth of the nearest such voxel covering it and its p(O) (the max over voxels within one map
/// resolution of that depth). Empty entries for views the map hides nothing from.
std::vector<ViewOcclusion> BuildViewOcclusion(const OccluderMap& map, const std::vector<Camera>& cameras,
                                              const OcclusionPriorOptions& options = {});

}  // namespace obscura
