// SPDX-License-Identifier: Apache-2.0
/// @file stage_read.cc
/// @brief Read stage of RunReconstruction (stages.h): one frame's images and masks.
#include <tbb/parallel_for.h>

#include "stages.h"

namespace obscura::pipeline_internal {

std::shared_ptr<FrameWork> ReadFrame(const RunContext& ctx, int frame) {
  auto w = std::make_shared<FrameWork>();
  w->frame = frame;
  w->time_s = ctx.scene.TimeOfFrame(w->frame);
  w->record.frame = w->frame;
  w->keep_for_report = std::binary_search(ctx.report_frames.begin(), ctx.report_frames.end(), w->frame);
  w->update_occluder = ctx.occluder && ctx.occluder->UpdatesFrame(w->frame);
  const auto t0 = Clock::now();
  const size_t n_views = ctx.n_views;
  w->inputs.resize(n_views);
  if (w->keep_for_report || !ctx.use_masks || ctx.multi_object) w->images.resize(n_views);
  // Image patterns decode in parallel; a video stream serializes inside FrameSource.
  tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
    const int c = static_cast<int>(v);
    if (!w->images.empty()) w->images[v] = ctx.color_frames->Read(c, w->frame);
    w->inputs[v] = ctx.use_masks ? ctx.mask_frames->Read(c, w->frame) : w->images[v];
  });
  w->record.read_s = Since(t0);
  return w;
}

}  // namespace obscura::pipeline_internal
