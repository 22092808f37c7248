// SPDX-License-Identifier: Apache-2.0
/// @file occluder_export.cc
/// @brief .bt (octomap::OcTree) and .vdb (OpenVDB FloatGrids) exports of the occluder map.
#include "obscura/occluder/occluder_export.h"

#include <octomap/OcTree.h>
#include <openvdb/openvdb.h>

#include <cmath>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"

namespace obscura {
namespace {

bool Keep(const OccluderVoxelState& s, const OccluderExportOptions& o) {
  return !o.reliable_only || s.reliability > o.thresholds.reliability_min;
}

}  // namespace

void ExportOccluderBt(const OccluderMap& map, const std::filesystem::path& path,
                      const OccluderExportOptions& options) {
  octomap::OcTree tree(map.resolution_m());
  // No clamping: the stored log-odds are the map's (float), octovis only thresholds them.
  tree.setClampingThresMin(1e-6);
  tree.setClampingThresMax(1.0 - 1e-6);
  tree.setOccupancyThres(options.thresholds.p_threshold);
  const double prior_logit = Logit(map.options().model.p_occluder_prior);
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (!Keep(s, options)) return;
    const octomap::OcTreeKey key(static_cast<octomap::key_type>(ijk.x() + 32768),
                                 static_cast<octomap::key_type>(ijk.y() + 32768),
                                 static_cast<octomap::key_type>(ijk.z() + 32768));
    tree.setNodeValue(key, static_cast<float>(prior_logit + s.evidence_log_odds), true);
  });
  tree.updateInnerOccupancy();
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    if (!tree.writeBinary(tmp.string())) throw OutputError(path.string() + ": cannot write the .bt file");
  });
}

void ExportOccluderVdb(const OccluderMap& map, const std::filesystem::path& path,
                       const OccluderExportOptions& options) {
  openvdb::initialize();
  const float prior = static_cast<float>(map.options().model.p_occluder_prior);
  auto p_grid = openvdb::FloatGrid::create(prior);
  auto r_grid = openvdb::FloatGrid::create(0.0f);
  const auto transform = openvdb::math::Transform::createLinearTransform(map.resolution_m());
  p_grid->setTransform(transform);
  r_grid->setTransform(transform->copy());
  p_grid->setName("p_occluder");
  r_grid->setName("reliability");
  p_grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  r_grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto pa = p_grid->getAccessor();
  auto ra = r_grid->getAccessor();
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (!Keep(s, options)) return;
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    pa.setValue(c, static_cast<float>(s.p_occluder));
    ra.setValue(c, static_cast<float>(s.reliability));
  });
  const auto& frames = map.frames();
  for (auto& grid : {p_grid, r_grid}) {
    grid->insertMeta("p_occluder_prior", openvdb::FloatMetadata(prior));
    grid->insertMeta("frames_accumulated", openvdb::Int32Metadata(static_cast<int>(frames.size())));
    grid->insertMeta("first_frame", openvdb::Int32Metadata(frames.empty() ? -1 : frames.front()));
    grid->insertMeta("last_frame", openvdb::Int32Metadata(frames.empty() ? -1 : frames.back()));
    grid->insertMeta("reliability_min", openvdb::FloatMetadata(static_cast<float>(options.thresholds.reliability_min)));
  }
  openvdb::GridPtrVec grids{p_grid, r_grid};
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    openvdb::io::File file(tmp.string());
    file.write(grids);
    file.close();
  });
}

void ExportOccluder(const OccluderMap& map, const std::filesystem::path& path,
                    const OccluderExportOptions& options) {
  const std::string ext = path.extension().string();
  if (ext == ".bt") ExportOccluderBt(map, path, options);
  else if (ext == ".vdb") ExportOccluderVdb(map, path, options);
  else if (ext == ".ot") map.Save(path);
  else throw UsageError(path.string() + ": unknown export format (expected .bt, .vdb or .ot)");
}

}  // namespace obscura
