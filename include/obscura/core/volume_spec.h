// SPDX-License-Identifier: Apache-2.0
/// @file volume_spec.h
/// @brief The axis-aligned reconstruction volume and its voxel lattice.
///
/// Lattice convention (shared/spec/outputs.md): voxel (i, j, k) has its centre at world
/// (i, j, k) * voxel_size_m, as OpenVDB's default cell-centred linear transform. The volume's
/// voxels are those whose centres lie inside [min_m, max_m] (inclusive, with a 1e-9 relative
/// tolerance so that a box edge on a lattice point is included).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace obscura {

struct VolumeSpec {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();  // world, metres
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();  // world, metres
  double voxel_size_m = 0.02;                       // finest level

  /// Inclusive index bounds of the voxels whose centres are inside the box.
  Eigen::Vector3i IndexMin() const;
  Eigen::Vector3i IndexMax() const;
  /// Voxels per axis (IndexMax - IndexMin + 1).
  Eigen::Vector3i Dims() const;
  /// Voxels at the finest level.
  std::int64_t VoxelCount() const;
  /// World centre of voxel (i, j, k).
  Eigen::Vector3d VoxelCenter(const Eigen::Vector3i& ijk) const { return ijk.cast<double>() * voxel_size_m; }
  double VolumeM3() const { return (max_m - min_m).prod(); }
};

}  // namespace obscura
