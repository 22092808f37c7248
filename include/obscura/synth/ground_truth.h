// SPDX-License-Identifier: Apache-2.0
/// @file ground_truth.h
/// @brief Ground-truth volumes (OpenVDB) and occluder meshes (PLY) of a synthetic scene.
///
/// Occupancy is built sparsely: for each primitive only the lattice voxels inside its bounding
/// box are visited and tested exactly with Primitive::Contains at the voxel centre
/// (ijk * voxel_size_m, the lattice of shared/spec/outputs.md). Only voxels of the scene volume
/// (VolumeSpec) are written, so large volumes (40 m x 40 m at 2 cm) stay cheap. Where two objects
/// overlap, the lower label wins.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obscura/core/volume_spec.h"
#include "obscura/synth/primitive.h"

namespace obscura::synth {

/// A solid with a label: the union of its parts.
struct LabelledSolid {
  int label = 1;
  std::vector<Primitive> parts;
};

/// Calls fn(ijk) once for every voxel of `volume` whose centre is inside the union of `parts`.
void ForEachVoxelInside(const VolumeSpec& volume, const std::vector<Primitive>& parts,
                        const std::function<void(const Eigen::Vector3i&)>& fn);

/// gt/occupancy/NNNNNN.vdb: FloatGrid "label" (background 0) with metadata frame and time_s.
/// Returns the number of voxels written per label. Atomic.
std::map<int, std::int64_t> WriteOccupancyVdb(const std::filesystem::path& path, const VolumeSpec& volume,
                                              const std::vector<LabelledSolid>& solids, int frame, double time_s);

/// gt/occluder.vdb: FloatGrid "occluder", 1 inside any occluder (background 0). Returns the voxel
/// count. Atomic.
std::int64_t WriteOccluderVdb(const std::filesystem::path& path, const VolumeSpec& volume,
                              const std::vector<std::vector<Primitive>>& occluders);

/// Reads a FloatGrid of a .vdb file into (ijk -> value) for the active voxels (tests, tools).
std::map<std::array<int, 3>, float> ReadVdbVoxels(const std::filesystem::path& path, const std::string& grid_name);

/// Triangulated surface of a union of primitives (each primitive closed; unions not merged) as
/// binary-free ASCII PLY. Atomic.
void WritePrimitivesPly(const std::filesystem::path& path, const std::vector<Primitive>& parts);

}  // namespace obscura::synth
