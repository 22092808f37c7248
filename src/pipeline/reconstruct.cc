// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct.cc
/// @brief RunReconstruction (see reconstruct.h): the named stages of stages.h, one file each,
///        wired into a TBB pipeline of read -> likelihoods (+ hull) -> inference -> occluder update
///        -> write, then occluder/, tracks.csv, the report and run.json (run_json.cc).
#include "obscura/pipeline/reconstruct.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/parallel_pipeline.h>

#include "obscura/core/atomic_file.h"
#include "obscura/core/progress.h"
#include "obscura/report/report.h"  // WriteRunSummary
#include "pipeline_errors.h"
#include "stages.h"

namespace obscura {
namespace {

using pipeline_internal::Clock;
using pipeline_internal::FrameWork;
using pipeline_internal::RunContext;
using pipeline_internal::Since;

void LogRunStart(const RunContext& ctx) {
  spdlog::info("reconstruct: {} frames {}..{}, {} views, silhouettes from {}, {} hull, {:.3f} m voxels, occluder {}{}{}",
               ctx.run_count, ctx.run_frames.first, ctx.run_frames.last, ctx.n_views, ctx.summary.evidence_source,
               ctx.options.hull.dense ? "dense" : "sparse", ctx.scene.volume.voxel_size_m,
               ctx.occluder_on ? (ctx.occlusion_prior ? "on" : "on (no prior)") : "off",
               ctx.multi_object ? ", multi-object" : "",
               ctx.resumed ? ", resumed after frame " + std::to_string(ctx.resumed->last_frame) : std::string());
}

/// The frame loop: the stages of stages.h as the filters of one TBB pipeline.
void RunFrameLoop(RunContext& ctx) {
  ProgressBar progress("reconstruct", ctx.run_count);
  int next_frame = ctx.run_frames.first;
  const auto t_loop = Clock::now();
  using Work = std::shared_ptr<FrameWork>;
  // An exception in a filter must not cancel the frames in flight (their nested parallel loops
  // would stop half done): it is held until the pipeline drains, then rethrown.
  pipeline_internal::PipelineErrors errors;
  if (ctx.run_count > 0)
    tbb::parallel_pipeline(
        static_cast<size_t>(ctx.options.max_frames_in_flight),
        // 1. read (serial, in frame order).
        tbb::make_filter<void, Work>(tbb::filter_mode::serial_in_order,
                                     errors.Source([&](tbb::flow_control& fc) -> Work {
                                       if (next_frame > ctx.run_frames.last) {
                                         fc.stop();
                                         return nullptr;
                                       }
                                       return pipeline_internal::ReadFrame(ctx, next_frame++);
                                     })) &
            // 2. likelihoods (parallel), the hull too when it needs no temporal state.
            tbb::make_filter<Work, Work>(tbb::filter_mode::parallel,
                                         errors.Stage<Work>([&](Work w) {
                                           pipeline_internal::ComputeLikelihoods(ctx, *w);
                                           return w;
                                         })) &
            // 3a. inference (serial, in frame order); with the prior also the occluder update.
            tbb::make_filter<Work, Work>(tbb::filter_mode::serial_in_order,
                                         errors.Stage<Work>([&](Work w) {
                                           pipeline_internal::InferFrame(ctx, *w);
                                           return w;
                                         })) &
            // 3b. occluder update (serial, in frame order). Without the prior no frame's hull
            //     reads the map, so frame t's update overlaps frame t + 1's inference (3a).
            tbb::make_filter<Work, Work>(tbb::filter_mode::serial_in_order,
                                         errors.Stage<Work>([&](Work w) {
                                           if (!ctx.occlusion_prior) pipeline_internal::UpdateOccluder(ctx, *w);
                                           w->p_dynamic.reset();
                                           return w;
                                         })) &
            // 4. write (serial, in frame order).
            tbb::make_filter<Work, void>(tbb::filter_mode::serial_in_order, errors.Stage<Work>([&](Work w) {
              pipeline_internal::WriteFrame(ctx, w);
              progress.Tick();
            })));
  errors.RethrowIfAny();
  ctx.loop_s = Since(t_loop);
  progress.Finish();
}

}  // namespace

double PeakRssMb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: KiB
}

ReconstructSummary RunReconstruction(const Scene& scene, const ReconstructOptions& options,
                                     const std::string& command_line) {
  RunContext ctx(scene);
  ctx.t_start = Clock::now();
  ctx.command_line = command_line;
  // Prepare / resume, then the frames, then the outputs of the whole run (stages.h).
  pipeline_internal::PrepareRun(ctx, options);
  pipeline_internal::LoadModels(ctx);
  pipeline_internal::OpenInputs(ctx);
  LogRunStart(ctx);
  RunFrameLoop(ctx);
  pipeline_internal::WriteRunOutputs(ctx);
  pipeline_internal::SummarizeFrames(ctx);
  pipeline_internal::WriteRunReport(ctx);
  ctx.summary.total_s = Since(ctx.t_start);
  ctx.summary.peak_rss_mb = PeakRssMb();
  // run.json, written last and atomically (outputs.md).
  nlohmann::json j = pipeline_internal::BuildRunJson(ctx);
  if (ctx.options.report) WriteRunSummary(ctx.options.out_dir / "report", j);  // the report's summary section
  ctx.summary.run_json = ctx.options.out_dir / "run.json";
  WriteTextFileAtomically(ctx.summary.run_json, j.dump(2) + "\n");
  ctx.summary.json = std::move(j);
  return std::move(ctx.summary);
}

}  // namespace obscura
