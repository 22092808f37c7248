// SPDX-License-Identifier: Apache-2.0
/// @file occluder_export.h
/// @brief Exports of the occluder map for other tools (shared/spec/outputs.md):
///        occluder.bt (plain octomap::OcTree binary, opens in octovis) and occluder.vdb
///        (FloatGrids `p_occluder`, background P_o, and `reliability`, background 0).
///
/// The .bt format stores only free / occupied per leaf (OcTree::writeBinary thresholds at
/// p = 0.5 and prunes); use occluder.ot or occluder.vdb for the probabilities. The .vdb grids
/// use a linear transform of scale resolution_m: index (i, j, k) has its centre at
/// (i, j, k) * resolution_m, the same lattice as the map. All writes are atomic.
#pragma once

#include <filesystem>

#include "obscura/occluder/occluder_map.h"

namespace obscura {

struct OccluderExportOptions {
  /// Export only reliable voxels (R > thresholds.reliability_min); others are left unknown
  /// (.bt) or at the prior (.vdb p_occluder).
  bool reliable_only = false;
  OccluderThresholds thresholds;
};

void ExportOccluderBt(const OccluderMap& map, const std::filesystem::path& path,
                      const OccluderExportOptions& options = {});
void ExportOccluderVdb(const OccluderMap& map, const std::filesystem::path& path,
                       const OccluderExportOptions& options = {});
/// Picks the format from the extension (.bt, .vdb, .ot); throws UsageError otherwise.
void ExportOccluder(const OccluderMap& map, const std::filesystem::path& path,
                    const OccluderExportOptions& options = {});

}  // namespace obscura
