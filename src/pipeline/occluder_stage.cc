// SPDX-License-Identifier: Apache-2.0
/// @file occluder_stage.cc
/// @brief The occluder part of the frame loop (see occluder_stage.h).
#include "occluder_stage.h"

#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "obscura/core/error.h"
#include "obscura/occluder/occluder_export.h"
#include "obscura/occluder/occlusion_prior.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// FNV-1a 64 of the camera names and calibrations (9 significant digits: a re-written
/// calibration of the same rig matches).
uint64_t RigFingerprint(const std::vector<Camera>& cameras) {
  uint64_t h = 1469598103934665603ull;
  auto add = [&](const std::string& text) {
    for (unsigned char c : text) {
      h ^= c;
      h *= 1099511628211ull;
    }
  };
  char buf[32];
  for (const Camera& c : cameras) {
    add(c.name + "|");
    for (int i = 0; i < 9; ++i) std::snprintf(buf, sizeof(buf), "%.9g,", c.K(i / 3, i % 3)), add(buf);
    for (int i = 0; i < 9; ++i) std::snprintf(buf, sizeof(buf), "%.9g,", c.cam_from_world_R(i / 3, i % 3)), add(buf);
    for (int i = 0; i < 3; ++i) std::snprintf(buf, sizeof(buf), "%.9g,", c.cam_from_world_t[i]), add(buf);
  }
  return h;
}

}  // namespace

OccluderMapProvenance RunProvenance(const Scene& scene, const ReconstructOccluderOptions& options) {
  OccluderMapProvenance p;
  p.known = true;
  p.p_dynamic_min = options.integrator.p_dynamic_min;
  p.min_views = options.integrator.min_views;
  p.corroborate = options.integrator.corroborate;
  p.p_view_miss = options.integrator.p_view_miss;
  p.volume_min_m = scene.volume.min_m;
  p.volume_max_m = scene.volume.max_m;
  p.rig_fingerprint = RigFingerprint(scene.cameras);
  return p;
}

namespace {

/// A continued (or resumed) map must come from this rig, volume and integrator, at the resolution
/// a new map of this run would have: else its evidence does not add up with this run's.
OccluderMap CheckedMap(OccluderMap map, const Scene& scene, const ReconstructOccluderOptions& options,
                       const std::string& source) {
  if (map.num_views() != static_cast<int>(scene.cameras.size()))
    throw InputError(source + ": occluder map of a rig with " + std::to_string(map.num_views()) +
                     " cameras, but " + scene.scene_file.string() + " has " +
                     std::to_string(scene.cameras.size()));
  if (map.frames().empty() && map.NumVoxels() == 0) return map;  // a new map
  const OccluderMapProvenance run = RunProvenance(scene, options);
  const std::string differences = map.provenance().Differences(run);
  if (!differences.empty())
    throw InputError(source + ": occluder map written by another run: " + differences +
                     " (continue it with the same scene and occluder options, or start a new map)");
  const double expected = BudgetedResolution(scene.volume, options.map.resolution_m, options.map.max_map_mb);
  if (std::abs(map.resolution_m() - expected) > 1e-12 * expected)
    throw InputError(source + ": occluder map of resolution " + std::to_string(map.resolution_m()) +
                     " m, but this run's occluder resolution is " + std::to_string(expected) +
                     " m (--occluder-resolution " + std::to_string(options.map.resolution_m) +
                     "): continue with --occluder-resolution " + std::to_string(map.resolution_m()));
  if (!map.provenance().known) map.SetProvenance(run);
  return map;
}

/// A map without accumulated state whose worst case (every lattice voxel a leaf) exceeds the
/// budget occluder.map.max_map_mb is replaced by an empty one at the coarsest-needed power-of-two
/// multiple of its resolution (BudgetedResolution). A map with frames keeps its resolution.
OccluderMap BudgetedMap(OccluderMap map, const Scene& scene, double max_map_mb, std::string* warning) {
  if (!map.frames().empty() || map.NumVoxels() > 0) return map;
  const double res = BudgetedResolution(scene.volume, map.resolution_m(), max_map_mb);
  if (res == map.resolution_m()) return map;
  VolumeSpec lattice = scene.volume;
  lattice.voxel_size_m = map.resolution_m();
  const double worst_mb = static_cast<double>(lattice.VoxelCount()) * OccluderMap::kBytesPerVoxel / (1024.0 * 1024.0);
  *warning = "occluder resolution coarsened from " + std::to_string(map.resolution_m()) + " m to " +
             std::to_string(res) + " m: the map over " + std::to_string(lattice.VoxelCount()) +
             " lattice voxels could need " + std::to_string(static_cast<long>(worst_mb)) +
             " MB, over occluder.map.max_map_mb = " + std::to_string(static_cast<long>(max_map_mb)) +
             " (raise it, or 0 for no budget)";
  spdlog::warn("{}", *warning);
  OccluderMapOptions options = map.options();
  options.resolution_m = res;
  return OccluderMap(options, map.num_views());
}
}  // namespace

OccluderStage::OccluderStage(const Scene& scene, const ReconstructOccluderOptions& options, OccluderMap map,
                             const std::string& map_source)
    : scene_(scene),
      options_(options),
      map_(BudgetedMap(CheckedMap(std::move(map), scene, options, map_source), scene, options.map.max_map_mb,
                       &budget_warning_)),
      map_source_(map_source),
      // The occluder lattice is the reconstruction volume at the map's own resolution.
      integrator_(scene.cameras, scene.volume, map_.resolution_m(), options.integrator) {
  if (!map_.provenance().known) map_.SetProvenance(RunProvenance(scene, options));
  // One tree walk now; afterwards each update counts the volume changes of the voxels it touches
  // (a full walk per frame cost 0.3-0.6 s on plaza).
  map_.TrackVolumes(options_.thresholds);
}

void OccluderStage::CheckNoOverlap(const FrameRange& frames) const {
  for (int t = frames.first; t <= frames.last; ++t)
    if (UpdatesFrame(t) && map_.HasFrame(t))
      throw InputError(map_source_ + ": frame " + std::to_string(t) +
                       " is already accumulated in this occluder map (its evidence would count twice); "
                       "continue with frames after " + std::to_string(map_.frames().back()));
}

const std::vector<ViewOcclusion>& OccluderStage::KnownOcclusion(double* seconds) {
  const auto t0 = Clock::now();
  if (occlusion_stale_) {
    // Nothing reliable yet: no entry (the hull is then the plain eq. 24, identical and cheaper).
    occlusion_.clear();
    // The tracked count (p > thresholds.p, R > thresholds.R) bounds the prior's set when the
    // prior's thresholds are not lower; otherwise build whenever anything is occupied.
    const OccluderVolumeCounts counts = *map_.TrackedVolumes();
    const bool bounded = options_.prior.reliability_min >= options_.thresholds.reliability_min &&
                         options_.prior.p_occluder_min >= options_.thresholds.p_threshold;
    if ((bounded ? counts.reliable : counts.occupied) > 0) {
      occlusion_ = BuildViewOcclusion(map_, scene_.cameras, options_.prior);
      bool any = false;
      for (const ViewOcclusion& v : occlusion_) any = any || !v.Empty();
      if (!any) occlusion_.clear();
    }
    occlusion_stale_ = false;
  }
  *seconds = Since(t0);
  return occlusion_;
}

const std::vector<ViewOcclusion>& OccluderStage::Occlusion(double* seconds) {
  static const std::vector<ViewOcclusion> kNone;
  if (!options_.use_prior) {
    *seconds = 0;
    return kNone;
  }
  return KnownOcclusion(seconds);
}

void OccluderStage::SetViewMiss(const std::vector<cv::Mat>& p_view_miss_pixels) {
  if (options_.corroborate_with_view_miss) integrator_.SetCorroborationViewMiss(p_view_miss_pixels);
}

OccluderFrameUpdate OccluderStage::Update(const openvdb::FloatGrid& p_dynamic, const std::vector<cv::Mat>& share,
                                          int frame) {
  const auto t0 = Clock::now();
  OccluderFrameUpdate u;
  // The corroboration of the viewing-line modes knows what the map before this frame explains:
  // a view hidden by a reliable occluder does not contradict a dynamic cell behind it.
  if (options_.corroborate_with_map) {
    double occlusion_s = 0;
    integrator_.SetCorroborationOcclusion(KnownOcclusion(&occlusion_s));
  }
  // Eqs. (1)-(11) in log-odds, reliability state of eq. (12), summed into the map.
  u.summary = integrator_.Integrate(p_dynamic, share, frame, &map_);
  occlusion_stale_ = true;
  const OccluderVolumeCounts counts = *map_.TrackedVolumes();
  const double voxel_m3 = std::pow(map_.resolution_m(), 3);
  u.volume.frame = frame;
  u.volume.volume_m3 = static_cast<double>(counts.occupied) * voxel_m3;
  u.volume.reliable_volume_m3 = static_cast<double>(counts.reliable) * voxel_m3;
  u.seconds = Since(t0);
  return u;
}

std::vector<fs::path> OccluderStage::WriteOutputs(const fs::path& out_dir) const {
  const fs::path dir = out_dir / "occluder";
  std::vector<fs::path> files{dir / "occluder.ot", dir / "occluder.bt", dir / "occluder.vdb"};
  OccluderExportOptions exports;
  exports.thresholds = options_.thresholds;
  map_.Save(files[0]);  // full state: --occluder-map continues from it
  ExportOccluderBt(map_, files[1], exports);
  ExportOccluderVdb(map_, files[2], exports);
  return files;
}

}  // namespace obscura::pipeline_internal
