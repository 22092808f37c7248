// SPDX-License-Identifier: Apache-2.0
/// @file same_outputs.h
/// @brief Exact comparison of two runs' outputs: every grid of frames/NNNNNN/dynamic.vdb voxel by
///        voxel, the occluder map (bytes and state) and tracks.csv (bytes).
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "core/test_dataset.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/volume/dynamic_vdb.h"

namespace obscura::testing {

inline std::filesystem::path FrameVdbPath(const std::filesystem::path& out, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "frames/%06d/dynamic.vdb", frame);
  return out / name;
}

/// Same active voxels (tiles expanded) with the same values.
inline ::testing::AssertionResult SameGridValues(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b) {
  if (a.activeVoxelCount() != b.activeVoxelCount())
    return ::testing::AssertionFailure() << a.getName() << ": " << a.activeVoxelCount() << " vs "
                                         << b.activeVoxelCount() << " active voxels";
  auto acc = b.getConstAccessor();
  for (auto it = a.cbeginValueOn(); it; ++it) {
    const openvdb::CoordBBox box = it.getBoundingBox();
    for (auto c = box.begin(); c; ++c)
      if (!acc.isValueOn(*c) || acc.getValue(*c) != *it)
        return ::testing::AssertionFailure() << a.getName() << " differs at " << *c << ": " << *it << " vs "
                                             << acc.getValue(*c);
  }
  return ::testing::AssertionSuccess();
}

/// Every grid of two dynamic.vdb files (p_object_<k>, p_unknown, label), plus frame and time.
inline ::testing::AssertionResult SameDynamicVdb(const std::filesystem::path& a, const std::filesystem::path& b) {
  if (!std::filesystem::exists(a) || !std::filesystem::exists(b))
    return ::testing::AssertionFailure() << "missing " << (std::filesystem::exists(a) ? b : a);
  const DynamicFrameGrids ga = ReadDynamicVdb(a), gb = ReadDynamicVdb(b);
  if (ga.frame != gb.frame || ga.time_s != gb.time_s) return ::testing::AssertionFailure() << "frame metadata " << b;
  if (ga.p_object.size() != gb.p_object.size()) return ::testing::AssertionFailure() << "label count " << b;
  for (size_t k = 0; k < ga.p_object.size(); ++k)
    if (auto r = SameGridValues(*ga.p_object[k], *gb.p_object[k]); !r) return r << " (" << b << ")";
  if (bool(ga.p_unknown) != bool(gb.p_unknown)) return ::testing::AssertionFailure() << "p_unknown " << b;
  if (ga.p_unknown)
    if (auto r = SameGridValues(*ga.p_unknown, *gb.p_unknown); !r) return r << " (" << b << ")";
  return SameGridValues(*ga.label, *gb.label) << " (" << b << ")";
}

/// Frames first..last of two output folders, the occluder map and tracks.csv.
inline ::testing::AssertionResult SameOutputs(const std::filesystem::path& a, const std::filesystem::path& b,
                                              int first, int last) {
  for (int t = first; t <= last; ++t)
    if (auto r = SameDynamicVdb(FrameVdbPath(a, t), FrameVdbPath(b, t)); !r) return r << " frame " << t;
  const std::filesystem::path map_a = a / "occluder/occluder.ot", map_b = b / "occluder/occluder.ot";
  if (!std::filesystem::exists(map_b)) return ::testing::AssertionFailure() << "no " << map_b;
  if (!OccluderMap::Load(map_a).SameState(OccluderMap::Load(map_b)))
    return ::testing::AssertionFailure() << map_b << ": other map state";
  if (ReadText(map_a) != ReadText(map_b)) return ::testing::AssertionFailure() << map_b << ": other bytes";
  if (ReadText(a / "tracks.csv") != ReadText(b / "tracks.csv"))
    return ::testing::AssertionFailure() << b / "tracks.csv" << " differs";
  return ::testing::AssertionSuccess();
}

}  // namespace obscura::testing
