// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_tracker.h
/// @brief Algorithm 1 of the paper (Sect. 4): one time instant of multi-object reconstruction,
///        tracking and automatic discovery.
///
/// Per frame (docs/multiobject.md):
///  0. active voxels: where the single-label probabilistic hull (part A, U against background;
///     volume/probabilistic_hull.h, or a hull grid given by the caller) is >= p_active;
///  1. priors p(G) from the previous frame's localization (soft_prior.h);
///  2. coarse inference, eq. (24), with the current labels and U (coarse_inference.h);
///  3. dominant-voxel buffers of every view from the coarse posteriors (dominant_voxels.h);
///  4. refined inference with inter-occlusion, eqs. (13)–(23) (refined_inference.h);
///  5. new objects (Sect. 4.3): U components of the refined posteriors that satisfy the discovery
///     criteria either re-identify a lost label (colour) or become a new label with per-view GMMs
///     trained from their unoccluded pixels; if any label was added or re-identified, steps 1–4
///     are redone for this frame with the new label set;
///  6. occluder update hook (the pipeline wires it to the occluder module; it gets the refined
///     posteriors and the dominant buffers, i.e. the viewing-line modes already extracted);
///  7. localization of every label and the priors for the next frame (localization.h).
/// Steps 1–4 run first on 2x2x2 blocks of the active voxels and then at voxel resolution only
/// where the block decision is not settled (MultiObjectOptions::blocks, block_inference.h).
/// Step 5 uses the refined (ghost-free) U rather than the coarse one of the paper, so that ghosts
/// of the coarse inference never become candidates; it costs a second pass only in frames where a
/// label is added.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/color_gmm.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/multiobject/appearance_learning.h"
#include "obscura/multiobject/block_inference.h"
#include "obscura/multiobject/coarse_inference.h"
#include "obscura/multiobject/dominant_voxels.h"
#include "obscura/multiobject/localization.h"
#include "obscura/multiobject/object_discovery.h"
#include "obscura/multiobject/refined_inference.h"
#include "obscura/multiobject/soft_prior.h"
#include "obscura/multiobject/sparse_labels.h"
#include "obscura/multiobject/tracks_csv.h"
#include "obscura/volume/dynamic_vdb.h"
#include "obscura/volume/probabilistic_hull.h"

namespace obscura::multiobject {

struct MultiObjectOptions {
  SensorOptions sensor;
  SoftPriorOptions prior;
  DominantBufferOptions dominant;
  RefinedInferenceOptions refined;
  LocalizationOptions localization;
  DiscoveryOptions discovery;
  AppearanceLearningOptions appearance;
  /// Coarse-to-fine labels on 2x2x2 blocks (block_inference.h; docs/multiobject.md, step 4).
  BlockRefinementOptions blocks;
  /// The single-label hull that selects the active voxels (its p_object_prior is set to
  /// prior.p_dynamic at use).
  HullOptions hull;
  /// Voxels where the hull's p >= p_active are evaluated. With the symmetric sensor every view
  /// adds ±log(P_d / (1 − P_d)) to the hull's log-odds, so a voxel inside the silhouettes of exactly
  /// half the views has p = 0.5: 0.55 keeps the voxels that a majority of views see as foreground
  /// (every voxel of a person, also one hidden by a static occluder in a minority of views) and
  /// drops the even-split ties, which outnumber the objects about 10:1 at 2 cm with 8 views.
  double p_active = 0.55;
  /// Voxels whose posterior has p(∅) >= decided_empty_p after the coarse inference (eq. 24) or
  /// after a refinement pass other than the last are decided empty: they keep that posterior and
  /// leave the active set (later passes, discovery, localization, output grids; below
  /// p_min_stored they would not be stored anyway). Every non-empty label of such a voxel is below
  /// 1 − decided_empty_p <= dominant.p_min, so it splats nothing into the dominant buffers; only
  /// its own later re-evaluation is skipped. Measured on the cluster benchmark: 0.99 drops 68 % of
  /// the active voxels (after pass 1), refined evaluations 2.34 M -> 1.52 M, and changes 0.1 % of
  /// the labelled voxels (test: <= 0.5 %). In (0, 1]; 1 = every active voxel through every pass.
  double decided_empty_p = 0.99;
  /// Output grids: posteriors below this are not stored (background 0).
  double p_min_stored = 0.01;
  /// Create labels from U (Sect. 4.3). false: only the known objects.
  bool discover = true;
  /// After localization, the posterior of every label found absent in this frame (tracks.csv
  /// "lost": volume < localization.min_volume_m3) is moved to U, so that the output grids carry no
  /// voxels of a label the tracker calls absent (stray argmax voxels of an unlocalized label,
  /// 0.001–0.009 m³ per frame on plaza-s1, read as a living spurious label). false: the
  /// inference's posteriors as they are.
  bool absent_labels_to_unknown = true;
  bool Check(std::string* error) const;
};

struct MultiObjectFrameInput {
  int frame = 0;
  double time_s = 0;
  std::vector<cv::Mat> bgr;             ///< per view, 8UC3
  std::vector<cv::Mat> log_background;  ///< per view, log L_∅, CV_32FC1
  /// Optional: the frame's single-label hull (else computed from log_background against U).
  openvdb::FloatGrid::ConstPtr hull;
  /// Optional: explicit active voxels (tests, oracles); overrides the hull.
  const ActiveVoxels* active = nullptr;
};

/// What the occluder update (step 6) receives.
struct OccluderUpdateContext {
  int frame = 0;
  const std::vector<Camera>* cameras = nullptr;
  const ActiveVoxels* active = nullptr;
  const VoxelProjections* projections = nullptr;
  const LabelDistributions* refined = nullptr;  ///< label-index rows (0 = ∅)
  const std::vector<DominantBuffer>* buffers = nullptr;
};

struct MultiObjectTiming {
  double hull_s = 0, likelihoods_s = 0, coarse_s = 0, buffers_s = 0, refined_s = 0,
         discovery_s = 0, localization_s = 0, total_s = 0;
  /// Parts of the above (profile): the objects' colour maps (of likelihoods_s), the splats of the
  /// dominant buffers (of buffers_s; the rest is the decided voxels' compaction).
  double color_maps_s = 0, splat_s = 0;
};

struct MultiObjectFrameResult {
  int frame = 0;
  double time_s = 0;
  /// label_ids[k - 1] = the label id of object label index k (output names p_object_<id>).
  std::vector<int> label_ids;
  ActiveVoxels active;
  LabelDistributions coarse, refined;
  std::vector<TrackRecord> tracks;  ///< one row per known label
  std::vector<int> new_labels, reidentified_labels;
  int inference_passes = 0;
  /// Voxel evaluations of the refined inference over all its passes (work counter).
  size_t refined_evaluations = 0;
  /// Active voxels dropped as decided empty by the coarse inference (decided_empty_p), all passes;
  /// with blocks: the active voxels of settled ∅ blocks (not in `active`).
  size_t decided_empty_voxels = 0;
  /// With blocks (MultiObjectOptions::blocks): block evaluations of the refined passes (included
  /// in refined_evaluations) and the voxels re-evaluated at voxel resolution (unsettled blocks).
  size_t block_evaluations = 0;
  size_t fine_voxels = 0;
  /// Voxels whose refined argmax was a label found absent, moved to U (absent_labels_to_unknown).
  size_t absent_label_voxels = 0;
  MultiObjectTiming timing;
};

class MultiObjectTracker {
 public:
  /// Throws OptionsError on invalid options, InputError on invalid cameras.
  MultiObjectTracker(std::vector<Camera> cameras, const VolumeSpec& volume,
                     const MultiObjectOptions& options);

  /// A known object (offline appearance data, Scene::objects): one colour model per camera.
  void AddObject(int label, std::vector<ColorGmm> models_per_view);
  void SetOccluderUpdateHook(std::function<void(const OccluderUpdateContext&)> hook) {
    occluder_hook_ = std::move(hook);
  }

  MultiObjectFrameResult ProcessFrame(const MultiObjectFrameInput& input);

  /// Saves the temporal state (Algorithm 1 across frames) under `dir` (created): the labels, their
  /// per-view colour models, cylinder priors, last positions and presence, and the discovery
  /// candidates, so that a crashed batch resumes where it stopped. Models are written as
  /// object_<label>_view<i>.yml.gz, then state.yml (the commit point), each atomically.
  void SaveState(const std::filesystem::path& dir) const;
  /// Restores a state saved by a tracker with the same cameras (checked by name); volume and
  /// options are this tracker's. Replaces every label. Throws InputError naming the file and key.
  void LoadState(const std::filesystem::path& dir);

  int NumObjects() const { return static_cast<int>(objects_.size()); }
  const std::vector<ColorGmm>& ObjectModels(int object_index) const {
    return objects_[object_index].models;
  }

 private:
  struct Object {
    int label = 0;
    std::vector<ColorGmm> models;
    ObjectPriorState prior;
    Eigen::Vector3d last_xyz = Eigen::Vector3d::Zero();
    bool present = false;
  };
  std::vector<Camera> cameras_;
  VolumeSpec volume_;
  MultiObjectOptions options_;
  std::vector<Object> objects_;
  DiscoveryTracker discovery_;
  std::function<void(const OccluderUpdateContext&)> occluder_hook_;
};

/// Active voxels of a hull grid: every active voxel (tiles expanded) with value >= p_active.
ActiveVoxels ActiveVoxelsFromGrid(const openvdb::FloatGrid& grid, double p_active,
                                  double voxel_size_m);

/// The dynamic.vdb grids of a frame: p_object_<id>, p_unknown (values >= p_min_stored) and the
/// label grid (BuildLabelGrid, threshold).
DynamicFrameGrids BuildMultiObjectGrids(const MultiObjectFrameResult& result, double p_min_stored,
                                        double label_threshold = 0.5);

}  // namespace obscura::multiobject
