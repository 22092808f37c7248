// SPDX-License-Identifier: Apache-2.0
/// @file report_scene3d_test.cc
/// @brief The report's 3D view data (plot_scene3d.h): a label grid's surface cells against a brute
///        force over the voxels, the cell cap, frusta that project back onto the image corners, and
///        the files and section of index.html with and without the viewer assets.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <tuple>

#include "common/temp_dir.h"
#include "core/test_dataset.h"
#include "obscura/report/plot_scene3d.h"

namespace obscura {
namespace {

using Cell = std::tuple<int, int, int>;

/// Label grid at 2 cm: a 0.3 x 0.2 x 0.5 m block of label 1 and, beside it, a block of U (-1).
openvdb::FloatGrid::Ptr TwoBlocks() {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.02));
  auto acc = grid->getAccessor();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 25; ++k) acc.setValue(openvdb::Coord(i, j, k), 1.0f);
  for (int i = 30; i < 40; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) acc.setValue(openvdb::Coord(i, j, k), -1.0f);
  return grid;
}

int CellOf(int voxel_index, double voxel_m, double cell_m) {
  return static_cast<int>(std::floor(voxel_index * voxel_m / cell_m + 0.5));
}

TEST(Scene3dData, SurfaceCellsOfALabelGridEqualABruteForceOverItsVoxels) {
  const auto grid = TwoBlocks();
  Scene3dOptions options;
  options.cell_size_m = 0.05;
  const Scene3dFrame f = DownsampleLabelGrid(7, *grid, options);
  EXPECT_EQ(f.frame, 7);
  // Brute force: every voxel's cell and label, then the cells with an empty face neighbour.
  std::map<Cell, int> cells;
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    cells[{CellOf(c.x(), 0.02, 0.05), CellOf(c.y(), 0.02, 0.05), CellOf(c.z(), 0.02, 0.05)}] = int(*it);
  }
  std::set<Cell> surface;
  for (const auto& [c, label] : cells) {
    const auto [x, y, z] = c;
    for (const Cell& n : {Cell{x - 1, y, z}, Cell{x + 1, y, z}, Cell{x, y - 1, z}, Cell{x, y + 1, z},
                          Cell{x, y, z - 1}, Cell{x, y, z + 1}})
      if (!cells.count(n)) surface.insert(c);
  }
  ASSERT_EQ(f.cells.size(), surface.size());
  ASSERT_EQ(f.labels.size(), f.cells.size());
  ASSERT_LT(surface.size(), cells.size()) << "the blocks have inner cells, which are dropped";
  for (size_t n = 0; n < f.cells.size(); ++n) {
    const Cell c{f.cells[n].x(), f.cells[n].y(), f.cells[n].z()};
    EXPECT_TRUE(surface.count(c));
    EXPECT_EQ(f.labels[n], cells.at(c));  // the blocks are far apart: one label per cell
  }
  EXPECT_NE(std::find(f.labels.begin(), f.labels.end(), -1), f.labels.end()) << "U is kept";
  EXPECT_NEAR(f.unknown_volume_m3, 10 * 10 * 10 * std::pow(0.02, 3), 1e-12) << "U's exact volume, all voxels";
}

TEST(Scene3dData, AFrameKeepsAtMostMaxCellsSpreadOverTheSurface) {
  Scene3dOptions options;
  options.cell_size_m = 0.04;
  options.max_cells_per_frame = 25;
  const Scene3dFrame f = DownsampleLabelGrid(0, *TwoBlocks(), options);
  ASSERT_EQ(f.cells.size(), 25u);
  // Spread: both blocks are represented (x of U's block >= 0.6 m / 0.04 = 15).
  int in_u = 0;
  for (const auto& c : f.cells) in_u += c.x() >= 15;
  EXPECT_GT(in_u, 0);
  EXPECT_LT(in_u, 25);
}

TEST(Scene3dData, FrustumCornersProjectOntoTheImageCornersAtTheGivenDepth) {
  const Camera cam = testing::LookAtCamera("c", {3, -2, 2.5}, {0, 0, 0.8}, 320, 240, 250);
  const auto corners = CameraFrustumCorners(cam, 0.7);
  ASSERT_EQ(corners.size(), 5u);
  EXPECT_LT((corners[0] - cam.CenterInWorld()).norm(), 1e-12);
  const Eigen::Vector2d expected[4] = {{-0.5, -0.5}, {319.5, -0.5}, {319.5, 239.5}, {-0.5, 239.5}};
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.Project(corners[i + 1], &px));
    EXPECT_NEAR((px - expected[i]).norm(), 0, 1e-9) << "corner " << i;
    EXPECT_NEAR(cam.PointInCamera(corners[i + 1]).z(), 0.7, 1e-12);
  }
}

TEST(Scene3dData, JsonHoldsFramesReliableOccluderVoxelsCamerasAndTheLabelPalette) {
  Scene3dRecorder rec;
  rec.AddFrame(3, *TwoBlocks());
  rec.AddFrame(4, *TwoBlocks());
  OccluderMapOptions mo;
  mo.resolution_m = 0.1;
  OccluderMap map(mo, 4);
  map.BeginFrame(0);
  const std::vector<uint8_t> reliable(4, 255), unreliable(4, 0);  // R needs >= 4 observing views
  map.AddEvidence({1, 1, 1}, OccluderMap::QuantizeLogOdds(6.0), 4, reliable.data());    // reliable occluder
  map.AddEvidence({2, 1, 1}, OccluderMap::QuantizeLogOdds(6.0), 4, unreliable.data());  // not reliable
  map.AddEvidence({3, 1, 1}, OccluderMap::QuantizeLogOdds(-6.0), 4, reliable.data());   // free
  const std::vector<Camera> cams = {testing::LookAtCamera("a", {3, 0, 2}, {0, 0, 1}, 64, 48, 50),
                                    testing::LookAtCamera("b", {0, 3, 2}, {0, 0, 1}, 64, 48, 50)};
  VolumeSpec volume;
  volume.max_m = Eigen::Vector3d(1, 1, 1);
  const nlohmann::json j = rec.ToJson(volume, cams, &map, OccluderThresholds{});
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["frames"][1]["frame"], 4);
  EXPECT_EQ(j["frames"][0]["cells"].size(), 3 * j["frames"][0]["labels"].size());
  EXPECT_EQ(j["occluder"]["reliable_voxels"], 1);
  EXPECT_EQ(j["occluder"]["cells"], nlohmann::json({1, 1, 1}));
  ASSERT_EQ(j["cameras"].size(), 2u);
  EXPECT_EQ(j["cameras"][1]["name"], "b");
  EXPECT_EQ(j["cameras"][1]["frustum"].size(), 5u);
  EXPECT_EQ(j["label_colors"]["-1"], "#808080");  // U is grey, as in every plot
  EXPECT_TRUE(j["label_colors"].contains("1"));
}

TEST(Scene3dSection, WithoutViewerFilesSaysHowToGetThemAndLeavesNoStaleFiles) {
  testing::TempDir dir;
  std::ofstream(dir / "scene3d_data.js") << "stale";
  ::setenv("OBSCURA_REPORT_ASSETS", (dir / "no-such-folder").c_str(), 1);
  Scene3dRecorder rec;
  rec.AddFrame(0, *TwoBlocks());
  const std::string html = Scene3dReportSection(dir.path(), &rec, VolumeSpec{}, {}, nullptr, {});
  ::unsetenv("OBSCURA_REPORT_ASSETS");
  EXPECT_NE(html.find("tools/setup.sh"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "scene3d_data.js"));
}

TEST(Scene3dSection, WithViewerFilesWritesTheDataScriptAndCopiesTheViewer) {
  testing::TempDir dir, assets;
  std::ofstream(assets / "three_bundle.js") << "/* three */";
  std::ofstream(assets / "scene3d_view.js") << "/* viewer */";
  ::setenv("OBSCURA_REPORT_ASSETS", assets.path().c_str(), 1);
  Scene3dRecorder rec;
  rec.AddFrame(0, *TwoBlocks());
  const std::string html = Scene3dReportSection(dir.path(), &rec, VolumeSpec{}, {}, nullptr, {});
  ::unsetenv("OBSCURA_REPORT_ASSETS");
  for (const char* f : {"three_bundle.js", "scene3d_view.js", "scene3d_data.js"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_NE(html.find(std::string("<script src=\"") + f + "\">"), std::string::npos) << f;
  }
  const std::string data = testing::ReadText(dir / "scene3d_data.js");
  const std::string prefix = "window.OBSCURA_SCENE3D = ";
  ASSERT_EQ(data.rfind(prefix, 0), 0u);
  const nlohmann::json j = nlohmann::json::parse(data.substr(prefix.size(), data.rfind(';') - prefix.size()));
  EXPECT_EQ(j["frames"].size(), 1u);
  EXPECT_TRUE(j["occluder"].is_null());
  // No recorder (--no-report's 3D part or an old caller): no section, and the files go.
  EXPECT_EQ(Scene3dReportSection(dir.path(), nullptr, VolumeSpec{}, {}, nullptr, {}), "");
  EXPECT_FALSE(std::filesystem::exists(dir / "scene3d_data.js"));
}

}  // namespace
}  // namespace obscura
