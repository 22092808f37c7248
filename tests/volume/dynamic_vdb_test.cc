// SPDX-License-Identifier: Apache-2.0
/// @file dynamic_vdb_test.cc
/// @brief dynamic.vdb round trip: grid names, metadata, transform (indexToWorld(ijk) = ijk * voxel
///        size), values and tiles; atomicity leaves no temporary behind; bad files are InputErrors.
#include "obscura/volume/dynamic_vdb.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <openvdb/io/File.h>

#include "obscura/core/error.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("obscura_volume_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(DynamicVdb, RoundTripKeepsNamesMetadataTransformAndValues) {
  const double voxel = 0.02;
  auto p1 = openvdb::FloatGrid::create(0.0f);
  p1->tree().setValue(openvdb::Coord(3, -4, 5), 0.7f);
  p1->tree().setValue(openvdb::Coord(4, -4, 5), 0.3f);
  p1->tree().fill(openvdb::CoordBBox(openvdb::Coord(-16, 0, 0), openvdb::Coord(-9, 7, 7)), 0.9f, true);
  auto p2 = openvdb::FloatGrid::create(0.0f);
  p2->tree().setValue(openvdb::Coord(3, -4, 6), 0.6f);
  DynamicFrameGrids grids;
  grids.frame = 17;
  grids.time_s = 1.7;
  grids.p_object = {p1, p2};
  const fs::path dir = TestDir("vdb");
  const fs::path path = dir / "frames" / "000017" / "dynamic.vdb";
  WriteDynamicVdb(path, grids, voxel);
  EXPECT_EQ(p1->getName(), "") << "the caller's grids are not renamed";
  // Only the file itself, no temporary left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(path.parent_path()), fs::directory_iterator()), 1);

  openvdb::io::File file(path.string());
  file.open();
  std::vector<std::string> names;
  for (auto it = file.beginName(); it != file.endName(); ++it) names.push_back(it.gridName());
  file.close();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"label", "p_object_1", "p_object_2", "p_unknown"}));

  const DynamicFrameGrids back = ReadDynamicVdb(path);
  ASSERT_EQ(back.p_object.size(), 2u);
  ASSERT_TRUE(back.p_unknown && back.label);
  EXPECT_EQ(back.frame, 17);
  EXPECT_FLOAT_EQ(static_cast<float>(back.time_s), 1.7f);
  for (const auto& g : {back.p_object[0], back.p_object[1], back.p_unknown, back.label}) {
    EXPECT_EQ(g->metaValue<int32_t>("frame"), 17) << g->getName();
    EXPECT_FLOAT_EQ(g->metaValue<float>("time_s"), 1.7f) << g->getName();
    EXPECT_EQ(g->background(), 0.0f);
    for (const openvdb::Coord ijk : {openvdb::Coord(0, 0, 0), openvdb::Coord(3, -4, 5), openvdb::Coord(-120, 7, 33)}) {
      const openvdb::Vec3d w = g->transform().indexToWorld(ijk);
      EXPECT_NEAR(w.x(), ijk.x() * voxel, 1e-12);
      EXPECT_NEAR(w.y(), ijk.y() * voxel, 1e-12);
      EXPECT_NEAR(w.z(), ijk.z() * voxel, 1e-12);
    }
  }
  const auto& r1 = back.p_object[0]->tree();
  EXPECT_EQ(r1.getValue(openvdb::Coord(3, -4, 5)), 0.7f);
  EXPECT_EQ(r1.getValue(openvdb::Coord(4, -4, 5)), 0.3f);
  EXPECT_EQ(r1.getValue(openvdb::Coord(-12, 3, 3)), 0.9f);
  EXPECT_EQ(r1.activeVoxelCount(), p1->tree().activeVoxelCount());
  EXPECT_EQ(back.p_unknown->activeVoxelCount(), 0u);
  // The label grid was built from the objects: argmax where p >= 0.5.
  const auto& lab = back.label->tree();
  EXPECT_EQ(lab.getValue(openvdb::Coord(3, -4, 5)), 1.0f);
  EXPECT_EQ(lab.getValue(openvdb::Coord(4, -4, 5)), 0.0f);
  EXPECT_EQ(lab.getValue(openvdb::Coord(3, -4, 6)), 2.0f);
  EXPECT_EQ(lab.getValue(openvdb::Coord(-10, 1, 1)), 1.0f);
  fs::remove_all(dir);
}

TEST(DynamicVdb, ReadingGarbageThrowsInputErrorNamingTheFile) {
  const fs::path dir = TestDir("garbage");
  const fs::path path = dir / "dynamic.vdb";
  std::ofstream(path) << "not a vdb";
  try {
    ReadDynamicVdb(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dynamic.vdb"), std::string::npos);
  }
  EXPECT_THROW(ReadDynamicVdb(dir / "missing.vdb"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace obscura
