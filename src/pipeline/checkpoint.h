// SPDX-License-Identifier: Apache-2.0
/// @file checkpoint.h
/// @brief Private to the pipeline: checkpoint/ of `obscura reconstruct` (--checkpoint-every,
///        --resume; docs/reconstruct.md).
///
/// checkpoint/checkpoint.json: {"version", "last_frame" (every frame <= it is written),
/// "options_hash" (FNV-1a 64 of the result-relevant parameters), "parameters" (those parameters,
/// to name what differs), "occluder_map" (file name in checkpoint/ of the map after last_frame, or
/// empty), "occluder_volume" (the volume series so far), "multi_object_state" (folder name in
/// checkpoint/ of the tracker state after last_frame, MultiObjectStage::SaveState, or empty)}. The
/// map file and the state folder are written first under frame-stamped names, then checkpoint.json
/// (atomically), then older map files and state folders are removed: a crash at any point leaves a
/// consistent checkpoint behind.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/scene.h"
#include "obscura/occluder/occluder_volume_sample.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura::pipeline_internal {

struct Checkpoint {
  int last_frame = -1;
  std::string options_hash;
  nlohmann::json parameters;
  std::string occluder_map;  ///< file name inside the checkpoint folder; empty without occluder
  std::vector<OccluderVolumeSample> occluder_volume;
  std::string multi_object_state;  ///< folder name inside the checkpoint folder; empty without --multi-object
};

/// The parameters a resumed run must share with the checkpointed one: every option that can change
/// a result (not resume, frames in flight, report or checkpoint cadence), plus the scene file and
/// the effective frame range.
nlohmann::json ResumeRelevantParameters(const ReconstructOptions& options, const Scene& scene,
                                        const FrameRange& frames);
/// FNV-1a 64 of the canonical dump of `parameters`, as 16 hex digits.
std::string OptionsHash(const nlohmann::json& parameters);
/// The dotted paths of the leaves whose values differ (or exist in one only), for the error message.
std::string DifferingKeys(const nlohmann::json& a, const nlohmann::json& b);

/// Map file name of the checkpoint after `frame`.
std::string CheckpointMapName(int frame);
/// Multi-object state folder name of the checkpoint after `frame`.
std::string CheckpointMultiObjectStateName(int frame);
/// Writes dir/checkpoint.json atomically and removes dir/occluder_<frame>.ot and
/// dir/multiobject_<frame> folders of frames before c.last_frame (later ones may already exist).
void WriteCheckpoint(const std::filesystem::path& dir, const Checkpoint& c);
/// Reads dir/checkpoint.json; nullopt if it does not exist; InputError naming the file if corrupt.
std::optional<Checkpoint> ReadCheckpoint(const std::filesystem::path& dir);
/// Whether this run (its resume `parameters`, their `options_hash`, its `frames`) may resume from
/// `c`, read from `dir`: InputError naming checkpoint.json for a checkpoint of another run (another
/// scene or output folder) or a last_frame outside the frames; UsageError when only options differ.
void CheckResumable(const Checkpoint& c, const nlohmann::json& parameters, const std::string& options_hash,
                    const FrameRange& frames, const std::filesystem::path& dir);

}  // namespace obscura::pipeline_internal
