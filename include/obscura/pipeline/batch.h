// SPDX-License-Identifier: Apache-2.0
/// @file batch.h
/// @brief `obscura batch`: `reconstruct` as a restartable offline job (docs/batch.md).
///
/// The job folder holds batch.json: {"version", "parameters" (the result-relevant effective
/// options, the scene file and the frame range: the parameters a checkpoint is resumed under,
/// checkpoint.h), "command_line", "completed"}. RunBatch:
///  1. with no batch.json: writes it (atomically) and starts the job from the first frame;
///  2. with a batch.json whose parameters differ from this call's: UsageError naming the keys
///     (a job folder is one job; a changed option needs another --out);
///  3. with the same parameters: resumes after the last checkpoint (checkpoint/checkpoint.json) if
///     there is one, else starts again from the first frame; a completed job is not run again.
/// Frames stream through RunReconstruction's pipeline (at most max_frames_in_flight in memory);
/// every output and checkpoint file is written through core/atomic_file.h, so a crash at any
/// point (SIGKILL included) leaves either the old or the complete new file, and rerunning the
/// same command gives the outputs of an uninterrupted run.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "obscura/core/scene.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura {

struct BatchSummary {
  /// The job was complete before this call (nothing was run).
  bool already_complete = false;
  /// Resumed after this frame (-1: started from the first frame).
  int resumed_after_frame = -1;
  std::filesystem::path batch_json;
  /// This call's reconstruction (empty when already_complete).
  ReconstructSummary reconstruct;
};

/// The parameters batch.json records for `options` (resume and checkpoint cadence excluded).
nlohmann::json BatchParameters(const Scene& scene, const ReconstructOptions& options);

/// Steps 1-2 of RunBatch for the job file `batch_json`: writes it when missing, UsageError naming
/// the keys when its parameters differ; returns its "completed".
bool OpenBatchJob(const std::filesystem::path& batch_json, const nlohmann::json& parameters,
                  const std::string& command_line);
/// Marks the job complete (atomically), with `extra` keys added to batch.json.
void CompleteBatchJob(const std::filesystem::path& batch_json, const nlohmann::json& parameters,
                      const std::string& command_line, const nlohmann::json& extra);

/// Runs or resumes the job in options.out_dir (options.resume is ignored: decided from the folder).
BatchSummary RunBatch(const Scene& scene, ReconstructOptions options, const std::string& command_line);

}  // namespace obscura
