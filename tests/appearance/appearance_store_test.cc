// SPDX-License-Identifier: Apache-2.0
/// @file appearance_store_test.cc
/// @brief Learn-or-load on a small scene written to disk: first run learns and saves, second run
///        reuses, a changed background range or a corrupt file relearns. Plus the real
///        uu-infomcv-1person scene (skipped when ../shared/data is absent).
#include "obscura/appearance/appearance_store.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "appearance/test_dir.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

// Two cameras of 32x24, 6 background frames each (a camera-specific flat colour plus noise), and
// one object with appearance images for both cameras.
Scene WriteScene(const fs::path& root) {
  Scene s;
  s.root_dir = root;
  s.scene_file = root / "scene.yaml";
  s.name = "store-test";
  for (const char* name : {"camA", "camB"}) {
    Camera c;
    c.name = name;
    c.image_width = 32;
    c.image_height = 24;
    s.cameras.push_back(c);
  }
  s.background = "background/{camera}/{frame:06d}.png";
  s.background_range = FrameRange{0, 5};
  cv::RNG rng(1);
  for (size_t c = 0; c < s.cameras.size(); ++c) {
    fs::create_directories(root / "background" / s.cameras[c].name);
    for (int f = 0; f <= 5; ++f) {
      cv::Mat img(24, 32, CV_8UC3);
      rng.fill(img, cv::RNG::NORMAL, cv::Scalar(50 + 40 * c, 100, 150), cv::Scalar::all(3));
      cv::imwrite(root / "background" / s.cameras[c].name / cv::format("%06d.png", f), img);
    }
    const fs::path app = root / "appearance" / "1" / s.cameras[c].name;
    fs::create_directories(app);
    cv::Mat img(24, 32, CV_8UC3), mask(24, 32, CV_8UC1, cv::Scalar(255));
    rng.fill(img, cv::RNG::NORMAL, cv::Scalar(20, 200, 60 + 50 * c), cv::Scalar::all(5));
    cv::imwrite((app / "a.png").string(), img);
    cv::imwrite((app / "a.mask.png").string(), mask);
  }
  s.objects.push_back({1, root / "appearance" / "1"});
  return s;
}

TEST(AppearanceStore, FirstRunLearnsAndSavesSecondRunReuses) {
  testing::TempDir dir;
  const Scene scene = WriteScene(dir.path() / "scene");
  const fs::path cache = dir.path() / "cache";
  AppearanceStoreOptions options;
  const auto first = LearnOrLoadBackgroundModels(scene, cache, options);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[1].Source().camera_name, "camB");
  EXPECT_NEAR(first[1].Mean().at<cv::Vec3f>(5, 5)[0], 90, 6);
  const fs::path saved = BackgroundModelPath(cache, "camB");
  ASSERT_TRUE(fs::exists(saved));

  // Reuse: prove the file is read (not relearned) by making relearning impossible.
  fs::remove_all(scene.root_dir / "background");
  const auto second = LearnOrLoadBackgroundModels(scene, cache, options);
  EXPECT_EQ(cv::norm(second[1].Mean(), first[1].Mean(), cv::NORM_INF), 0.0);

  // A different background range makes the saved models stale: relearning needs the frames.
  Scene changed = scene;
  changed.background_range = FrameRange{0, 3};
  EXPECT_THROW(LearnOrLoadBackgroundModels(changed, cache, options), InputError);
}

TEST(AppearanceStore, StaleOrCorruptModelIsRelearned) {
  testing::TempDir dir;
  const Scene scene = WriteScene(dir.path() / "scene");
  const fs::path cache = dir.path() / "cache";
  AppearanceStoreOptions options;
  const auto first = LearnOrLoadBackgroundModels(scene, cache, options);
  std::ofstream(BackgroundModelPath(cache, "camA"), std::ios::trunc) << "garbage";
  Scene changed = scene;
  changed.background_range = FrameRange{1, 4};
  const auto second = LearnOrLoadBackgroundModels(changed, cache, options);
  EXPECT_EQ(second[0].Source().first_frame, 1);
  EXPECT_EQ(second[0].FramesUsed(), 4);
  // The relearned models were saved again, and are valid files for camA.
  EXPECT_EQ(BackgroundModel::Load(BackgroundModelPath(cache, "camA"), "camA").FramesUsed(), 4);
}

TEST(AppearanceStore, ObjectModelsLearnedPerViewAndReused) {
  testing::TempDir dir;
  const Scene scene = WriteScene(dir.path() / "scene");
  const fs::path cache = dir.path() / "cache";
  AppearanceStoreOptions options;
  options.gmm.components = 2;
  const auto first = LearnOrLoadObjectModels(scene, cache, options);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(first[0].size(), 2u);
  // Per view: camB's object is redder than camA's.
  EXPECT_GT(first[0][1].LogDensity({20, 200, 110}), first[0][0].LogDensity({20, 200, 110}));
  ASSERT_TRUE(fs::exists(ObjectModelPath(cache, 1, "camB")));
  const auto second = LearnOrLoadObjectModels(scene, cache, options);
  EXPECT_NEAR(second[0][1].LogDensity({20, 200, 110}), first[0][1].LogDensity({20, 200, 110}), 1e-9);
  // New options -> relearned with them (and saved).
  options.gmm.components = 3;
  const auto third = LearnOrLoadObjectModels(scene, cache, options);
  EXPECT_EQ(third[0][0].Source().options_summary, SummarizeColorGmmOptions(options.gmm));
  EXPECT_EQ(ColorGmm::Load(ObjectModelPath(cache, 1, "camA")).Source().options_summary,
            SummarizeColorGmmOptions(options.gmm));
  // A changed appearance folder makes the cache stale; here it is gone, so relearning fails.
  fs::remove_all(scene.root_dir / "appearance" / "1" / "camA");
  EXPECT_THROW(LearnOrLoadObjectModels(scene, cache, options), InputError);
}

TEST(AppearanceStore, ViewWithTooFewObjectPixelsGetsAnEmptyModel) {
  testing::TempDir dir;
  const Scene scene = WriteScene(dir.path() / "scene");
  cv::Mat mask(24, 32, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 2, 2)).setTo(255);  // 4 pixels: the object is barely visible in camB
  cv::imwrite((scene.root_dir / "appearance" / "1" / "camB" / "a.mask.png").string(), mask);
  const auto models = LearnOrLoadObjectModels(scene, dir.path() / "cache", {});
  EXPECT_FALSE(models[0][0].Empty());
  ASSERT_TRUE(models[0][1].Empty());
  // An empty model explains nothing: the evidence equals the mixture with L_k = 0.
  const cv::Mat frame(24, 32, CV_8UC3, cv::Scalar(20, 200, 110));
  const auto backgrounds = LearnOrLoadBackgroundModels(scene, "", {});
  ForegroundEvidenceOptions options;
  const cv::Mat ev = ComputeForegroundEvidence(frame, backgrounds[1], options, {&models[0][1]}).evidence;
  EXPECT_TRUE(cv::checkRange(ev));
  PixelLikelihoods pl = ComputePixelLikelihoods(frame, backgrounds[1], {}, options.Likelihood());
  pl.log_uniform += std::log(options.uniform_weight);  // w_U L_U alone
  EXPECT_LT(cv::norm(ev, ForegroundEvidence(pl, options.sensor, 1.0), cv::NORM_INF), 1e-4);
}

TEST(AppearanceStore, SceneWithoutBackgroundIsInputError) {
  testing::TempDir dir;
  Scene scene = WriteScene(dir.path() / "scene");
  scene.background.reset();
  EXPECT_THROW(LearnOrLoadBackgroundModels(scene, dir.path() / "cache", {}), InputError);
}

// The real scene: background.avi per camera. Checks that a background frame is almost all
// background and that a frame with the person has a plausible foreground fraction. Set
// OBSCURA_APPEARANCE_DEBUG_DIR to also write evidence PNGs there.
TEST(AppearanceStoreRealData, UuInfomcvOnePersonBackgroundSubtraction) {
  const fs::path scene_file =
      fs::path(OBSCURA_SHARED_DIR) / "data/real/uu-infomcv-1person/contract/scene.yaml";
  if (!fs::exists(scene_file)) GTEST_SKIP() << "no shared data at " << scene_file;
  const Scene scene = LoadScene(scene_file);
  AppearanceStoreOptions options;
  options.background.frame_stride = 16;  // keeps the test fast; the statistics barely change
  const auto models = LearnOrLoadBackgroundModels(scene, "", options);
  FrameSource bg(scene, *scene.background, "background", FrameSource::Kind::kColor);
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  const char* debug_dir = std::getenv("OBSCURA_APPEARANCE_DEBUG_DIR");
  ForegroundEvidenceOptions ev_options;
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    // A background frame that was not used for learning (stride 16 skips frame 1).
    const cv::Mat empty = bg.Read(static_cast<int>(c), 1);
    const cv::Mat ev_empty = ComputeForegroundEvidence(empty, models[c], ev_options).evidence;
    const double fg_empty = cv::countNonZero(ev_empty > 0) / static_cast<double>(ev_empty.total());
    const cv::Mat frame = frames.Read(static_cast<int>(c), 200);
    // Variants: no window and no shadows (strict), no shadows, default (window + shadows).
    ForegroundEvidenceOptions strict = ev_options;
    strict.background_neighborhood_radius_px = 0;
    strict.shadow.enabled = false;
    ForegroundEvidenceOptions no_shadow = ev_options;
    no_shadow.shadow.enabled = false;
    const cv::Mat ev_no_shadow = ComputeForegroundEvidence(frame, models[c], no_shadow).evidence;
    const double fg_no_shadow = cv::countNonZero(ev_no_shadow > 0) / static_cast<double>(ev_no_shadow.total());
    const cv::Mat ev_strict = ComputeForegroundEvidence(frame, models[c], strict).evidence;
    const double fg_strict = cv::countNonZero(ev_strict > 0) / static_cast<double>(ev_strict.total());
    const ForegroundEvidenceResult r = ComputeForegroundEvidence(frame, models[c], ev_options);
    const double fg = cv::countNonZero(r.evidence > 0) / static_cast<double>(r.evidence.total());
    std::printf("camera %s: foreground fraction %.4f on background frame 1, %.4f on frame 200 "
                "(%.4f without shadows, %.4f also without the window); gain (%.3f %.3f %.3f)%s\n",
                scene.cameras[c].name.c_str(), fg_empty, fg, fg_no_shadow, fg_strict, r.compensation.gain_bgr[0],
                r.compensation.gain_bgr[1], r.compensation.gain_bgr[2],
                r.compensation.valid ? "" : " (not trusted)");
    EXPECT_LT(fg_empty, 0.02) << scene.cameras[c].name;
    EXPECT_GT(fg, 0.005) << scene.cameras[c].name;  // a person is in view
    EXPECT_LT(fg, 0.4) << scene.cameras[c].name;
    EXPECT_LT(fg, fg_no_shadow) << scene.cameras[c].name;         // the floor shadows go
    EXPECT_LT(fg_no_shadow, fg_strict) << scene.cameras[c].name;  // misregistered edges go
    if (debug_dir != nullptr) {
      cv::Mat vis;
      r.evidence.convertTo(vis, CV_8UC1, 255.0 / (2 * std::log(9.0)), 127.5);
      cv::Mat both;
      cv::cvtColor(vis, vis, cv::COLOR_GRAY2BGR);
      cv::Mat vis_strict;
      ev_strict.convertTo(vis_strict, CV_8UC1, 255.0 / (2 * std::log(9.0)), 127.5);
      cv::cvtColor(vis_strict, vis_strict, cv::COLOR_GRAY2BGR);
      cv::Mat vis_no_shadow;
      ev_no_shadow.convertTo(vis_no_shadow, CV_8UC1, 255.0 / (2 * std::log(9.0)), 127.5);
      cv::cvtColor(vis_no_shadow, vis_no_shadow, cv::COLOR_GRAY2BGR);
      cv::hconcat(std::vector<cv::Mat>{frame, vis_strict, vis_no_shadow, vis}, both);
      cv::imwrite((fs::path(debug_dir) / (scene.cameras[c].name + "_evidence_200.png")).string(), both);
    }
  }
}

}  // namespace
}  // namespace obscura
