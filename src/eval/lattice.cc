// SPDX-License-Identifier: Apache-2.0
/// @file lattice.cc
/// @brief Grid reading with lattice checks, clipping and nearest resampling (see lattice.h).
#include "obscura/eval/lattice.h"

#include <openvdb/io/File.h>

#include <cmath>

#include "obscura/core/error.h"
#include "obscura/volume/vdb_header.h"

namespace obscura::eval {
namespace fs = std::filesystem;

openvdb::CoordBBox VolumeIndexBox(const VolumeSpec& volume, double voxel_size_m) {
  VolumeSpec lattice = volume;
  lattice.voxel_size_m = voxel_size_m;
  const Eigen::Vector3i lo = lattice.IndexMin(), hi = lattice.IndexMax();
  return openvdb::CoordBBox(openvdb::Coord(lo.x(), lo.y(), lo.z()), openvdb::Coord(hi.x(), hi.y(), hi.z()));
}

bool SameVoxelSize(double a_m, double b_m) { return std::abs(a_m - b_m) <= 1e-6 * std::max(a_m, b_m); }

double LatticeVoxelSize(const openvdb::GridBase& grid, const std::string& context) {
  const openvdb::math::Transform& xform = grid.transform();
  const std::string where = context + ": grid '" + grid.getName() + "'";
  if (!xform.isLinear()) throw InputError(where + ": expected a linear transform (outputs.md lattice)");
  const openvdb::Vec3d size = xform.voxelSize();
  const double h = size[0];
  if (!(h > 0) || !std::isfinite(h) || !SameVoxelSize(size[1], h) || !SameVoxelSize(size[2], h))
    throw InputError(where + ": expected uniform voxels, got voxel size " + std::to_string(size[0]) + " x " +
                     std::to_string(size[1]) + " x " + std::to_string(size[2]));
  // Voxel (i,j,k) must be centred at (i,j,k) * h: no offset, no rotation.
  const openvdb::Vec3d origin = xform.indexToWorld(openvdb::Vec3d(0, 0, 0));
  const openvdb::Vec3d ex = xform.indexToWorld(openvdb::Vec3d(1, 0, 0)) - origin;
  const openvdb::Vec3d ey = xform.indexToWorld(openvdb::Vec3d(0, 1, 0)) - origin;
  const openvdb::Vec3d ez = xform.indexToWorld(openvdb::Vec3d(0, 0, 1)) - origin;
  const double tol = 1e-6 * h;
  if (origin.length() > tol || (ex - openvdb::Vec3d(h, 0, 0)).length() > tol ||
      (ey - openvdb::Vec3d(0, h, 0)).length() > tol || (ez - openvdb::Vec3d(0, 0, h)).length() > tol)
    throw InputError(where + ": expected the outputs.md lattice (voxel (i,j,k) centred at (i,j,k) * voxel_size, "
                     "no offset or rotation)");
  return h;
}

openvdb::FloatGrid::Ptr ReadFloatGrid(const fs::path& file, const std::string& grid_name) {
  openvdb::initialize();
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": file not found");
  if (const std::string problem = VdbHeaderProblem(file); !problem.empty())
    throw InputError(file.string() + ": cannot read OpenVDB file: " + problem);
  openvdb::GridBase::Ptr base;
  try {
    openvdb::io::File vdb(file.string());
    vdb.open(/*delayLoad=*/false);
    if (!vdb.hasGrid(grid_name)) {
      std::string names;
      for (auto it = vdb.beginName(); it != vdb.endName(); ++it) names += (names.empty() ? "" : ", ") + *it;
      vdb.close();
      throw InputError(file.string() + ": no grid named '" + grid_name + "' (grids: " +
                       (names.empty() ? "none" : names) + ")");
    }
    base = vdb.readGrid(grid_name);
    vdb.close();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": cannot read OpenVDB file: " + e.what());
  }
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw InputError(file.string() + ": grid '" + grid_name + "' is a " + base->type() + ", expected a FloatGrid");
  LatticeVoxelSize(*grid, file.string());
  return grid;
}

int SourceIndex(int dst_index, double dst_over_src) {
  return static_cast<int>(std::floor(dst_index * dst_over_src + 0.5));
}

std::int64_t CountActiveOutside(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box) {
  std::int64_t outside = 0;
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    if (std::lround(*it) == 0) continue;
    const openvdb::CoordBBox cover = it.getBoundingBox();
    openvdb::CoordBBox inside = cover;
    inside.intersect(box);
    outside += static_cast<std::int64_t>(cover.volume()) - (inside.empty() ? 0 : static_cast<std::int64_t>(inside.volume()));
  }
  return outside;
}

namespace {

/// Destination indices j with a <= SourceIndex(j) <= b; empty (lo > hi) if none.
void DestinationRange(int a, int b, double r, int* lo, int* hi) {
  int j = static_cast<int>(std::ceil((a - 0.5) / r)) - 1;
  while (SourceIndex(j, r) < a) ++j;
  while (SourceIndex(j - 1, r) >= a) --j;
  *lo = j;
  j = static_cast<int>(std::floor((b + 0.5) / r)) + 1;
  while (SourceIndex(j, r) > b) --j;
  while (SourceIndex(j + 1, r) <= b) ++j;
  *hi = j;
}

}  // namespace

openvdb::FloatGrid::Ptr ResampleNearest(const openvdb::FloatGrid& src, double dst_voxel_size_m,
                                        const openvdb::CoordBBox& dst_box) {
  const double h_src = LatticeVoxelSize(src, "ResampleNearest");
  const double r = dst_voxel_size_m / h_src;
  auto dst = openvdb::FloatGrid::create(0.0f);
  dst->setTransform(openvdb::math::Transform::createLinearTransform(dst_voxel_size_m));
  dst->setName(src.getName());
  if (dst_box.empty()) return dst;
  const openvdb::CoordBBox src_box(
      openvdb::Coord(SourceIndex(dst_box.min().x(), r), SourceIndex(dst_box.min().y(), r), SourceIndex(dst_box.min().z(), r)),
      openvdb::Coord(SourceIndex(dst_box.max().x(), r), SourceIndex(dst_box.max().y(), r), SourceIndex(dst_box.max().z(), r)));
  for (auto it = src.cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox cover = it.getBoundingBox();
    cover.intersect(src_box);
    if (cover.empty()) continue;
    openvdb::Coord lo, hi;
    for (int a = 0; a < 3; ++a) DestinationRange(cover.min()[a], cover.max()[a], r, &lo[a], &hi[a]);
    openvdb::CoordBBox target(lo, hi);
    target.intersect(dst_box);
    if (target.empty()) continue;
    if (target.volume() == 1) dst->tree().setValueOn(target.min(), *it);
    else dst->tree().fill(target, *it, /*active=*/true);
  }
  return dst;
}

}  // namespace obscura::eval
