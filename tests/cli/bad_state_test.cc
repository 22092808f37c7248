// SPDX-License-Identifier: Apache-2.0
/// @file bad_state_test.cc
/// @brief Bad accumulated state given back to `obscura`: truncated or corrupt occluder maps and
///        result VDBs, maps of another scene, volume, resolution or integrator, checkpoints of
///        another run or corrupt ones (tests/data/bad/{map,vdb,checkpoint}). Each: exit 3, the
///        file named, no run.json, no map, no temporary.
#include <gtest/gtest.h>

#include "cli/refusal.h"
#include "core/test_dataset.h"
#include "obscura/occluder/occluder_map.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::ExpectRefused;
using testing::RunObscura;

const fs::path kCorpus = fs::path(OBSCURA_SOURCE_DIR) / "tests/data/bad";

class BadState : public ::testing::Test {
 protected:
  /// One tiny dataset and one valid run over frames 0..1 (map, checkpoint after each frame).
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("obscura_bad_state_");
    scene_ = new fs::path(testing::WriteTinyDataset(*dir_ / "data"));
    const testing::RunResult r = RunObscura({"reconstruct", scene_->string(), "--out", (*dir_ / "first").string(),
                                             "--frames", "0:1", "--checkpoint-every", "1", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete dir_;
  }
  static fs::path First() { return *dir_ / "first"; }

  /// `reconstruct` of frame 2 continuing `map`.
  std::vector<std::string> Continue(const fs::path& map, const fs::path& scene = {}) const {
    return {"reconstruct", (scene.empty() ? *scene_ : scene).string(), "--out", out().string(),
            "--frames", "2:2", "--occluder-map", map.string(), "-q"};
  }
  fs::path out() const { return tmp_ / "out"; }
  fs::path CopyOf(const fs::path& file, const std::string& name) const {
    fs::copy_file(file, tmp_ / name, fs::copy_options::overwrite_existing);
    return tmp_ / name;
  }
  /// A second dataset like the first with `edit` applied to its scene.yaml text or calibration.
  fs::path OtherDataset(const std::string& from, const std::string& to, bool move_camera = false) const {
    const fs::path scene = testing::WriteTinyDataset(tmp_ / "other");
    if (!from.empty()) {
      std::string s = testing::ReadText(scene);
      s.replace(s.find(from), from.size(), to);
      testing::WriteText(scene, s);
    }
    if (move_camera) {
      std::vector<Camera> cams = testing::RingCameras(3, 32, 24);
      cams[0].cam_from_world_t.x() += 0.05;
      WriteCamerasOpenCv(tmp_ / "other/calib/cameras.yaml", cams);
    }
    return scene;
  }
  /// The map of a run over frames 0..1 of `scene` (extra options appended).
  fs::path MapOfRun(const fs::path& scene, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"reconstruct", scene.string(), "--out", (tmp_ / "other_out").string(),
                                     "--frames", "0:1", "--no-report", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const testing::RunResult r = RunObscura(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return CopyOf(tmp_ / "other_out/occluder/occluder.ot", "other.ot");
  }

  static testing::TempDir* dir_;
  static fs::path* scene_;
  testing::TempDir tmp_{"obscura_bad_state_case_"};
};
testing::TempDir* BadState::dir_ = nullptr;
fs::path* BadState::scene_ = nullptr;

TEST_F(BadState, TheCheckpointAfterEachFrameKeepsItsMap) {
  // With --checkpoint-every 1 frame 1's map is saved (occluder update) before frame 0's checkpoint
  // is committed (write stage); committing frame 0 must not delete it.
  EXPECT_TRUE(fs::exists(First() / "checkpoint/occluder_000001.ot"));
  EXPECT_FALSE(fs::exists(First() / "checkpoint/occluder_000000.ot"));
  const testing::RunResult r = RunObscura({"reconstruct", scene_->string(), "--out", First().string(), "--frames",
                                           "0:1", "--checkpoint-every", "1", "--resume", "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(BadState, TheSavedMapContinuesCleanly) {
  // The continuation itself is valid, so each refusal below comes from its one defect.
  const testing::RunResult r = RunObscura(Continue(First() / "occluder/occluder.ot"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// --- occluder maps -----------------------------------------------------------------------------------

TEST_F(BadState, TruncatedOccluderMap) {
  const fs::path map = CopyOf(First() / "occluder/occluder.ot", "truncated.ot");
  fs::resize_file(map, fs::file_size(map) / 2);
  ExpectRefused(Continue(map), {"truncated.ot"}, out());
  ExpectRefused({"occluder", "info", map.string()}, {"truncated.ot"});
}

class BadMapFile : public BadState, public ::testing::WithParamInterface<const char*> {};

TEST_P(BadMapFile, IsRefusedNamingTheFile) {
  const fs::path map = kCorpus / "map" / GetParam();
  ExpectRefused(Continue(map), {map.string()}, out());
  ExpectRefused({"occluder", "info", map.string()}, {map.string()});
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadMapFile, ::testing::Values("garbage_payload.ot", "wrong_tree_type.ot", "not_an_octomap.ot"),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

TEST_F(BadState, MapFromAnotherScene) {
  const fs::path map = MapOfRun(OtherDataset("", "", /*move_camera=*/true));
  ExpectRefused(Continue(map), {"other.ot", "written by another run", "cameras (names or calibration) differ"}, out());
}

TEST_F(BadState, MapOfAnotherVolume) {
  const fs::path map = MapOfRun(OtherDataset("max: [0.5, 0.5, 1.0]", "max: [0.5, 0.5, 1.2]"));
  ExpectRefused(Continue(map), {"other.ot", "volume.max z 1.2 (map) vs 1 (this run)"}, out());
}

TEST_F(BadState, MapOfAnotherResolution) {
  const fs::path map = MapOfRun(*scene_, {"--occluder-resolution", "0.05"});
  ExpectRefused(Continue(map), {"other.ot", "resolution 0.05", "--occluder-resolution 0.05"}, out());
}

TEST_F(BadState, MapWrittenWithOtherIntegratorOptions) {
  OccluderMap map = OccluderMap::Load(First() / "occluder/occluder.ot");
  ASSERT_TRUE(map.provenance().known) << "the pipeline stores the integrator options in the map";
  OccluderMapProvenance p = map.provenance();
  p.min_views = 4;
  p.corroborate = !p.corroborate;
  map.SetProvenance(p);
  map.Save(tmp_ / "other_integrator.ot");
  ExpectRefused(Continue(tmp_ / "other_integrator.ot"),
                {"other_integrator.ot", "occluder.integrator.min_views 4 (map) vs 3 (this run)",
                 "occluder.integrator.corroborate"},
                out());
}

// --- result VDBs read by eval ------------------------------------------------------------------------

class BadResultVdb : public BadState {
 protected:
  /// A dataset whose gt/occupancy are the first run's labels, and a copy of the run's result.
  void SetUp() override {
    for (int f = 0; f < 2; ++f) {
      const std::string name = "00000" + std::to_string(f);
      fs::create_directories(*dir_ / "data/gt/occupancy");
      fs::copy_file(First() / "frames" / name / "dynamic.vdb", *dir_ / "data/gt/occupancy" / (name + ".vdb"),
                    fs::copy_options::overwrite_existing);
    }
    fs::copy(First(), result(), fs::copy_options::recursive);
    const testing::RunResult r = RunObscura(Eval());
    ASSERT_EQ(r.exit_code, 0) << "the unbroken result is scored: " << r.err;
  }
  fs::path result() const { return tmp_ / "result"; }
  std::vector<std::string> Eval() const {
    return {"eval", (*dir_ / "data").string(), result().string(), "--frames", "0:1", "--no-occluder", "-q"};
  }
};

TEST_F(BadResultVdb, TruncatedDynamicVdb) {
  const fs::path vdb = result() / "frames/000001/dynamic.vdb";
  fs::resize_file(vdb, fs::file_size(vdb) / 2);
  ExpectRefused(Eval(), {vdb.string(), "cannot read OpenVDB file"});
}

TEST_F(BadResultVdb, CorpusVdbFiles) {
  for (const char* name : {"garbage.vdb", "text.vdb"}) {
    const fs::path vdb = result() / "frames/000000/dynamic.vdb";
    fs::copy_file(kCorpus / "vdb" / name, vdb, fs::copy_options::overwrite_existing);
    ExpectRefused(Eval(), {vdb.string()});
  }
}

// --- checkpoints ------------------------------------------------------------------------------------

TEST_F(BadState, CheckpointOfAnotherRun) {
  fs::create_directories(out());
  fs::copy(First() / "checkpoint", out() / "checkpoint", fs::copy_options::recursive);
  ExpectRefused({"reconstruct", scene_->string(), "--out", out().string(), "--frames", "0:1",
                 "--checkpoint-every", "1", "--resume", "-q"},
                {"checkpoint.json", "key 'parameters.out_dir'", "from another run"}, out());
}

class BadCheckpointFile : public BadState, public ::testing::WithParamInterface<const char*> {};

TEST_P(BadCheckpointFile, IsRefusedNamingTheFile) {
  fs::create_directories(out() / "checkpoint");
  fs::copy_file(kCorpus / "checkpoint" / GetParam(), out() / "checkpoint/checkpoint.json");
  ExpectRefused({"reconstruct", scene_->string(), "--out", out().string(), "--frames", "0:1", "--resume", "-q"},
                {"checkpoint/checkpoint.json"}, out());
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCheckpointFile,
                         ::testing::Values("not_json.json", "wrong_types.json", "map_outside_the_folder.json",
                                           "future_version.json"),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

}  // namespace
}  // namespace obscura
