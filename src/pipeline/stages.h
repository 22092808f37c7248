// SPDX-License-Identifier: Apache-2.0
/// @file stages.h
/// @brief Private to the pipeline: the named stages of RunReconstruction (reconstruct.cc), one
///        file each (stage_<name>.cc), over one RunContext (run_context.h).
///
/// Before the frames: PrepareRun (options, --resume, occluder map, output folders), LoadModels
/// (background and colour models, multi-object stage), OpenInputs (frame sources, report frames,
/// what a resumed run carries over).
/// Per frame, in the TBB pipeline (docs/reconstruct.md):
///  1. ReadFrame          serial, in order: images and masks;
///  2. ComputeLikelihoods parallel: evidence maps, log L_∅, foreground shares; the hull too when
///                        it needs no temporal state;
///  3a. InferFrame        serial, in order: occluder-aware hull, multi-object stage (Algorithm 1);
///  3b. UpdateOccluder    the occluder update (eqs. 1-12); in 3a's stage with the prior, its own
///                        serial stage otherwise;
///  4. WriteFrame         serial, in order: dynamic.vdb (+ meshes), records, checkpoint commit.
/// After the frames: WriteRunOutputs (occluder/, tracks.csv), SummarizeFrames, WriteRunReport
/// (report/), then BuildRunJson (run_json.cc), written last.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "run_context.h"

namespace obscura::pipeline_internal {

// Prepare / resume (stage_prepare.cc).
/// Effective options, their checks (UsageError / InputError before any output), the resumed
/// checkpoint, the occluder map (new, --occluder-map or the checkpoint's), the output folders.
void PrepareRun(RunContext& ctx, const ReconstructOptions& options_in);
/// Background models (learned or loaded), the view-miss estimate, the multi-object stage (and its
/// checkpointed state on --resume). Sets summary.stages.models.
void LoadModels(RunContext& ctx);
/// Frame sources, report frames, and the tracks and occluder volume series up to the checkpoint.
void OpenInputs(RunContext& ctx);

// Frame stages.
/// 1. read (stage_read.cc): the next frame's images (and masks).
std::shared_ptr<FrameWork> ReadFrame(const RunContext& ctx, int frame);
/// 2. likelihoods (stage_likelihoods.cc), thread-safe across frames.
void ComputeLikelihoods(const RunContext& ctx, FrameWork& w);
/// The probabilistic hull of eq. (24), with the given per-view occlusion (empty: none).
void ComputeHull(const RunContext& ctx, FrameWork& w, const std::vector<ViewOcclusion>& occlusion);
/// 3a. inference (stage_infer.cc).
void InferFrame(RunContext& ctx, FrameWork& w);
/// 3b. occluder update (stage_occluder.cc): Algorithm 1's occluder update of one frame, then the
/// map after it for a checkpoint that is committed once the frame is on disk.
void UpdateOccluder(RunContext& ctx, FrameWork& w);
/// 4. write (stage_write.cc).
void WriteFrame(RunContext& ctx, const std::shared_ptr<FrameWork>& w);

// After the frames.
/// occluder/occluder.{ot,bt,vdb} and tracks.csv (stage_write.cc).
void WriteRunOutputs(RunContext& ctx);
/// Stage seconds, per-frame median, throughput, colour-gain warnings (stage_write.cc).
void SummarizeFrames(RunContext& ctx);
/// report/ and run.json's "reprojection" (stage_report.cc).
void WriteRunReport(RunContext& ctx);
/// The run.json document (run_json.cc).
nlohmann::json BuildRunJson(const RunContext& ctx);

}  // namespace obscura::pipeline_internal
