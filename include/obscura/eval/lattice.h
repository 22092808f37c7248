// SPDX-License-Identifier: Apache-2.0
/// @file lattice.h
/// @brief Voxel lattices of the output contract: reading grids, clipping to the scene volume,
///        iterating active voxels (tiles expanded) and nearest resampling between voxel sizes.
///
/// Convention (shared/spec/outputs.md): a grid of voxel size h has voxel (i, j, k) centred at
/// world (i, j, k) * h. A voxel of lattice h_src covers the half-open cell
/// [(i - 1/2) h_src, (i + 1/2) h_src) per axis. Resampling to another lattice h_dst is nearest
/// sampling at the destination voxel centres: destination voxel j takes the value of the source
/// voxel containing its centre, i.e. i = floor(j h_dst / h_src + 1/2) (SourceIndex). The
/// evaluator samples predictions at ground-truth voxel centres this way, so results at any voxel
/// size are scored on the truth's lattice.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "obscura/core/volume_spec.h"

namespace obscura::eval {

/// Inclusive index box of the voxels of lattice `voxel_size_m` whose centres lie in the volume
/// (VolumeSpec's rule). Empty box if the volume holds no centre.
openvdb::CoordBBox VolumeIndexBox(const VolumeSpec& volume, double voxel_size_m);

/// Voxel size of `grid`; throws InputError naming `context` unless its transform is the
/// contract's (linear, uniform scale, no rotation, voxel (0,0,0) centred at the world origin).
double LatticeVoxelSize(const openvdb::GridBase& grid, const std::string& context);

/// Reads FloatGrid `grid_name` from `file` and checks its lattice (LatticeVoxelSize). Throws
/// InputError naming the file (and grid) if the file is missing or unreadable, or the grid is
/// absent or not a FloatGrid. Calls openvdb::initialize().
openvdb::FloatGrid::Ptr ReadFloatGrid(const std::filesystem::path& file, const std::string& grid_name);

/// True if two voxel sizes are the same lattice (relative tolerance 1e-6).
bool SameVoxelSize(double a_m, double b_m);

/// Index of the source-lattice voxel that contains the centre of destination voxel `dst_index`,
/// where `dst_over_src` = h_dst / h_src.
int SourceIndex(int dst_index, double dst_over_src);

/// Calls `fn(const openvdb::Coord& ijk, float value)` once for every active voxel of `grid` inside
/// `box` (inclusive); active tiles are expanded into the voxels they cover.
template <typename GridT, typename Fn>
void ForEachActiveVoxel(const GridT& grid, const openvdb::CoordBBox& box, Fn&& fn) {
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    if (it.isVoxelValue()) {
      const openvdb::Coord ijk = it.getCoord();
      if (box.isInside(ijk)) fn(ijk, *it);
      continue;
    }
    openvdb::CoordBBox tile = it.getBoundingBox();
    tile.intersect(box);
    if (tile.empty()) continue;
    const auto value = *it;
    for (int i = tile.min().x(); i <= tile.max().x(); ++i)
      for (int j = tile.min().y(); j <= tile.max().y(); ++j)
        for (int k = tile.min().z(); k <= tile.max().z(); ++k) fn(openvdb::Coord(i, j, k), value);
  }
}

/// Active voxels of `grid` with a non-zero (rounded) value outside `box`, tiles counted by the
/// voxels they cover: predicted foreground that lies outside the scene volume.
std::int64_t CountActiveOutside(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box);

/// Nearest resampling of the active voxels of `src` (lattice LatticeVoxelSize(src)) onto the
/// lattice `dst_voxel_size_m`, restricted to `dst_box`: the result has an active voxel j with
/// value v wherever the source voxel containing j's centre is active with value v. Background 0.
openvdb::FloatGrid::Ptr ResampleNearest(const openvdb::FloatGrid& src, double dst_voxel_size_m,
                                        const openvdb::CoordBBox& dst_box);

}  // namespace obscura::eval
