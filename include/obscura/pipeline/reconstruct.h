// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct.h
/// @brief `obscura reconstruct`: the per-frame driver of Algorithm 1 (method parts A-D): the
///        probabilistic hull, the static occluder map (part B) and, with `--multi-object`, the
///        multi-object stage (parts C, D), writing the output contract of shared/spec/outputs.md.
///
/// Per frame t (docs/method.md; docs/reconstruct.md):
///  1. read    every view's image (frames stream; the masks stream when masks are used);
///  2. likelihoods: one evidence map per view, log 𝒫_1 - log 𝒫_∅ per pixel (silhouette sensor,
///     appearance/silhouette_sensor.h): from the given masks, or from the per-camera background
///     model (learned from the background frames once, cached under `models_dir`) against the
///     uniform colour model U, with optional per-frame colour gain compensation;
///  3. hull    the probabilistic visual hull of eq. (24), sparse and coarse-to-fine (or dense);
///     with the occluder prior, occluder-aware (Sect. 3.1.6) with the map after frame t - 1;
///  4. occluder update (eqs. 1-12) of the map with frame t (every `occluder.every`-th frame);
///     multi-object stage (Algorithm 1: coarse, new objects, refined, localization) when enabled,
///     whose object posterior then feeds the occluder update;
///  5. write   frames/NNNNNN/dynamic.vdb (grids p_object_<k>, p_unknown, label; metadata frame and
///     time_s) and, with `meshes`, frames/NNNNNN/object_<k>.ply (iso-surface p = 0.5);
///     every `checkpoint_every` frames: checkpoint/ (occluder map + checkpoint.json).
/// The frames go through a TBB pipeline: read (serial, in order) -> likelihoods (parallel,
/// `max_frames_in_flight` frames at once; also the hull when it does not depend on the previous
/// frame) -> inference (serial, in order: temporal state) -> write (serial, in order).
/// After the frames: occluder/occluder.{ot,bt,vdb}, tracks.csv, report/, then run.json, written
/// last and atomically.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/scene.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"
#include "obscura/pipeline/multi_object_stage.h"
#include "obscura/pipeline/resource_budget.h"
#include "obscura/report/reprojection.h"
#include "obscura/volume/mesh_export.h"
#include "obscura/volume/probabilistic_hull.h"

namespace obscura {

/// Version of the output contract written to run.json.
inline constexpr const char* kOutputContractVersion = "0.3.0";

/// Static-occluder inference in the frame loop (method part B, Sect. 3.1; docs/reconstruct.md).
struct ReconstructOccluderOptions {
  /// Accumulate the occluder map (`--no-occluder`: false).
  bool enabled = true;
  /// Occluder-aware hull (Sect. 3.1.6) with the map after the previous frame. On by default in
  /// every mode (masks, background subtraction, multi-object; `--no-occluder-prior` turns it off):
  /// it acts once the map holds reliable voxels (until then the hull is the occlusion-free one,
  /// computed once). Session 10 (issue #20): with the masks as a sensor and the corroboration by
  /// the hull's own miss rates the reliable map is precise (plaza >= 0.95), and the prior brings
  /// back the people behind the occluders (docs/reconstruct.md). The map is accumulated either way.
  bool use_prior = true;
  /// `--occluder-every K`: the map is updated with frame t iff t % K == 0 (absolute frame numbers,
  /// so a continued run updates the same frames as one run over the whole range). >= 1.
  int every = 1;
  /// `--occluder-map FILE`: continue the accumulation of a saved occluder.ot (its resolution and
  /// model constants are used; `map` is ignored then). Empty: a new map.
  std::filesystem::path continue_from;
  /// A new map: resolution (`--occluder-resolution`, default 0.04 m) and model constants.
  OccluderMapOptions map;
  OccluderIntegratorOptions integrator;
  /// Corroboration of the viewing-line modes (OccluderIntegrator, issue #20) with the hull's own
  /// per-view, per-region miss probabilities (adaptive fusion) instead of the constant
  /// integrator.p_view_miss, and with the reliable occluders of the map before each frame.
  /// Off by default: on the demo scene (single pillar, background subtraction, 36 frames) it cut
  /// the reliable occluder's recall of the revealed part from 0.665 to 0.101 (precision 0.996 ->
  /// 1.0); plaza seed 1 raw images gained only 0.195 -> 0.224 with it (session 10 merge note).
  bool corroborate_with_view_miss = false;
  bool corroborate_with_map = true;
  /// Which voxels act as occluders in the hull (reliable, R > 0.8, p(O) >= 0.5).
  OcclusionPriorOptions prior;
  /// The conservative occluder of the volume series and run.json (p > 0.5, R > 0.8).
  OccluderThresholds thresholds;
  bool Check(std::string* error) const;
};

struct ReconstructOptions {
  /// Output folder (required). Created if needed; files in it are replaced atomically.
  std::filesystem::path out_dir;
  /// Frames to process (inclusive); default: the scene's frame_range. Must lie inside it.
  std::optional<FrameRange> frames;
  /// Silhouettes from the scene's `masks` stream when it has one (default). false: background
  /// subtraction even when masks exist (needs `background`).
  bool use_masks = true;
  /// Where background models are cached (learned once, reused by later runs). Empty: <out_dir>/models.
  std::filesystem::path models_dir;
  /// Also write frames/NNNNNN/object_1.ply, the iso-surface p = `mesh.isovalue`.
  bool meshes = false;
  MeshExportOptions mesh;
  /// Posterior threshold of the `label` grid and of the report (outputs.md: 0.5).
  double label_threshold = 0.5;
  /// Frames processed concurrently by the pipeline (>= 1).
  int max_frames_in_flight = 2;
  /// Write report/ (contact sheet + index.html).
  bool report = true;
  /// Frames shown in the contact sheet (evenly spaced over the processed range), >= 1.
  int report_frames = 3;
  /// Width in pixels of each camera image in the contact sheet, >= 32.
  int report_thumbnail_width = 320;
  /// Silhouette sensor (P_d, voxel prior p(G = 1)), colour gain compensation (background path;
  /// `evidence.compensation.enabled = false` is `--no-gain-compensation`) and the weight of U in
  /// the foreground mixture when object colour models exist.
  ForegroundEvidenceOptions evidence;
  /// Learning / reuse of background models and object colour GMMs (background path).
  AppearanceStoreOptions appearance;
  /// Probabilistic hull: coarse-to-fine levels, storage threshold, refinement band, and `dense`
  /// (evaluate every finest voxel: the test oracle and bench baseline). Its p_object_prior must
  /// equal evidence.sensor.p_object_prior (one prior p(G = 1) of eq. 24; Check enforces it);
  /// its logit_offset is derived from evidence.sensor.fusion (PriorLogitOffset) by RunReconstruction.
  HullOptions hull;
  /// Static occluder map (default on).
  ReconstructOccluderOptions occluder;
  /// `--multi-object`: labels 1..m and U, tracking and discovery (off by default). Needs
  /// background models (log L_∅), also when masks are used. Its label_threshold is set to
  /// `label_threshold` by RunReconstruction.
  MultiObjectStageOptions multi_object;
  /// Every this many frames (frames t with (t + 1) % N == 0) checkpoint/ gets the occluder map
  /// and checkpoint.json (last completed frame, options hash), atomically. 0: no checkpoints.
  int checkpoint_every = 25;
  /// `--resume`: continue after the last checkpoint in out_dir/checkpoint (same options, else
  /// UsageError); the result equals an uninterrupted run. Not with multi_object (its tracker
  /// state is not checkpointed).
  bool resume = false;
  /// `--memory-budget`, `--max-voxels`: a job whose worst case exceeds them is refused before it
  /// allocates (resource_budget.h).
  ResourceBudgetOptions budget;

  /// Returns false and sets *error if a value is out of range.
  bool Check(std::string* error) const;
};

/// Seconds spent per stage, summed over frames (stages overlap in the pipeline).
struct StageSeconds {
  double models = 0;       // learning or loading background models (once)
  double read = 0;         // decoding frames and masks
  double likelihoods = 0;  // evidence maps
  double hull = 0;         // probabilistic hull
  double write = 0;        // dynamic.vdb (+ meshes)
  double report = 0;       // contact sheet + index.html
  double occlusion = 0;    // per-view occlusion input of the hull from the map (when it changed)
  double occluder = 0;     // occluder map updates
  double multi_object = 0; // multi-object stage
  double checkpoint = 0;   // checkpoint/ (map + checkpoint.json, tracks.csv)
  double occluder_output = 0;  // occluder/occluder.{ot,bt,vdb} at the end
};

struct FrameRecord {
  int frame = 0;
  double read_s = 0, likelihoods_s = 0, hull_s = 0, write_s = 0;
  double occlusion_s = 0, occluder_s = 0, multi_object_s = 0;
  /// The frame's latency: every stage it went through.
  double seconds() const {
    return read_s + likelihoods_s + hull_s + write_s + occlusion_s + occluder_s + multi_object_s;
  }
  bool occluder_updated = false;
  long occluder_voxels_updated = 0;
  int occluded_views = 0;  // views in which the occluder prior hid something from this frame's hull
  int labels = 0;  // multi-object: object grids written
  long active_voxels = 0;  // finest-level voxels with a stored posterior (tiles counted fully)
  long occupied_voxels = 0;  // voxels with p >= label_threshold
  long active_tiles = 0;
  long leaf_nodes = 0;
  size_t grid_memory_bytes = 0;
};

struct ReconstructSummary {
  FrameRange frames;
  std::string evidence_source;  // "masks" or "background"
  std::vector<FrameRecord> per_frame;  // in frame order
  StageSeconds stages;
  double total_s = 0;
  double per_frame_median_s = 0;  // median over frames of FrameRecord::seconds()
  double frames_per_s = 0;        // throughput of the frame loop
  double peak_rss_mb = 0;
  /// What the reprojections of the report frames were compared with: "masks" (the given masks) or
  /// "evidence" (evidence > 0, i.e. the sensor's pixel-wise foreground decision).
  std::string reprojection_reference;
  std::vector<ReprojectionRecord> reprojection;
  std::vector<std::string> warnings;
  std::filesystem::path run_json;
  std::filesystem::path contact_sheet;  // empty without report
  std::filesystem::path report_index;
  /// occluder/occluder.{ot,bt,vdb} (empty without the occluder).
  std::vector<std::filesystem::path> occluder_files;
  std::filesystem::path tracks_csv;  // empty without the multi-object stage
  /// --resume: the checkpointed frame the run continued after (-1: not resumed).
  int resumed_after_frame = -1;
  nlohmann::json json;  // the run.json document
};

/// Every effective value of `options` as JSON (the run.json "parameters" object): its options tree
/// (pipeline/options_fields.h), the keys of config/reconstruct.yaml.
nlohmann::json ToJson(const ReconstructOptions& options);

/// Runs the reconstruction. `command_line` is stored in run.json ("command_line"). Throws
/// UsageError / InputError on bad options or data before any output is written where it can.
ReconstructSummary RunReconstruction(const Scene& scene, const ReconstructOptions& options,
                                     const std::string& command_line = "");

/// Peak resident set size of this process so far, MiB (getrusage).
double PeakRssMb();

}  // namespace obscura
