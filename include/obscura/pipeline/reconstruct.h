// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct.h
/// @brief `obscura reconstruct`: the per-frame driver of method part A (one dynamic label),
///        writing the output contract of shared/spec/outputs.md.
///
/// Per frame t (docs/method.md, part A; docs/reconstruct.md):
///  1. read    every view's image (frames stream; the masks stream when masks are used);
///  2. likelihoods: one evidence map per view, log 𝒫_1 - log 𝒫_∅ per pixel (silhouette sensor,
///     appearance/silhouette_sensor.h): from the given masks, or from the per-camera background
///     model (learned from the background frames once, cached under `models_dir`) against the
///     uniform colour model U, with optional per-frame colour gain compensation;
///  3. hull    the probabilistic visual hull of eq. (24), sparse and coarse-to-fine (or dense);
///  4. write   frames/NNNNNN/dynamic.vdb (grids p_object_1, p_unknown, label; metadata frame and
///     time_s) and, with `meshes`, frames/NNNNNN/object_1.ply (iso-surface p = 0.5).
/// The frames go through a TBB pipeline (read and write are serial, in frame order; likelihoods and
/// hull run `max_frames_in_flight` frames at once) so that decoding overlaps compute.
/// After the frames: report/ (contact sheet of the reconstruction reprojected on the camera images,
/// index.html), then run.json, written last and atomically.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/scene.h"
#include "obscura/volume/mesh_export.h"
#include "obscura/volume/probabilistic_hull.h"

namespace obscura {

/// Version of the output contract written to run.json.
inline constexpr const char* kOutputContractVersion = "0.3.0";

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
};

struct FrameRecord {
  int frame = 0;
  double read_s = 0, likelihoods_s = 0, hull_s = 0, write_s = 0;
  double seconds() const { return read_s + likelihoods_s + hull_s + write_s; }
  long active_voxels = 0;  // finest-level voxels with a stored posterior (tiles counted fully)
  long occupied_voxels = 0;  // voxels with p >= label_threshold
  long active_tiles = 0;
  long leaf_nodes = 0;
  size_t grid_memory_bytes = 0;
};

/// Per-view reprojection IoU of one frame (report frames only).
struct ReprojectionRecord {
  int frame = 0;
  std::vector<double> iou_per_view;       // in scene camera order
  std::vector<double> coverage_per_view;  // fraction of the reference silhouette covered
};

struct ReconstructSummary {
  FrameRange frames;
  std::string evidence_source;  // "masks" or "background"
  std::vector<FrameRecord> per_frame;  // in frame order
  StageSeconds stages;
  double total_s = 0;
  double per_frame_median_s = 0;  // median over frames of a frame's read+likelihoods+hull+write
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
  nlohmann::json json;  // the run.json document
};

/// Every effective value of `options` as JSON (the run.json "parameters" object).
nlohmann::json ToJson(const ReconstructOptions& options);

/// Runs the reconstruction. `command_line` is stored in run.json ("command_line"). Throws
/// UsageError / InputError on bad options or data before any output is written where it can.
ReconstructSummary RunReconstruction(const Scene& scene, const ReconstructOptions& options,
                                     const std::string& command_line = "");

/// Peak resident set size of this process so far, MiB (getrusage).
double PeakRssMb();

}  // namespace obscura
