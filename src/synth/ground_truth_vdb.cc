// SPDX-License-Identifier: Apache-2.0
/// @file ground_truth_vdb.cc
/// @brief The one OpenVDB translation unit of the synth module (slow headers stay here).
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/synth/ground_truth.h"

namespace obscura::synth {
namespace {

void InitOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr MakeGrid(const std::string& name, double voxel_size_m) {
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setName(name);
  // Default cell-centred linear transform: index (i, j, k) -> world (i, j, k) * voxel_size.
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size_m));
  return grid;
}

void WriteGrid(const std::filesystem::path& path, openvdb::GridBase::Ptr grid) {
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    openvdb::io::File file(tmp.string());
    file.write({grid});
    file.close();
  });
}

}  // namespace

void ForEachVoxelInside(const VolumeSpec& volume, const std::vector<Primitive>& parts,
                        const std::function<void(const Eigen::Vector3i&)>& fn) {
  const double vs = volume.voxel_size_m;
  const Eigen::Vector3i vmin = volume.IndexMin(), vmax = volume.IndexMax();
  Aabb box;
  for (const auto& p : parts) box.Extend(p.Bounds());
  if (box.Empty()) return;
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(vmin[a], static_cast<int>(std::ceil(box.min_m[a] / vs - 1e-9)));
    hi[a] = std::min(vmax[a], static_cast<int>(std::floor(box.max_m[a] / vs + 1e-9)));
    if (hi[a] < lo[a]) return;
  }
  for (int i = lo.x(); i <= hi.x(); ++i)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int k = lo.z(); k <= hi.z(); ++k) {
        const Eigen::Vector3d c = Eigen::Vector3i(i, j, k).cast<double>() * vs;
        for (const auto& p : parts) {
          if (p.Contains(c)) {
            fn(Eigen::Vector3i(i, j, k));
            break;
          }
        }
      }
}

std::map<int, std::int64_t> WriteOccupancyVdb(const std::filesystem::path& path, const VolumeSpec& volume,
                                              const std::vector<LabelledSolid>& solids, int frame, double time_s) {
  InitOpenVdb();
  openvdb::FloatGrid::Ptr grid = MakeGrid("label", volume.voxel_size_m);
  auto acc = grid->getAccessor();
  std::map<int, std::int64_t> counts;
  std::vector<const LabelledSolid*> order;
  for (const auto& s : solids) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->label < b->label; });
  for (const LabelledSolid* s : order) {
    counts[s->label];
    // Capsule by capsule: each visits only its own bounding box.
    for (const Primitive& p : s->parts) {
      ForEachVoxelInside(volume, {p}, [&](const Eigen::Vector3i& ijk) {
        const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
        if (acc.isValueOn(c)) return;  // already this label, or a lower one (lower label wins)
        acc.setValue(c, static_cast<float>(s->label));
        ++counts[s->label];
      });
    }
  }
  grid->insertMeta("frame", openvdb::Int32Metadata(frame));
  grid->insertMeta("time_s", openvdb::FloatMetadata(static_cast<float>(time_s)));
  WriteGrid(path, grid);
  return counts;
}

std::int64_t WriteOccluderVdb(const std::filesystem::path& path, const VolumeSpec& volume,
                              const std::vector<std::vector<Primitive>>& occluders) {
  InitOpenVdb();
  openvdb::FloatGrid::Ptr grid = MakeGrid("occluder", volume.voxel_size_m);
  auto acc = grid->getAccessor();
  for (const auto& parts : occluders)
    for (const Primitive& p : parts)
      ForEachVoxelInside(volume, {p}, [&](const Eigen::Vector3i& ijk) { acc.setValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z()), 1.0f); });
  const std::int64_t count = static_cast<std::int64_t>(grid->activeVoxelCount());
  grid->pruneGrid();  // constant interior leaves become tiles (a tile covers every voxel it spans)
  WriteGrid(path, grid);
  return count;
}

std::map<std::array<int, 3>, float> ReadVdbVoxels(const std::filesystem::path& path, const std::string& grid_name) {
  InitOpenVdb();
  openvdb::io::File file(path.string());
  try {
    file.open();
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": cannot open as OpenVDB: " + e.what());
  }
  openvdb::GridBase::Ptr base = file.readGrid(grid_name);
  file.close();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw InputError(path.string() + ": grid '" + grid_name + "' is not a FloatGrid");
  std::map<std::array<int, 3>, float> voxels;
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox bbox;
    it.getBoundingBox(bbox);
    for (auto c = bbox.begin(); c; ++c) voxels[{(*c).x(), (*c).y(), (*c).z()}] = *it;
  }
  return voxels;
}

}  // namespace obscura::synth
