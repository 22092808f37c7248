// SPDX-License-Identifier: Apache-2.0
/// @file evaluate.h
/// @brief `obscura eval`: scores a result folder (shared/spec/outputs.md) against a dataset's gt/.
///
/// Inputs: <dataset>/scene.yaml (volume, cameras, frame range), gt/occupancy/NNNNNN.vdb (`label`),
/// gt/occluder.vdb (`occluder`), optional gt/objects.json (true positions); the result's
/// frames/NNNNNN/dynamic.vdb (`label`), occluder/occluder.vdb (`p_occluder`, `reliability`) and
/// optional tracks.csv. Every voxel count is made on the gt lattice inside the scene volume
/// (only the part of a true object inside the volume counts); a result at another voxel size is
/// sampled at gt voxel centres (nearest, lattice.h). Tiles count as the voxels they cover.
///
/// Metrics (docs/eval.md has the exact definitions):
/// - foreground_iou: label-agnostic IoU of {predicted label != 0} and {true label > 0}, pooled over
///   frames (sum of intersections / sum of unions); per frame in the CSV.
/// - Predicted labels k >= 1 are matched one-to-one to true labels by maximum total overlap over
///   the whole sequence (Hungarian, label_matching.h). U (-1) is never matched.
/// - object_iou: mean over matched true objects of their pooled IoU with the matched label.
/// - label_precision: fraction of predicted foreground voxels whose label is matched to the true
///   label at that voxel (U, unmatched labels and voxels off every object count as wrong).
/// - ghost_m3_per_frame: mean over frames of the predicted foreground volume farther than
///   ghost_distance_m (10 cm) from every true object voxel.
/// - track_error_mm: mean ground-plane distance between tracks.csv positions of matched labels
///   (rows with state "lost" skipped) and the true positions (objects.json, else voxel centroids).
/// - id_switches: changes of identity of the per-frame matchings (CountIdSwitches).
/// - label_accuracy_on_objects: label_precision restricted to predicted voxels on a true object.
/// - discovery (with tracks.csv): per true object its entry episodes, the frames from wholly
///   entering to its label, the labels it had, whether re-entry kept it; spurious label lifetimes
///   (discovery_score.h).
/// - occluded_recall / occluded_recall_2: recall on the true voxels that a static occluder hides
///   from >= 1 / >= 2 views (occluded_recall.h; needs gt/silhouettes and gt/masks).
/// - occluder.raw / occluder.reliable: precision and recall (occluder_score.h) against the
///   revealed true occluder (revealed_occluder.h).
/// - occluder.concavity: how much of the revealed free space inside the true occluders' bounding
///   boxes (an arch's passage, under a bench) the map calls occluder (occluder_concavity.h).
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/scene.h"
#include "obscura/eval/discovery_score.h"
#include "obscura/eval/occluded_recall.h"
#include "obscura/eval/occluder_concavity.h"
#include "obscura/eval/occluder_score.h"

namespace obscura::eval {

struct EvalOptions {
  /// Predicted foreground farther than this from every true object voxel is ghost volume, metres.
  double ghost_distance_m = 0.10;
  /// Thresholds of the raw (p_occluder > 0.5) and reliable (and reliability > 0.8) occluder.
  OccluderThresholds occluder;
  /// Frames to score (inclusive); unset: the scene's frame_range.
  std::optional<FrameRange> frames;
  /// Score the occluder map (needs gt/occluder.vdb and occluder/occluder.vdb).
  bool score_occluder = true;
  /// Score occluded_recall / occluded_recall_2 when gt/silhouettes and gt/masks exist (then every
  /// scored frame and camera needs both).
  bool score_occluded = true;
  /// Use TBB over frames and occluder voxels; the numbers do not depend on it.
  bool threaded = true;
  bool Check(std::string* error) const;
};

/// One true object over the sequence.
struct ObjectScore {
  int truth_label = 0;
  std::optional<int> predicted_label;  // the matched predicted label
  std::int64_t true_voxels = 0;        // summed over frames
  std::int64_t predicted_voxels = 0;   // of the matched label, summed over frames
  std::int64_t intersection_voxels = 0;
  std::optional<double> iou;           // pooled over frames; set when matched
  std::optional<double> track_error_mm;
  int track_samples = 0;
};

struct FrameScore {
  int frame = 0;
  std::optional<double> foreground_iou;   // unset when both are empty
  std::optional<double> label_precision;  // unset when nothing is predicted
  double true_m3 = 0, predicted_m3 = 0, unknown_m3 = 0, ghost_m3 = 0;
  int id_switches = 0;
  std::map<int, double> object_iou;      // true label -> IoU with its matched label (when either is non-empty)
  std::map<int, double> track_error_mm;  // true label -> error of this frame's track row
};

struct EvalSummary {
  std::string dataset;     // scene.yaml
  std::string result_dir;
  FrameRange frames;
  double truth_voxel_size_m = 0;
  double result_voxel_size_m = 0;
  bool resampled = false;  // result sampled at gt voxel centres
  std::optional<double> foreground_iou;
  std::optional<double> object_iou;
  std::optional<double> label_precision;
  /// Correctly labelled / predicted foreground voxels that lie on a true object: the labels'
  /// accuracy where the geometry is right (label_precision also counts the hull's surplus).
  std::optional<double> label_accuracy_on_objects;
  double ghost_m3_per_frame = 0;
  std::optional<double> track_error_mm;
  int track_samples = 0;
  std::string track_truth;  // "objects.json", "occupancy_centroid"; empty without tracks.csv
  int id_switches = 0;
  int objects_true = 0, objects_matched = 0;
  std::vector<ObjectScore> objects;
  std::vector<int> unmatched_predicted_labels;
  std::int64_t predicted_voxels_outside_volume = 0;  // not scored
  std::optional<OccluderScore> occluder;
  /// Voxels hidden by static occluders and how many of them are predicted (occluded_recall.h);
  /// unset without gt/silhouettes and gt/masks.
  std::optional<OccludedRecallCounts> occluded;
  std::optional<ConcavityScore> occluder_concavity;
  std::optional<DiscoveryScore> discovery;  // with tracks.csv (a multi-object run)  // free space inside the true occluders' boxes
  std::vector<FrameScore> per_frame;
  std::vector<std::string> warnings;
  double seconds = 0;
};

/// Scores `result_dir` against the ground truth of `dataset` (its folder or its scene.yaml).
/// Throws InputError naming the file if any needed file is missing or malformed (before any
/// work for the files it can check up front), UsageError if the options are invalid.
EvalSummary EvaluateResult(const std::filesystem::path& dataset, const std::filesystem::path& result_dir,
                           const EvalOptions& options = {});

nlohmann::json ToJson(const EvalSummary& summary);
std::string ToText(const EvalSummary& summary);
/// Per-frame table: frame, foreground_iou, label_precision, true_m3, predicted_m3, unknown_m3,
/// ghost_m3, id_switches, then iou_<t> and track_error_mm_<t> per true label t (empty = n/a).
std::string PerFrameCsv(const EvalSummary& summary);

}  // namespace obscura::eval
