// SPDX-License-Identifier: Apache-2.0
/// @file stage_occluder.cc
/// @brief Occluder stage of RunReconstruction (stages.h): the per-frame occluder update (method
///        part B, eqs. 1-12; OccluderStage) and the map saved for a checkpoint.
#include "stages.h"

namespace obscura::pipeline_internal {

void UpdateOccluder(RunContext& ctx, FrameWork& w) {
  if (w.update_occluder) {
    const OccluderFrameUpdate u = ctx.occluder->Update(*w.p_dynamic, w.share, w.frame);
    w.record.occluder_s = u.seconds;
    w.record.occluder_updated = true;
    w.record.occluder_voxels_updated = u.summary.voxels_updated;
    w.occluder_update = u.summary;
    w.occluder_volume = u.volume;
    w.share.clear();
  }
  if (ctx.occluder && ctx.IsCheckpoint(w.frame)) {
    const auto t0 = Clock::now();
    w.checkpoint_map = CheckpointMapName(w.frame);
    ctx.occluder->map().Save(ctx.checkpoint_dir / w.checkpoint_map);
    w.checkpoint_s += Since(t0);
  }
}

}  // namespace obscura::pipeline_internal
