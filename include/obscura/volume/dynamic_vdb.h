// SPDX-License-Identifier: Apache-2.0
/// @file dynamic_vdb.h
/// @brief Writing and reading frames/NNNNNN/dynamic.vdb (shared/spec/outputs.md).
///
/// One OpenVDB file per time instant with FloatGrids `p_object_<k>` (k = 1..m), `p_unknown` and
/// `label`, each with metadata `frame` (int) and `time_s` (float) and the transform
/// createLinearTransform(voxel_size): voxel (i,j,k) centred at world (i,j,k) * voxel_size.
/// Writes are atomic (openvdb::io::File on a temporary sibling, then rename).
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <vector>

namespace obscura {

struct DynamicFrameGrids {
  int frame = 0;
  double time_s = 0;
  /// p_object[k - 1] is the posterior of object label k (background 0).
  std::vector<openvdb::FloatGrid::Ptr> p_object;
  /// Posterior of the unidentified label U; null = written as an empty grid (no U voxels).
  openvdb::FloatGrid::Ptr p_unknown;
  /// Argmax label grid; null = built with BuildLabelGrid (threshold 0.5).
  openvdb::FloatGrid::Ptr label;
};

/// Writes `grids` to `path` atomically. The caller's grids are not modified (shallow copies carry
/// the names, metadata and transform). Throws std::runtime_error / openvdb exceptions on I/O failure.
void WriteDynamicVdb(const std::filesystem::path& path, const DynamicFrameGrids& grids, double voxel_size_m);

/// Reads a dynamic.vdb written by WriteDynamicVdb (or any file following the contract). Throws
/// InputError naming the file if it cannot be read or lacks a `label` grid.
DynamicFrameGrids ReadDynamicVdb(const std::filesystem::path& path);

}  // namespace obscura
