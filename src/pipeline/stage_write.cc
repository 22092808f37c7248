// SPDX-License-Identifier: Apache-2.0
/// @file stage_write.cc
/// @brief Write stage of RunReconstruction (stages.h), serial and in frame order: dynamic.vdb
///        (+ meshes), the frame's records, the checkpoint commit; after the frames occluder/,
///        tracks.csv and the per-run figures of the summary.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "obscura/core/test_kill_point.h"
#include "obscura/volume/label_grid.h"
#include "obscura/volume/mesh_export.h"
#include "stages.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;
namespace {

std::string FrameDirName(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", frame);
  return buf;
}

/// Every frame <= w.frame is on disk now: commit the checkpoint.
void CommitCheckpoint(RunContext& ctx, const FrameWork& w) {
  const auto tc = Clock::now();
  TestKillPoint("checkpoint");  // crash-safety tests only
  if (ctx.mo_stage) multiobject::WriteTracksCsv(ctx.options.out_dir / "tracks.csv", ctx.tracks);
  Checkpoint c;
  c.last_frame = w.frame;
  c.options_hash = ctx.options_hash;
  c.parameters = ctx.resume_parameters;
  c.occluder_map = w.checkpoint_map;
  c.multi_object_state = w.checkpoint_multi_object;
  c.occluder_volume = ctx.occluder_volume;
  WriteCheckpoint(ctx.checkpoint_dir, c);
  ctx.summary.stages.checkpoint += w.checkpoint_s + Since(tc);
}

}  // namespace

void WriteFrame(RunContext& ctx, const std::shared_ptr<FrameWork>& w) {
  const ReconstructOptions& options = ctx.options;
  const auto t0 = Clock::now();
  const fs::path dir = options.out_dir / "frames" / FrameDirName(w->frame);
  DynamicFrameGrids& grids = w->grids;
  // One label (part A): no unidentified label U, so p_unknown is written empty.
  if (!grids.label) {
    std::vector<openvdb::FloatGrid::ConstPtr> objects(grids.p_object.begin(), grids.p_object.end());
    grids.label = BuildLabelGrid(objects, grids.p_unknown, options.label_threshold);
  }
  WriteDynamicVdb(dir / "dynamic.vdb", grids, ctx.scene.volume.voxel_size_m);
  if (ctx.scene3d) ctx.scene3d->AddFrame(w->frame, *grids.label);
  if (options.meshes)
    for (size_t k = 0; k < grids.p_object.size(); ++k)
      if (grids.p_object[k])
        WriteIsoSurfacePly(dir / ("object_" + std::to_string(k + 1) + ".ply"), *grids.p_object[k], options.mesh);
  TestKillPoint("frame_written");  // crash-safety tests only
  FrameRecord& r = w->record;
  r.write_s = Since(t0);
  r.active_voxels = w->hull.stats.active_voxels;
  r.active_tiles = w->hull.stats.active_tiles;
  r.leaf_nodes = w->hull.stats.leaf_nodes;
  r.grid_memory_bytes = w->hull.stats.memory_bytes;
  r.occupied_voxels = static_cast<long>(grids.label->activeVoxelCount());
  r.labels = static_cast<int>(grids.p_object.size());
  ctx.records.push_back(r);
  ctx.tracks.insert(ctx.tracks.end(), w->tracks.begin(), w->tracks.end());
  if (w->occluder_volume) {
    ctx.occluder_volume.push_back(*w->occluder_volume);
    ctx.occluder_updates.push_back(w->occluder_update);
  }
  if (ctx.IsCheckpoint(w->frame)) CommitCheckpoint(ctx, *w);
  if (w->keep_for_report) ctx.kept.push_back(w);
  else w->hull = HullResult{};
}

void WriteRunOutputs(RunContext& ctx) {
  // occluder/occluder.{ot,bt,vdb}: the map after the last frame (atomically).
  if (ctx.occluder) {
    const auto t0 = Clock::now();
    ctx.summary.occluder_files = ctx.occluder->WriteOutputs(ctx.options.out_dir);
    ctx.summary.stages.occluder_output = Since(t0);
  }
  if (ctx.mo_stage) {
    ctx.summary.tracks_csv = ctx.options.out_dir / "tracks.csv";
    multiobject::WriteTracksCsv(ctx.summary.tracks_csv, ctx.tracks);
  }
}

void SummarizeFrames(RunContext& ctx) {
  ReconstructSummary& summary = ctx.summary;
  summary.per_frame = ctx.records;
  std::vector<double> seconds;
  for (const auto& r : ctx.records) {
    summary.stages.read += r.read_s;
    summary.stages.likelihoods += r.likelihoods_s;
    summary.stages.hull += r.hull_s;
    summary.stages.write += r.write_s;
    summary.stages.occlusion += r.occlusion_s;
    summary.stages.occluder += r.occluder_s;
    summary.stages.multi_object += r.multi_object_s;
    seconds.push_back(r.seconds());
  }
  summary.per_frame_median_s = Median(seconds);
  summary.frames_per_s = ctx.loop_s > 0 ? ctx.records.size() / ctx.loop_s : 0;
  const std::vector<GainStats>& gains = ctx.evidence->Gains();
  for (size_t c = 0; c < gains.size() && !ctx.use_masks && ctx.options.evidence.compensation.enabled; ++c) {
    const GainStats& g = gains[c];
    if (g.frames > 0 && g.frames_valid < g.frames) {
      const std::string w = "camera '" + ctx.scene.cameras[c].name + "': colour gain not trusted in " +
                            std::to_string(g.frames - g.frames_valid) + " of " + std::to_string(g.frames) +
                            " frames (identity gain used)";
      spdlog::warn("{}", w);
      summary.warnings.push_back(w);
    }
  }
}

}  // namespace obscura::pipeline_internal
