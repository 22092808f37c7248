// SPDX-License-Identifier: Apache-2.0
/// @file real_data_test.cc
/// @brief The real datasets in ../shared/data/real reconstruct, and the reconstruction reprojects
///        onto each view's silhouette: Middlebury dinoSparseRing (16 views, given masks, 1 mm
///        voxels) and the UU 4-camera recording (background subtraction, a few frames).
///
/// Reference silhouettes: the given masks (dino), and the per-pixel foreground decision of the
/// background model, evidence > 0 (UU: there are no true masks). Each view's IoU is printed.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "core/test_dataset.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

const fs::path kReal = fs::path(OBSCURA_SHARED_DIR) / "data/real";

void PrintIoU(const Scene& scene, const ReconstructSummary& s) {
  for (const auto& rec : s.reprojection) {
    std::cout << "[ measure  ] " << scene.name << " frame " << rec.frame << " reprojection IoU vs "
              << s.reprojection_reference << ":";
    for (size_t v = 0; v < rec.iou_per_view.size(); ++v)
      std::cout << " " << scene.cameras[v].name << "=" << rec.iou_per_view[v];
    std::cout << "\n[ measure  ] coverage of the reference:";
    for (size_t v = 0; v < rec.coverage_per_view.size(); ++v)
      std::cout << " " << scene.cameras[v].name << "=" << rec.coverage_per_view[v];
    std::cout << "\n";
  }
  std::cout << "[ measure  ] " << scene.name << ": " << s.per_frame.size() << " frames, per frame (median) "
            << s.per_frame_median_s << " s, peak RSS " << s.peak_rss_mb << " MB\n";
}

Scene DinoScene() { return LoadScene(kReal / "middlebury-dinoSparseRing/contract/scene.yaml"); }

// Every mask pixel's ray meets the object, whose voxels are inside every silhouette and hence in
// the p >= 0.5 set: the reprojection must cover (almost) all of each mask. Sub-voxel parts (1 mm
// voxels, nearest-pixel sampling) may be lost at the rim.
TEST(RealData, MiddleburyDinoReprojectionCoversEveryMask) {
  const fs::path file = kReal / "middlebury-dinoSparseRing/contract/scene.yaml";
  if (!fs::exists(file)) GTEST_SKIP() << "no " << file;
  const Scene scene = DinoScene();
  testing::TempDir out;
  ReconstructOptions o;
  o.out_dir = out.path();
  o.report_frames = 1;
  o.report_thumbnail_width = 160;
  const ReconstructSummary s = RunReconstruction(scene, o);
  ASSERT_EQ(s.reprojection.size(), 1u);
  PrintIoU(scene, s);
  for (size_t v = 0; v < scene.cameras.size(); ++v)
    EXPECT_GE(s.reprojection[0].coverage_per_view[v], 0.97) << scene.cameras[v].name;
}

// The floor (IoU >= 0.9 per view), with the consistent fusion rule (the visual hull's rule).
// With the default independent rule p >= 0.5 is a majority vote (IoU 0.39..0.79 measured).
TEST(RealData, MiddleburyDinoConsistentFusionReprojectsOntoEveryMask) {
  const fs::path file = kReal / "middlebury-dinoSparseRing/contract/scene.yaml";
  if (!fs::exists(file)) GTEST_SKIP() << "no " << file;
  const Scene scene = LoadScene(file);
  testing::TempDir out;
  ReconstructOptions o;
  o.out_dir = out.path();
  o.report_frames = 1;
  o.report_thumbnail_width = 160;
  o.evidence.sensor.fusion = ViewFusion::kConsistent;
  const ReconstructSummary s = RunReconstruction(scene, o);
  ASSERT_EQ(s.evidence_source, "masks");
  ASSERT_EQ(s.reprojection.size(), 1u);
  PrintIoU(scene, s);
  for (size_t v = 0; v < scene.cameras.size(); ++v)
    EXPECT_GE(s.reprojection[0].iou_per_view[v], 0.9) << scene.cameras[v].name;
}

TEST(RealData, UuFourCamerasBackgroundSubtractionReprojects) {
  const fs::path file = kReal / "uu-infomcv-1person/contract/scene.yaml";
  if (!fs::exists(file)) GTEST_SKIP() << "no " << file;
  const Scene scene = LoadScene(file);
  testing::TempDir out;
  ReconstructOptions o;
  o.out_dir = out.path();
  o.frames = FrameRange{100, 102};
  o.report_frames = 2;
  o.report_thumbnail_width = 160;
  o.appearance.background.frame_stride = 4;  // consecutive video frames are strongly correlated
  const ReconstructSummary s = RunReconstruction(scene, o);
  ASSERT_EQ(s.evidence_source, "background");
  ASSERT_EQ(s.per_frame.size(), 3u);
  PrintIoU(scene, s);
  // The reprojection must explain most of each view's foreground decision. It cannot cover all of
  // it (foreground pixels outside the volume or not confirmed by the other views: shadows, noise),
  // and its IoU is low (0.42..0.46 measured) because p >= 0.5 is a majority vote over 4 views
  // (docs/reconstruct.md); the floor 0.8 leaves a margin below the measured 0.86..0.92.
  for (const auto& rec : s.reprojection)
    for (size_t v = 0; v < scene.cameras.size(); ++v)
      EXPECT_GE(rec.coverage_per_view[v], 0.8) << scene.cameras[v].name << " frame " << rec.frame;
  for (const auto& r : s.per_frame) EXPECT_GT(r.occupied_voxels, 1000) << "frame " << r.frame;
}

}  // namespace
}  // namespace obscura
