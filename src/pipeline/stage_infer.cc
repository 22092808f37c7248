// SPDX-License-Identifier: Apache-2.0
/// @file stage_infer.cc
/// @brief Inference stage of RunReconstruction (stages.h), serial and in frame order: the
///        occluder-aware hull with the map after the previous frame, then the multi-object stage
///        (Algorithm 1); with the prior also the occluder update.
#include <openvdb/tools/Composite.h>

#include "occluder_voxel_prior.h"
#include "stages.h"
#include "unoccluded_views.h"

namespace obscura::pipeline_internal {
namespace {

/// p(G = 1 | I) over every dynamic label, Σ_k p_object_k + p_unknown (the labels are exclusive),
/// with `like`'s transform; the input of the occluder update in multi-object runs.
openvdb::FloatGrid::Ptr SumOfPosteriors(const DynamicFrameGrids& grids, const openvdb::FloatGrid& like) {
  openvdb::FloatGrid::Ptr sum = openvdb::FloatGrid::create(0.0f);
  sum->setTransform(like.transform().copy());
  auto add = [&](const openvdb::FloatGrid::Ptr& g) {
    if (!g) return;
    openvdb::FloatGrid::Ptr copy = g->deepCopy();
    openvdb::tools::compSum(*sum, *copy);
  };
  for (const auto& g : grids.p_object) add(g);
  add(grids.p_unknown);
  return sum;
}

/// The hull with the occluder prior (Sect. 3.1.6), from the map after the previous frame.
void OccluderAwareHull(RunContext& ctx, FrameWork& w) {
  const ReconstructOptions& options = ctx.options;
  double occlusion_s = 0;
  const std::vector<ViewOcclusion>& occlusion = ctx.occluder->Occlusion(&occlusion_s);
  w.record.occlusion_s = occlusion_s;
  for (const ViewOcclusion& v : occlusion) w.record.occluded_views += v.Empty() ? 0 : 1;
  if (occlusion.empty()) {  // nothing reliable yet: the occlusion-free hull is the hull
    w.hull = std::move(*w.free_hull);
    w.free_hull.reset();
    w.hull_done = true;
    w.record.hull_s = w.occlusion_free_hull_s;
    if (!w.keep_for_report) w.evidence.clear();
    return;
  }
  if (w.update_occluder && !ctx.mo_stage) w.occlusion_free_p_object = w.free_hull->p_object;
  w.free_hull.reset();
  for (size_t v = 0; v < ctx.n_views; ++v)  // ε and the map must not forgive the same miss
    ctx.evidence->ExplainKnownOcclusion(static_cast<int>(v), occlusion[v], &w.evidence[v]);
  ComputeHull(ctx, w, occlusion);
  // Sect. 3.1.6 beyond the views' terms: X itself may be a reliable occluder voxel
  // (p(O) p(G | O)), and a view hidden by the occluder does not see X (min_views).
  const auto t_prior = Clock::now();
  ApplyOccluderVoxelPrior(ctx.occluder->map(), options.occluder.prior, options.hull.p_object_prior,
                          options.hull.p_min_stored, w.hull.p_object.get());
  RestrictToUnoccludedViews(ctx.scene.cameras, occlusion, options.hull.min_views, w.hull.p_object.get());
  w.record.hull_s += Since(t_prior) + w.occlusion_free_hull_s;
}

}  // namespace

void InferFrame(RunContext& ctx, FrameWork& w) {
  if (!w.hull_done) OccluderAwareHull(ctx, w);
  w.grids.frame = w.frame;
  w.grids.time_s = w.time_s;
  openvdb::FloatGrid::ConstPtr p_dynamic = w.hull.p_object;
  if (ctx.mo_stage) {
    const auto t0 = Clock::now();
    MultiObjectStageFrame f = ctx.mo_stage->Process(w.frame, w.time_s, w.images, w.log_background, w.hull.p_object);
    w.grids = std::move(f.grids);
    w.grids.frame = w.frame;
    w.grids.time_s = w.time_s;
    w.tracks = std::move(f.tracks);
    w.record.multi_object_s = Since(t0);
    w.log_background.clear();
    if (!w.keep_for_report) w.images.clear();
    // The occluder update sees every dynamic label: p(G) = Σ_k p_k + p_U.
    p_dynamic = SumOfPosteriors(w.grids, *w.hull.p_object);
  } else {
    w.grids.p_object = {w.hull.p_object};
  }
  // The occluder update sees the occlusion-free hull when the prior shaped this one.
  if (w.update_occluder && w.occlusion_free_p_object) p_dynamic = std::move(w.occlusion_free_p_object);
  w.p_dynamic = std::move(p_dynamic);
  // With the prior, the next frame's hull reads the map after this frame: update here.
  if (ctx.occlusion_prior) UpdateOccluder(ctx, w);
  if (ctx.mo_stage && ctx.IsCheckpoint(w.frame)) {
    const auto t0 = Clock::now();
    w.checkpoint_multi_object = CheckpointMultiObjectStateName(w.frame);
    ctx.mo_stage->SaveState(ctx.checkpoint_dir / w.checkpoint_multi_object);
    w.checkpoint_s += Since(t0);
  }
}

}  // namespace obscura::pipeline_internal
