// SPDX-License-Identifier: Apache-2.0
/// @file occluder_stage.h
/// @brief Private to the pipeline: the static-occluder part of the frame loop of reconstruct.cc
///        (method part B, docs/reconstruct.md): the persistent OccluderMap, its per-frame update
///        (OccluderIntegrator, eqs. 1-12) and the occlusion input of the next frame's hull
///        (BuildViewOcclusion, Sect. 3.1.6), rebuilt only when the map changed.
///
/// Called from the serial, in-order inference stage only (the map is temporal state), so it
/// needs no locking.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/core/scene.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occluder_volume_sample.h"
#include "obscura/pipeline/reconstruct.h"
#include "obscura/volume/view_occlusion.h"

namespace obscura::pipeline_internal {

struct OccluderFrameUpdate {
  OccluderUpdateSummary summary;
  OccluderVolumeSample volume;  ///< map volumes after this update
  double seconds = 0;           ///< Integrate + volume bookkeeping
};

/// What a map accumulated by this run stores as its provenance (checked when it is continued).
OccluderMapProvenance RunProvenance(const Scene& scene, const ReconstructOccluderOptions& options);

class OccluderStage {
 public:
  /// `map`: a new map, or one loaded with --occluder-map / from a checkpoint. Throws InputError if
  /// it belongs to a rig with another camera count.
  OccluderStage(const Scene& scene, const ReconstructOccluderOptions& options, OccluderMap map,
                const std::string& map_source);

  /// Whether frame t updates the map (t % every == 0: absolute frame numbers).
  bool UpdatesFrame(int frame) const { return frame % options_.every == 0; }
  /// Throws InputError naming `map_source` if a frame of `frames` that would update the map is
  /// already in it (its evidence would count twice).
  void CheckNoOverlap(const FrameRange& frames) const;

  /// The hull's occlusion input from the current map: empty without the prior or while no view
  /// has a reliable occluder (then the hull is the plain eq. 24). Rebuilt only when the map
  /// changed since the last call; *seconds = time spent here.
  const std::vector<ViewOcclusion>& Occlusion(double* seconds);
  /// What the reliable voxels of the current map hide from each view, with or without the prior
  /// (empty while nothing is reliable); the corroboration of the next update uses it.
  const std::vector<ViewOcclusion>& KnownOcclusion(double* seconds);
  /// The hull's per-view, per-pixel miss probabilities (adaptive fusion) for the corroboration
  /// (OccluderIntegrator::SetCorroborationViewMiss), when occluder.corroborate_with_view_miss.
  void SetViewMiss(const std::vector<cv::Mat>& p_view_miss_pixels);

  /// Accumulates frame `frame`: p_dynamic = p(G = 1 | I) (any voxel size), share = per-view
  /// foreground share maps (foreground_share.h).
  OccluderFrameUpdate Update(const openvdb::FloatGrid& p_dynamic, const std::vector<cv::Mat>& share,
                             int frame);

  const OccluderMap& map() const { return map_; }
  /// Non-empty when the map's resolution was coarsened to fit occluder.map.max_map_mb (the
  /// message, also logged as a warning; run.json's occluder.map.resolution_m is the chosen one).
  const std::string& budget_warning() const { return budget_warning_; }
  const ReconstructOccluderOptions& options() const { return options_; }
  /// occluder/occluder.{ot,bt,vdb} under out_dir, atomically; returns the paths.
  std::vector<std::filesystem::path> WriteOutputs(const std::filesystem::path& out_dir) const;

 private:
  const Scene& scene_;
  ReconstructOccluderOptions options_;
  std::string budget_warning_;  // declared before map_: set while map_ is initialised
  OccluderMap map_;
  std::string map_source_;
  OccluderIntegrator integrator_;
  std::vector<ViewOcclusion> occlusion_;
  bool occlusion_stale_ = true;
};

}  // namespace obscura::pipeline_internal
