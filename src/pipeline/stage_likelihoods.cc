// SPDX-License-Identifier: Apache-2.0
/// @file stage_likelihoods.cc
/// @brief Likelihood stage of RunReconstruction (stages.h): per-view evidence maps, log L_∅
///        (multi-object), foreground shares (occluder update frames), and the hull of eq. (24)
///        when it needs no temporal state.
#include <tbb/parallel_for.h>

#include "obscura/occluder/foreground_share.h"
#include "stages.h"

namespace obscura::pipeline_internal {

void ComputeHull(const RunContext& ctx, FrameWork& w, const std::vector<ViewOcclusion>& occlusion) {
  const Scene& scene = ctx.scene;
  const auto t0 = Clock::now();
  // Eq. (24): logit p(G=1|I) = logit p(G=1) + Σ_i evidence_i(x_i), coarse-to-fine; with known
  // occluders each view's term is the Sect. 3.1.6 mixture behind them.
  w.hull = occlusion.empty()
               ? ComputeProbabilisticHull(scene.cameras, w.evidence, scene.volume, ctx.options.hull)
               : ComputeProbabilisticHull(scene.cameras, w.evidence, scene.volume, ctx.options.hull, occlusion);
  w.hull_done = true;
  w.record.hull_s = Since(t0);
  if (!w.keep_for_report) w.evidence.clear();
}

void ComputeLikelihoods(const RunContext& ctx, FrameWork& w) {
  const ReconstructOptions& options = ctx.options;
  ViewEvidence& evidence = *ctx.evidence;
  const bool multi_object = ctx.multi_object;
  const auto t0 = Clock::now();
  const size_t n_views = ctx.n_views;
  w.evidence.resize(n_views);
  if (multi_object) w.log_background.resize(n_views);
  if (w.update_occluder) w.share.resize(n_views);
  tbb::parallel_for(size_t(0), n_views, [&](size_t v) {
    const int c = static_cast<int>(v);
    w.evidence[v] = multi_object ? evidence.ComputeWithBackground(c, w.inputs[v], w.images[v], &w.log_background[v])
                                 : evidence.Compute(c, w.inputs[v]);
    // m = L_1 / (L_0 + L_1) of the occluder model (foreground_share.h).
    if (w.update_occluder)
      w.share[v] = ctx.use_masks ? ForegroundShareFromMask(w.inputs[v])
                                 : ForegroundShareFromEvidence(evidence.IndependentEvidence(c, w.evidence[v]),
                                                               options.evidence.sensor.p_detect);
  });
  if (!w.keep_for_report) w.inputs.clear();
  if (!w.keep_for_report && !multi_object) w.images.clear();
  w.record.likelihoods_s = Since(t0);
  if (ctx.hull_in_parallel) {
    ComputeHull(ctx, w, {});
  } else {
    const auto th = Clock::now();
    w.free_hull = ComputeProbabilisticHull(ctx.scene.cameras, w.evidence, ctx.scene.volume, options.hull);
    w.occlusion_free_hull_s = Since(th);
  }
}

}  // namespace obscura::pipeline_internal
