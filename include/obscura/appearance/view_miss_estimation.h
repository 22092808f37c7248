// SPDX-License-Identifier: Apache-2.0
/// @file view_miss_estimation.h
/// @brief Per-view miss probabilities ε_i of robust view fusion (silhouette_sensor.h,
///        ViewFusion::kRobust), estimated from the data by EM instead of one fixed constant.
///
/// Model (method part A with the Sect. 3.1.6 outlier form): for a voxel x of an object, view i is
/// "missing" (an unmodelled occluder hides x, or its segmentation misses the object there) with
/// probability ε_i, and then it sees background: P(I_i | G = 1) = ε_i 𝒫_∅ + (1 − ε_i) 𝒫_1. The
/// voxel posterior is the robust fusion used by the hull,
///   logit p(x) = logit p(G) + c + Σ_i log(ε_i + (1 − ε_i) exp(E_i(x) − c)),   c = log(P_d/(1−P_d)),
/// with E_i the independent-form evidence log 𝒫_1 − log 𝒫_∅ at the projection of x. EM over a
/// lattice of sample voxels: E-step p(x) and the responsibility of the missing component
///   r_i(x) = ε_i / (ε_i + (1 − ε_i) exp(E_i(x))),
/// M-step ε_i = Σ_x p(x) r_i(x) / Σ_x p(x) (over the voxels that view i sees), clamped to
/// [min_p_view_miss, max_p_view_miss]. A view that often contradicts what the others agree on (an
/// occluder in front of the people, camouflage) gets a large ε_i and can be outvoted; a reliable
/// view gets a small one and carves (ghosts of crowded scenes stay carved).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura {

struct ViewMissEstimationOptions {
  /// Spacing of the sample-voxel lattice over the scene volume, metres (about a limb's width).
  double sample_spacing_m = 0.04;
  /// Cost bound for large scenes: when the volume holds more sample points than this at
  /// sample_spacing_m, it is scanned at the coarse spacing (volume / max_sample_points)^(1/3)
  /// (SpacingFor) to find the people, and every coarse cell whose centre passes the sample test is
  /// refined to the fine lattice, growing over the 26-neighbours of each refined cell that kept a
  /// sample (a person is connected), at most max_sample_points fine points per frame. So people
  /// are sampled at about sample_spacing_m in any volume (the fine spacing is the coarse one / ceil
  /// (coarse / sample_spacing_m)). An object narrower than about the coarse spacing can give no
  /// seed. Plaza-sized volumes (79 m^3: 1.2 M points at 4 cm) are scanned at 4 cm directly;
  /// courtyard (6400 m^3) is scanned at 15 cm and sampled at 3.7 cm: 2.3 k -> 155 k sample voxels
  /// over its 10 frames (at 15 cm its legs fell between the lattice points and their misses were
  /// never counted: foreground IoU 0.313 -> 0.458, docs/reconstruct.md).
  long max_sample_points = 2000000;
  /// The coarse scan's spacing for `volume` (sample_spacing_m, or larger per max_sample_points).
  double SpacingFor(const VolumeSpec& volume) const;
  /// ε_i at the start of EM (the fixed default of robust fusion).
  double initial_p_view_miss = 0.4;
  /// Clamp of the estimates. min: below 1 − P_d robust fusion is consistent fusion anyway;
  /// max: a view is never ignored completely.
  double min_p_view_miss = 0.02;
  double max_p_view_miss = 0.8;
  /// EM stops after this many iterations or when no ε_i moves by more than `tolerance`.
  int max_iterations = 50;
  double tolerance = 1e-4;
  /// Views with fewer sample voxels than this (weighted by p) keep initial_p_view_miss.
  double min_support_voxels = 50.0;
  /// ε is estimated per view and per image cell of this size (pixels): occluders and camouflage
  /// are where they are in the image, so a view misses people in some regions only.
  int cell_size_px = 16;
  /// Strength of the view's overall ε_i as the prior of a cell (Beta prior, in sample voxels): a
  /// cell with few sample voxels keeps about ε_i, one with many gets its own rate.
  double cell_prior_voxels = 20.0;
  /// The prior mean of a cell: true, the rate of the 2 x 2-pooled coarser cell around it, itself
  /// shrunk towards its own parent, up to the whole view (hierarchical shrinkage: an occluder hides
  /// a region, so a cell with few samples takes its region's rate); false, the view's overall ε.
  bool hierarchical_cell_prior = true;
  /// The estimated ε map is scaled by λ = k / scale_steps, k = 0..scale_steps, and the λ whose
  /// fused hull reprojects best onto the views' pixel decisions is kept (0: always λ = 1).
  int scale_steps = 4;
  /// Largest λ tried.
  double max_scale = 1.0;
  bool Check(std::string* error) const;
};

/// How one view's pixel decisions (evidence > 0) agree with the fused hull of the sample voxels
/// reprojected into it (the λ check's painting, summed over the sample frames): the per-view
/// silhouette sensor rates of method part A, measured against what all views together explain.
struct ViewPixelAgreement {
  long painted = 0;             ///< pixels the fused hull covers
  long painted_foreground = 0;  ///< of those, decided foreground
  long decided_foreground = 0;  ///< pixels decided foreground
  long pixels = 0;              ///< all pixels
  /// P_d of the view: foreground among the pixels the fused hull covers (Laplace-smoothed). It
  /// includes the view's misses that ε forgives (occluders), so it is a rate, not a veto.
  double DetectionRate() const;
  /// P_fa of the view: foreground among the pixels the fused hull leaves free (Laplace-smoothed).
  double FalseAlarmRate() const;
};

struct ViewMissEstimate {
  std::vector<double> p_view_miss;   // ε_i per view (over all its cells), times `scale`
  std::vector<double> p_view_miss_em;  // ε_i per view as EM estimated it (before the scale)
  std::vector<cv::Mat> p_view_miss_cells;  // per view: CV_32FC1 ε per image cell
  int cell_size_px = 16;
  double scale = 1.0;                // the λ kept
  std::vector<double> scale_scores;  // mean per-view reprojection IoU for each λ
  std::vector<double> support;       // Σ_x p(x) over the voxels view i sees
  int iterations = 0;
  long sample_voxels = 0;            // voxels kept for EM (candidates), over all frames
  int known_occluder_views = 0;      // views with a non-empty KnownOcclusionMaps entry (0: none known)
  std::vector<ViewPixelAgreement> agreement;  // per view, at the λ kept
};

/// What known static occluders hide from one view, an optional input of EstimateViewMiss: the maps
/// the occluder-aware hull gets (volume/view_occlusion.h ViewOcclusion, made by the occluder
/// module's BuildViewOcclusion from the reliable map). front_depth_m: CV_32FC1, image size, camera
/// depth (m, along the optical axis) of the nearest reliable occluder covering the pixel, +inf where
/// none; p_front: its p(Ô). A point of depth z > front_depth_m at its nearest pixel is hidden from the
/// view with probability h = p_front. Empty maps: nothing known is hidden from the view.
/// A view counts as not seeing a point that a known occluder hides with probability h >= this (also
/// the hull's min_views rule, pipeline/unoccluded_views.h).
inline constexpr float kHiddenViewMinPFront = 0.5f;

struct KnownOcclusionMaps {
  cv::Mat front_depth_m;
  cv::Mat p_front;
  bool Empty() const { return front_depth_m.empty(); }
  /// h of the world point `p_in_world` at pixel (u, v) of `camera` (0 when not behind the front).
  double HiddenProbability(const Camera& camera, const Eigen::Vector3d& p_in_world, int u, int v) const;
};

/// `evidence[f][i]`: independent-form evidence map (CV_32FC1, log 𝒫_1 − log 𝒫_∅, i.e. made with
/// ViewFusion::kIndependent) of view i in sample frame f. `sensor` gives P_d and p(G).
///
/// `known` (empty, or one entry per view): the misses that known occluders explain do not count as
/// misses of the view. Where view i is hidden with probability h (KnownOcclusionMaps), its
/// observation of an object voxel is modelled as in the occluder-aware hull (Sect. 3.1.6 with the
/// outlier form, view_occlusion.h):
///   P(I_i | G = 1) = h 𝒫_∅ + (1 − h) [ε_i 𝒫_∅ + (1 − ε_i) 𝒫_1],
/// three components (hidden, missing, seen), of which ε_i weighs only the unhidden two. E-step:
/// r_hid = h / D, r_miss = (1 − h) ε_i / D, D = h + (1 − h)(ε_i + (1 − ε_i) e^{E_i}); M-step:
/// ε_i = Σ p_-i r_miss / Σ p_-i (1 − r_hid), the miss rate of the view where it is not known to be
/// hidden. The fused posterior (leave-one-out weights, the λ check) uses the hull's view term
/// log(h + (1 − h)(ε + (1 − ε) e^{E − c})); a sample voxel counts as seen by the views with h < 1/2
/// only (pipeline/unoccluded_views.h), and the λ check paints a voxel into those views only (a hidden
/// voxel explains no pixel of the view). h = 0 everywhere gives the estimate without `known`.
ViewMissEstimate EstimateViewMiss(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                  const std::vector<std::vector<cv::Mat>>& evidence,
                                  const SilhouetteSensorOptions& sensor,
                                  const ViewMissEstimationOptions& options = {},
                                  const std::vector<KnownOcclusionMaps>& known = {});

/// The per-pixel ε map (CV_32FC1, image size) of one view: the cell map resized bilinearly (cell
/// centres at (k + 1/2) cell_size_px).
cv::Mat ViewMissPixelMap(const cv::Mat& cells, int cell_size_px, cv::Size image_size);

/// The robust evidence (ViewFusion::kRobust form) with a per-pixel ε: log(ε + (1 − ε) e^{E − c}),
/// E = `independent_evidence` (made with ViewFusion::kIndependent), c = log(P_d/(1−P_d)). With a
/// constant map equal to p_view_miss this is the kRobust evidence map. The hull's logit_offset
/// stays SilhouetteSensorOptions::PriorLogitOffset() of kRobust (c).
cv::Mat RobustEvidenceWithViewMiss(const cv::Mat& independent_evidence, const cv::Mat& p_view_miss_pixels,
                                   double p_detect);

/// The inverse of RobustEvidenceWithViewMiss with the same per-pixel ε: E = c + log((e^R − ε)/(1 − ε)),
/// clamped to [−c, c] (−c where e^R <= ε), as SilhouetteSensorOptions::IndependentEvidence does with
/// a constant ε. Consumers that need the independent form of an `adaptive` evidence map (the
/// occluder's foreground share, foreground_share.h) must invert with the ε that fused it: with a
/// constant 0.4 instead, a background pixel of a view whose estimated ε is 0.8 reads back as
/// foreground share ~0.8.
cv::Mat IndependentEvidenceWithViewMiss(const cv::Mat& robust_evidence, const cv::Mat& p_view_miss_pixels,
                                        double p_detect);

}  // namespace obscura
