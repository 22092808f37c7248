// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct_occluder_test.cc
/// @brief `obscura reconstruct` with the static occluder (method part B) on the synthetic `tiny`
///        preset (4 cameras, one pillar, one person walking past it): the map and its exports
///        are written, a run continued from a saved map equals one run over the whole range
///        (issue #5), --resume after a simulated crash equals an uninterrupted run, and the
///        errors of mismatched continuations / options are clear.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/test_dataset.h"
#include "obscura/core/error.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/pipeline/reconstruct.h"
#include "obscura/synth/generator.h"
#include "obscura/synth/synth_spec.h"
#include "obscura/volume/dynamic_vdb.h"
#include "pipeline/analytic_scene.h"
#include "pipeline/same_outputs.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

constexpr int kFrames = 8;  // frames 0..7 of `tiny`

fs::path g_models;  // background and colour models, learned once for every run of the suite

ReconstructOptions Options(const fs::path& out, int first, int last) {
  ReconstructOptions o;
  o.out_dir = out;
  o.models_dir = g_models;
  o.frames = FrameRange{first, last};
  o.report = false;
  o.hull.coarsest_voxel_size_m = 0.64;
  o.occluder.use_prior = true;  // exercise the occluder-aware hull (off by default)
  // Eight frames of one walk reveal the pillar from few directions: R > 0.5 (not the default 0.8)
  // lets the prior act on later frames, which the continuation tests must cover.
  o.occluder.prior.reliability_min = 0.5;
  return o;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

::testing::AssertionResult SameFrame(const fs::path& a, const fs::path& b) {
  const DynamicFrameGrids ga = ReadDynamicVdb(a), gb = ReadDynamicVdb(b);
  if (ga.p_object.size() != gb.p_object.size()) return ::testing::AssertionFailure() << "label count";
  for (size_t k = 0; k < ga.p_object.size(); ++k) {
    auto r = testing::SameGridValues(*ga.p_object[k], *gb.p_object[k]);
    if (!r) return r << " (" << a << ")";
  }
  return testing::SameGridValues(*ga.label, *gb.label) << " (" << a << ")";
}

class ReconstructOccluder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new TempDir;
    synth::SynthOptions so;
    so.frames = kFrames;
    so.contact_sheet = false;
    so.progress = false;
    synth::GenerateDataset(synth::LoadSynthSpec("tiny"), data_->path(), so);
    scene_ = new Scene(LoadScene(data_->path() / "scene.yaml"));
    g_models = data_->path() / "models";
    // The reference: one uninterrupted run over every frame, occluder and prior on (defaults).
    whole_ = new TempDir;
    whole_summary_ = new ReconstructSummary(RunReconstruction(*scene_, Options(whole_->path(), 0, kFrames - 1)));
  }
  static void TearDownTestSuite() {
    delete whole_summary_;
    delete whole_;
    delete scene_;
    delete data_;
  }
  static TempDir* data_;
  static Scene* scene_;
  static TempDir* whole_;
  static ReconstructSummary* whole_summary_;
  TempDir out_;
};
TempDir* ReconstructOccluder::data_ = nullptr;
Scene* ReconstructOccluder::scene_ = nullptr;
TempDir* ReconstructOccluder::whole_ = nullptr;
ReconstructSummary* ReconstructOccluder::whole_summary_ = nullptr;

TEST_F(ReconstructOccluder, WritesTheMapItsExportsAndItsVolumeSeries) {
  const fs::path out = whole_->path();
  for (const char* f : {"occluder/occluder.ot", "occluder/occluder.bt", "occluder/occluder.vdb"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(whole_summary_->occluder_files.size(), 3u);
  const OccluderMap map = OccluderMap::Load(out / "occluder/occluder.ot");
  EXPECT_EQ(map.frames().size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(map.num_views(), static_cast<int>(scene_->cameras.size()));
  EXPECT_DOUBLE_EQ(map.resolution_m(), 0.04);
  EXPECT_GT(map.NumVoxels(), 0) << "a person walking past a pillar gives occluder evidence";
  const nlohmann::json j = ReadJson(out / "run.json");
  ASSERT_TRUE(j.contains("occluder"));
  EXPECT_EQ(j["occluder"]["volume"].size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(j["occluder"]["updates"], kFrames);
  EXPECT_GT(j["occluder"]["voxels_updated_total"].get<long>(), 0);
  EXPECT_EQ(j["occluder"]["map"]["frames_accumulated"], kFrames);
  for (const auto& r : j["per_frame"]) EXPECT_TRUE(r["occluder_updated"].get<bool>());
  EXPECT_EQ(j["per_frame"][0]["occluded_views"], 0) << "the first frame has no map yet";
  int occluded = 0;
  for (const FrameRecord& r : whole_summary_->per_frame) occluded += r.occluded_views;
  EXPECT_GT(occluded, 0) << "the pillar is reliable early enough that the prior acts on later frames, "
                            "so the continuation and resume tests cover the occluder-aware hull";
}

TEST_F(ReconstructOccluder, TheMapIsTheSameWithAndWithoutThePriorInTheHull) {
  // The update's P_G is the occlusion-free hull (eqs. 2-11), not the hull the prior shaped: a
  // false reliable occluder must not grow the hull behind it and so feed more evidence to itself.
  ReconstructOptions o = Options(out_ / "no_prior", 0, kFrames - 1);
  o.occluder.use_prior = false;
  RunReconstruction(*scene_, o);
  const OccluderMap with_prior = OccluderMap::Load(whole_->path() / "occluder/occluder.ot");
  const OccluderMap without = OccluderMap::Load(out_ / "no_prior/occluder/occluder.ot");
  EXPECT_TRUE(with_prior.SameState(without));
  int differing_frames = 0;
  for (int t = 0; t < kFrames; ++t)
    differing_frames += SameFrame(testing::FrameVdbPath(whole_->path(), t), testing::FrameVdbPath(out_ / "no_prior", t)) ? 0 : 1;
  EXPECT_GT(differing_frames, 0) << "the prior changed the hull of some frame (the test is not vacuous)";
}

TEST_F(ReconstructOccluder, TwoRunsContinuedFromTheSavedMapEqualOneRun) {
  const int split = kFrames / 2;
  RunReconstruction(*scene_, Options(out_ / "first", 0, split - 1));
  ReconstructOptions second = Options(out_ / "second", split, kFrames - 1);
  second.occluder.continue_from = out_ / "first/occluder/occluder.ot";
  RunReconstruction(*scene_, second);

  const OccluderMap whole = OccluderMap::Load(whole_->path() / "occluder/occluder.ot");
  const OccluderMap continued = OccluderMap::Load(out_ / "second/occluder/occluder.ot");
  EXPECT_TRUE(whole.SameState(continued)) << "the accumulation continues exactly";
  for (int t = split; t < kFrames; ++t)
    EXPECT_TRUE(SameFrame(testing::FrameVdbPath(whole_->path(), t), testing::FrameVdbPath(out_ / "second", t))) << "frame " << t;
}

TEST_F(ReconstructOccluder, ContinuingAMapThatHasTheFramesIsAnInputErrorAndWritesNothing) {
  ReconstructOptions o = Options(out_ / "again", 2, 3);
  o.occluder.continue_from = whole_->path() / "occluder/occluder.ot";
  try {
    RunReconstruction(*scene_, o);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frame 2"), std::string::npos) << what;
    EXPECT_NE(what.find("occluder.ot"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(out_ / "again/frames"));
}

TEST_F(ReconstructOccluder, ResumeAfterACrashEqualsAnUninterruptedRun) {
  const fs::path out = out_ / "crashed";
  ReconstructOptions o = Options(out, 0, kFrames - 1);
  o.checkpoint_every = 3;  // checkpoints after frames 2 and 5
  RunReconstruction(*scene_, o);
  const nlohmann::json checkpoint = ReadJson(out / "checkpoint/checkpoint.json");
  ASSERT_EQ(checkpoint["last_frame"], 5);
  EXPECT_TRUE(fs::exists(out / "checkpoint/occluder_000005.ot"));
  EXPECT_FALSE(fs::exists(out / "checkpoint/occluder_000002.ot")) << "older checkpoint maps are removed";
  // Simulate a crash during frame 7: frame 6 written after the checkpoint, nothing of the end.
  fs::remove_all(out / "frames/000007");
  fs::remove_all(out / "occluder");
  fs::remove(out / "run.json");

  o.resume = true;
  o.max_frames_in_flight = 3;  // does not change results, so it may differ
  const ReconstructSummary s = RunReconstruction(*scene_, o);
  EXPECT_EQ(s.resumed_after_frame, 5);
  ASSERT_EQ(s.per_frame.size(), 2u);
  EXPECT_EQ(s.per_frame.front().frame, 6);
  const OccluderMap whole = OccluderMap::Load(whole_->path() / "occluder/occluder.ot");
  const OccluderMap resumed = OccluderMap::Load(out / "occluder/occluder.ot");
  EXPECT_TRUE(whole.SameState(resumed));
  for (int t = 6; t < kFrames; ++t)
    EXPECT_TRUE(SameFrame(testing::FrameVdbPath(whole_->path(), t), testing::FrameVdbPath(out, t))) << "frame " << t;
  const nlohmann::json j = ReadJson(out / "run.json");
  EXPECT_EQ(j["occluder"]["volume"].size(), static_cast<size_t>(kFrames)) << "the series survives the crash";
  EXPECT_EQ(j["resume"]["resumed_after_frame"], 5);

  // The same options again: refused when they differ, named in the message.
  o.evidence.sensor.p_detect = 0.8;
  try {
    RunReconstruction(*scene_, o);
    ADD_FAILURE() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("evidence.sensor"), std::string::npos) << e.what();
  }
}

TEST_F(ReconstructOccluder, ResumeWithoutACheckpointIsAUsageError) {
  ReconstructOptions o = Options(out_.path(), 0, 1);
  o.resume = true;
  EXPECT_THROW(RunReconstruction(*scene_, o), UsageError);
}

TEST_F(ReconstructOccluder, OccluderEveryKUpdatesTheFramesDivisibleByK) {
  ReconstructOptions o = Options(out_.path(), 1, 5);
  o.occluder.every = 2;
  o.occluder.use_prior = false;
  const ReconstructSummary s = RunReconstruction(*scene_, o);
  const OccluderMap map = OccluderMap::Load(out_ / "occluder/occluder.ot");
  EXPECT_EQ(map.frames(), (std::vector<int>{2, 4}));
  int updated = 0;
  for (const FrameRecord& r : s.per_frame) {
    updated += r.occluder_updated;
    EXPECT_EQ(r.occluded_views, 0) << "without the prior the hull ignores the map";
  }
  EXPECT_EQ(updated, 2);
}

TEST_F(ReconstructOccluder, WithoutTheOccluderNothingIsWrittenForIt) {
  ReconstructOptions o = Options(out_.path(), 0, 0);
  o.occluder.enabled = false;
  const ReconstructSummary s = RunReconstruction(*scene_, o);
  EXPECT_TRUE(s.occluder_files.empty());
  EXPECT_FALSE(fs::exists(out_ / "occluder"));
  EXPECT_FALSE(ReadJson(out_ / "run.json").contains("occluder"));
}

TEST(ReconstructMultiObject, MasksWithoutBackgroundIsAUsageErrorThatSaysWhy) {
  TempDir data, out;
  testing::SphereSceneOptions so;
  so.cameras = 4;
  so.width = 64;
  so.height = 48;
  so.frames = 1;
  const testing::SphereScene sphere = testing::WriteSphereScene(data.path(), so);
  std::string yaml = testing::ReadText(sphere.scene_file), kept;
  std::istringstream lines(yaml);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("background", 0) != 0) kept += line + "\n";
  testing::WriteText(sphere.scene_file, kept);
  fs::remove_all(data / "background");  // also found by convention
  const Scene scene = LoadScene(sphere.scene_file);
  ASSERT_FALSE(scene.background);
  ReconstructOptions o;
  o.out_dir = out.path();
  o.multi_object.enabled = true;
  try {
    RunReconstruction(scene, o);
    ADD_FAILURE() << "no UsageError";
  } catch (const UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--multi-object"), std::string::npos) << what;
    EXPECT_NE(what.find("background"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(out / "frames"));
}

}  // namespace
}  // namespace obscura
