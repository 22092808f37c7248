// SPDX-License-Identifier: Apache-2.0
/// @file report_index_test.cc
/// @brief WriteReport: with no optional input only the contact sheet and index.html are written
///        (a stale plot of an earlier run is removed);
///        with an occluder map, occluder volumes, tracks and a label grid every plot is written,
///        decodes, and index.html shows it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "obscura/core/options_error.h"
#include "obscura/report/report.h"
#include "common/temp_dir.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

/// The test's temporary folder (tests/common/temp_dir.h).
class TempDir : public testing::TempDir {
 public:
  TempDir() : testing::TempDir("obscura_report_index_") {}
};

Camera FrontCamera() {
  Camera c;
  c.name = "front";
  c.image_width = 320;
  c.image_height = 240;
  c.K << 250, 0, 160, 0, 250, 120, 0, 0, 1;
  c.cam_from_world_R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  c.cam_from_world_t = -c.cam_from_world_R * Eigen::Vector3d(0, -5, 1);
  return c;
}

ReportInput BaseInput(bool with_label) {
  ReportInput in;
  in.title = "index test";
  in.reference = "masks";
  in.camera_names = {"front"};
  in.volume.min_m = Eigen::Vector3d(-1, -1, 0);
  in.volume.max_m = Eigen::Vector3d(1, 1, 2);
  in.volume.voxel_size_m = 0.05;
  ReportFrame f;
  f.frame = 3;
  f.images = {cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90))};
  f.reference = {cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))};
  openvdb::FloatGrid::Ptr p = openvdb::FloatGrid::create(0.f);
  p->setTransform(openvdb::math::Transform::createLinearTransform(0.05));
  p->tree().fill(openvdb::CoordBBox({-4, -4, 0}, {4, 4, 30}), 0.9f, true);
  f.p_object = p;
  if (with_label) {
    openvdb::FloatGrid::Ptr l = p->deepCopy();
    l->tree().fill(openvdb::CoordBBox({-4, -4, 0}, {4, 4, 30}), 1.f, true);
    f.label = l;
  }
  in.frames.push_back(f);
  return in;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* const kPlots[] = {"occluder_top.png", "occluder_side.png", "occluder_volume.png",
                              "label_volume.png", "tracks_top.png",   "label_overlay.png"};

TEST(WriteReport, WithoutOptionalInputsWritesNoPlots) {
  TempDir dir;
  fs::create_directories(dir.path() / "report");
  std::ofstream(dir.path() / "report" / "occluder_top.png") << "stale plot of an earlier run";
  const ReportResult r = WriteReport(dir.path() / "report", {FrontCamera()}, BaseInput(false), {});
  EXPECT_TRUE(fs::exists(r.contact_sheet));
  EXPECT_TRUE(fs::exists(r.index_html));
  EXPECT_TRUE(r.plots.empty());
  for (const char* name : kPlots) EXPECT_FALSE(fs::exists(dir.path() / "report" / name)) << name;
  ASSERT_EQ(r.reprojection.size(), 1u);
  EXPECT_DOUBLE_EQ(r.reprojection[0].iou_per_view[0], 0.0);  // the reference is empty, the reprojection is not
  // Without an occluder map nothing is hidden: the visible-part IoU is the plain one.
  EXPECT_DOUBLE_EQ(r.reprojection[0].iou_visible_per_view[0], r.reprojection[0].iou_per_view[0]);
  EXPECT_DOUBLE_EQ(r.reprojection[0].occluded_fraction_per_view[0], 0.0);
  // No stray temporaries.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "report")) ++files, (void)e;
  EXPECT_EQ(files, 2);
}

TEST(WriteReport, EveryPlotWithItsInputIsWrittenAndShown) {
  TempDir dir;
  ReportInput in = BaseInput(true);
  OccluderMapOptions mo;
  mo.resolution_m = 0.1;
  OccluderMap map(mo, 4);
  map.BeginFrame(0);
  const std::vector<uint8_t> reliable(4, 255);
  for (int k = 0; k < 5; ++k) map.AddEvidence({2, 2, k}, OccluderMap::QuantizeLogOdds(5.0), 4, reliable.data());
  in.occluder = &map;
  in.occluder_volume = {{0, 0.001, 0.0}, {1, 0.004, 0.003}, {2, 0.005, 0.005}};
  for (int f = 0; f < 5; ++f) in.tracks.push_back({f, 1, 0.1 * f, 0, 0.9, 0.07, f == 0 ? "new" : "tracked"});
  in.unknown_volume = {{0, 0.01}, {4, 0.0}};
  const ReportResult r = WriteReport(dir.path() / "report", {FrontCamera()}, in, {});
  EXPECT_EQ(r.plots.size(), 6u);
  const std::string html = ReadText(r.index_html);
  for (const char* name : kPlots) {
    const fs::path p = dir.path() / "report" / name;
    ASSERT_TRUE(fs::exists(p)) << name;
    const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
    EXPECT_FALSE(img.empty()) << name;
    EXPECT_GE(img.cols, 200) << name;
    EXPECT_NE(html.find(std::string("src=\"") + name + "\""), std::string::npos) << name;
  }
  EXPECT_NE(html.find("contact_sheet.png"), std::string::npos);
}

TEST(WriteReport, InvalidOptionsThrow) {
  TempDir dir;
  ReportOptions bad;
  bad.label_overlay_alpha = 2;
  EXPECT_THROW(WriteReport(dir.path() / "report", {FrontCamera()}, BaseInput(false), bad), OptionsError);
}

}  // namespace
}  // namespace obscura
