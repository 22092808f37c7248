// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_stage_test.cc
/// @brief The multi-object stage of `obscura reconstruct` on analytic scenes (vertical cylinders of
///        uniform colour, exact ray casting, per-pixel background model; multiobject/analytic_scene.h):
///        known objects from appearance folders on disk, ghosts of the single-label hull removed,
///        discovery of an unknown person, dynamic.vdb and tracks.csv contracts, bad appearance data.
#include "obscura/pipeline/multi_object_stage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/test_dataset.h"
#include "obscura/appearance/background_model.h"
#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/error.h"
#include "obscura/multiobject/analytic_scene.h"
#include "obscura/volume/dynamic_vdb.h"
#include "obscura/volume/probabilistic_hull.h"

namespace obscura {
namespace {

using multiobject::AnalyticPerson;
using multiobject::AnalyticViews;
using multiobject::MakeRingCameras;
using multiobject::RenderAnalyticViews;
using testing::TempDir;

constexpr double kVoxelM = 0.05;

struct Rig {
  std::vector<Camera> cameras;
  VolumeSpec volume;
};

/// `count` cameras on a ring of radius 4.5 m around a 3.2 x 3.2 x 1.8 m volume at 5 cm.
Rig RingRig(int count) {
  Rig r;
  r.cameras = MakeRingCameras(count, 4.5, 2.5, Eigen::Vector3d(0, 0, 0.9), 128, 96, 90);
  r.volume.min_m = Eigen::Vector3d(-1.6, -1.6, 0.0);
  r.volume.max_m = Eigen::Vector3d(1.6, 1.6, 1.8);
  r.volume.voxel_size_m = kVoxelM;
  return r;
}

AnalyticPerson Person(int label, double x, double y, cv::Vec3b bgr) {
  AnalyticPerson p;
  p.label = label;
  p.center_xy_m = {x, y};
  p.bgr = bgr;
  return p;
}

MultiObjectStageOptions FastOptions() {
  MultiObjectStageOptions o;
  o.enabled = true;
  o.tracker.hull.coarsest_voxel_size_m = 0.4;
  o.tracker.appearance.gmm.components = 2;
  o.store.gmm.components = 2;
  return o;
}

/// Writes appearance/<label>/<camera>/000.png + 000.mask.png: the person alone in every view
/// (mask = the pixels where it is visible), as Scene::objects expects.
SceneObject WriteAppearance(const TempDir& dir, const Rig& rig, const AnalyticPerson& person) {
  SceneObject object;
  object.label = person.label;
  object.appearance_dir = dir / ("appearance/" + std::to_string(person.label));
  const AnalyticViews views = RenderAnalyticViews(rig.cameras, {person}, 3.0, 900 + person.label);
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const auto cam_dir = object.appearance_dir / rig.cameras[c].name;
    std::filesystem::create_directories(cam_dir);
    cv::Mat mask = views.visible_label[c] == person.label;  // 8UC1 0/255
    EXPECT_TRUE(cv::imwrite((cam_dir / "000.png").string(), views.bgr[c]));
    EXPECT_TRUE(cv::imwrite((cam_dir / "000.mask.png").string(), mask));
  }
  return object;
}

Scene MakeScene(const TempDir& dir, const Rig& rig, std::vector<SceneObject> objects) {
  Scene s;
  s.scene_file = dir / "scene.yaml";
  s.root_dir = dir.path();
  s.name = "analytic";
  s.cameras = rig.cameras;
  s.volume = rig.volume;
  s.objects = std::move(objects);
  return s;
}

/// The single-label probabilistic hull of a frame (part A, background against U), as the
/// pipeline computes it before the stage.
openvdb::FloatGrid::Ptr SingleLabelHull(const Rig& rig, const AnalyticViews& views,
                                        const MultiObjectStageOptions& options) {
  SilhouetteSensorOptions sensor;
  sensor.p_detect = options.tracker.sensor.p_detect;
  sensor.p_object_prior = options.tracker.prior.p_dynamic;
  std::vector<cv::Mat> evidence;
  for (const cv::Mat& log_bg : views.log_background)
    evidence.push_back(EvidenceFromLogLikelihoods(
        log_bg, cv::Mat(log_bg.size(), CV_32FC1, cv::Scalar(kLogUniformColorDensity)), sensor));
  HullOptions h = options.tracker.hull;
  h.p_object_prior = options.tracker.prior.p_dynamic;
  return ComputeProbabilisticHull(rig.cameras, evidence, rig.volume, h).p_object;
}

/// Truth of a voxel centre: the label of the person it lies in, more than half a voxel diagonal
/// from the surface; 0 = more than ghost_distance_m (obscura eval's 10 cm) from every person (a
/// ghost if labelled); -2 = in between (not scored: the visual hull of a cylinder seen by four
/// cameras is a prism around it, silhouette-consistent and not a ghost).
int TruthAt(const std::vector<AnalyticPerson>& persons, const openvdb::Coord& c, double ghost_distance_m = 0.10) {
  const Eigen::Vector3d x(c.x() * kVoxelM, c.y() * kVoxelM, c.z() * kVoxelM);
  const double band = 0.5 * kVoxelM * std::sqrt(3.0);
  bool near = false;
  for (const AnalyticPerson& p : persons) {
    const double radial = (x.head<2>() - p.center_xy_m).norm() - p.radius_m;
    const double vertical = std::max(-x.z(), x.z() - p.height_m);
    if (radial <= -band && vertical <= -band) return p.label;
    const double outside = std::hypot(std::max(radial, 0.0), std::max(vertical, 0.0));
    near |= outside <= ghost_distance_m;
  }
  return near ? -2 : 0;
}

TEST(MultiObjectStage, TwoKnownPeopleGetTheirLabelsAndTheHullGhostsAreRemoved) {
  // Four cameras on the axes and two people on a diagonal: the single-label visual hull has two
  // ghosts of the same size as the people, on the other diagonal.
  const Rig rig = RingRig(4);
  TempDir dir;
  const AnalyticPerson a = Person(1, -0.5, 0.5, cv::Vec3b(40, 40, 200));
  const AnalyticPerson b = Person(2, 0.5, -0.5, cv::Vec3b(200, 60, 30));
  const std::vector<AnalyticPerson> persons = {a, b};
  MultiObjectStageOptions options = FastOptions();
  options.tracker.discover = false;
  const Scene scene = MakeScene(dir, rig, {WriteAppearance(dir, rig, a), WriteAppearance(dir, rig, b)});
  MultiObjectStage stage(scene, rig.cameras, rig.volume, options, dir / "models");
  EXPECT_EQ(stage.Labels(), (std::vector<int>{1, 2}));
  EXPECT_TRUE(std::filesystem::exists(ObjectModelPath(dir / "models", 2, "cam3"))) << "models are cached";

  MultiObjectStageFrame out;
  openvdb::FloatGrid::Ptr hull;
  for (int f = 0; f < 3; ++f) {
    const AnalyticViews views = RenderAnalyticViews(rig.cameras, persons, 3.0, 100 + f);
    hull = SingleLabelHull(rig, views, options);
    out = stage.Process(10 + f, (10 + f) * 0.1, views.bgr, views.log_background, hull);
  }

  // Contract: p_object_1, p_object_2, p_unknown, label; frame/time metadata; the volume's lattice.
  ASSERT_EQ(out.grids.p_object.size(), 2u);
  EXPECT_EQ(out.grids.frame, 12);
  EXPECT_DOUBLE_EQ(out.grids.time_s, 1.2);
  EXPECT_EQ(out.grids.p_object[0]->getName(), "p_object_1");
  EXPECT_EQ(out.grids.p_object[1]->getName(), "p_object_2");
  ASSERT_TRUE(out.grids.p_unknown && out.grids.label);
  for (const auto& g : {out.grids.p_object[0], out.grids.p_object[1], out.grids.p_unknown, out.grids.label}) {
    EXPECT_NEAR(g->transform().voxelSize()[0], kVoxelM, 1e-12) << g->getName();
    EXPECT_TRUE(g->transform().indexToWorld(openvdb::Coord(2, -3, 4)).eq(openvdb::Vec3d(0.1, -0.15, 0.2), 1e-12))
        << g->getName() << ": voxel (i,j,k) is centred at (i,j,k) * voxel_size";
    EXPECT_EQ(g->background(), 0.f) << g->getName();
    ASSERT_TRUE(g->getMetadata<openvdb::Int32Metadata>("frame")) << g->getName();
    EXPECT_EQ(g->metaValue<int>("frame"), 12);
  }

  // Labels inside the people, and ghosts (labelled > 10 cm from every person) vs the hull's.
  long labelled = 0, correct = 0, ghost_labels = 0, ghost_hull = 0, inside = 0, recalled = 0, unknown = 0;
  std::set<float> values;
  for (auto it = out.grids.label->cbeginValueOn(); it; ++it) {
    ASSERT_TRUE(it.isVoxelValue());
    values.insert(*it);
    const int truth = TruthAt(persons, it.getCoord());
    if (*it == 0.f) continue;
    if (truth == 0 && *it > 0) ++ghost_labels;
    if (truth <= 0) continue;
    ++labelled;
    if (*it == static_cast<float>(truth)) ++correct;
    if (*it < 0) ++unknown;
  }
  for (auto it = hull->cbeginValueOn(); it; ++it) {
    if (*it <= 0.5f) continue;  // hull voxels seen as foreground by a majority of the views
    const openvdb::CoordBBox box = it.getBoundingBox();
    for (auto c = box.begin(); c; ++c) {
      const int truth = TruthAt(persons, *c);
      if (truth == 0) ++ghost_hull;
      if (truth > 0) {
        ++inside;
        if (out.grids.label->tree().getValue(*c) == static_cast<float>(truth)) ++recalled;
      }
    }
  }
  RecordProperty("ghost_voxels_labelled", static_cast<int>(ghost_labels));
  RecordProperty("ghost_voxels_hull", static_cast<int>(ghost_hull));
  RecordProperty("labelled_inside_correct", static_cast<int>(correct));
  RecordProperty("labelled_inside", static_cast<int>(labelled));
  RecordProperty("recalled", static_cast<int>(recalled));
  RecordProperty("inside_hull", static_cast<int>(inside));
  for (float v : values) EXPECT_TRUE(v == 1.f || v == 2.f || v == -1.f) << "label value " << v;
  ASSERT_GT(labelled, 0);
  EXPECT_GE(static_cast<double>(correct) / labelled, 0.95)
      << correct << " / " << labelled << " (unknown " << unknown << ")";
  ASSERT_GT(ghost_hull, 200) << "the rig must give the single-label hull ghosts";
  EXPECT_LE(ghost_labels, 0.2 * ghost_hull) << "ghost voxels labelled: " << ghost_labels << ", hull: " << ghost_hull;
  EXPECT_GE(static_cast<double>(recalled) / inside, 0.7) << recalled << " / " << inside;

  // tracks.csv rows: one per label, tracked, at the person's position.
  ASSERT_EQ(out.tracks.size(), 2u);
  for (const multiobject::TrackRecord& t : out.tracks) {
    const AnalyticPerson& p = t.label == 1 ? a : b;
    EXPECT_EQ(t.frame, 12);
    EXPECT_EQ(t.state, "tracked") << "label " << t.label;
    EXPECT_LE(std::hypot(t.x_m - p.center_xy_m.x(), t.y_m - p.center_xy_m.y()), 0.1) << "label " << t.label;
    EXPECT_GT(t.volume_m3, 0.5 * M_PI * p.radius_m * p.radius_m * p.height_m) << "label " << t.label;
  }
  const nlohmann::json summary = stage.SummaryJson();
  EXPECT_EQ(summary["frames"], 3);
  EXPECT_EQ(summary["labels"], nlohmann::json({1, 2}));
  EXPECT_TRUE(summary["discoveries"].empty());
  EXPECT_GT(summary["timing"]["total_s"].get<double>(), 0);
}

TEST(MultiObjectStage, UnknownPersonEnteringIsDiscoveredNextToAKnownOne) {
  const Rig rig = RingRig(6);
  TempDir dir;
  const AnalyticPerson known = Person(1, 0.4, 0.5, cv::Vec3b(40, 40, 200));
  const Scene scene = MakeScene(dir, rig, {WriteAppearance(dir, rig, known)});
  MultiObjectStage stage(scene, rig.cameras, rig.volume, FastOptions(), dir / "models");
  std::vector<int> created_at;
  MultiObjectStageFrame out;
  int f = 0;
  for (double x = -1.75; x <= -0.25; x += 0.25, ++f) {  // enters through the -x face
    const AnalyticViews views =
        RenderAnalyticViews(rig.cameras, {known, Person(2, x, -0.3, cv::Vec3b(30, 160, 60))}, 3.0, 200 + f);
    out = stage.Process(f, f * 0.1, views.bgr, views.log_background, nullptr);
    for (int l : out.new_labels) {
      EXPECT_EQ(l, 2) << "the new label follows the known ones";
      created_at.push_back(f);
    }
  }
  ASSERT_EQ(created_at.size(), 1u) << "exactly one new label";
  EXPECT_EQ(stage.Labels(), (std::vector<int>{1, 2}));
  ASSERT_EQ(out.tracks.size(), 2u);
  ASSERT_EQ(out.grids.p_object.size(), 2u);
  EXPECT_EQ(out.grids.p_object[1]->getName(), "p_object_2");
  const nlohmann::json summary = stage.SummaryJson();
  ASSERT_EQ(summary["discoveries"].size(), 1u);
  EXPECT_EQ(summary["discoveries"][0]["label"], 2);
  EXPECT_EQ(summary["discoveries"][0]["frame"], created_at[0]);
}

TEST(MultiObjectStage, StateSavedMidRunAndLoadedIntoAFreshStageContinuesTheSameRun) {
  // --resume: one stage over all frames, against one that stops after frame 2 and saves its
  // state, and a fresh stage that loads it and goes on. The discovered label, the grids and the
  // tracks of the later frames must be those of the uninterrupted run.
  const Rig rig = RingRig(6);
  TempDir dir;
  const AnalyticPerson known = Person(1, 0.4, 0.5, cv::Vec3b(40, 40, 200));
  const Scene scene = MakeScene(dir, rig, {WriteAppearance(dir, rig, known)});
  std::vector<AnalyticViews> frames;
  for (int f = 0; f < 7; ++f)
    frames.push_back(RenderAnalyticViews(
        rig.cameras, {known, Person(2, -1.75 + 0.25 * f, -0.3, cv::Vec3b(30, 160, 60))}, 3.0, 200 + f));
  MultiObjectStage whole(scene, rig.cameras, rig.volume, FastOptions(), dir / "models");
  std::vector<MultiObjectStageFrame> expected;
  for (int f = 0; f < 7; ++f)
    expected.push_back(whole.Process(f, f * 0.1, frames[f].bgr, frames[f].log_background, nullptr));
  {
    MultiObjectStage first(scene, rig.cameras, rig.volume, FastOptions(), dir / "models");
    for (int f = 0; f <= 2; ++f) first.Process(f, f * 0.1, frames[f].bgr, frames[f].log_background, nullptr);
    first.SaveState(dir / "state");
  }
  MultiObjectStage resumed(scene, rig.cameras, rig.volume, FastOptions(), dir / "models");
  resumed.LoadState(dir / "state");
  EXPECT_THROW(resumed.Process(2, 0.2, frames[2].bgr, frames[2].log_background, nullptr), std::logic_error)
      << "the loaded state knows frame 2 is done";
  for (int f = 3; f < 7; ++f) {
    const MultiObjectStageFrame out = resumed.Process(f, f * 0.1, frames[f].bgr, frames[f].log_background, nullptr);
    const MultiObjectStageFrame& want = expected[f];
    ASSERT_EQ(out.tracks.size(), want.tracks.size()) << "frame " << f;
    for (size_t k = 0; k < out.tracks.size(); ++k) {
      EXPECT_EQ(out.tracks[k].label, want.tracks[k].label) << "frame " << f;
      EXPECT_EQ(out.tracks[k].state, want.tracks[k].state) << "frame " << f;
      EXPECT_NEAR(out.tracks[k].x_m, want.tracks[k].x_m, 1e-6) << "frame " << f;
      EXPECT_NEAR(out.tracks[k].y_m, want.tracks[k].y_m, 1e-6) << "frame " << f;
    }
    EXPECT_EQ(out.new_labels, want.new_labels) << "frame " << f;
    long differing = 0, labelled = 0;
    auto acc = want.grids.label->getConstAccessor();
    for (auto it = out.grids.label->cbeginValueOn(); it; ++it, ++labelled)
      if (acc.getValue(it.getCoord()) != *it) ++differing;
    EXPECT_EQ(labelled, static_cast<long>(want.grids.label->activeVoxelCount())) << "frame " << f;
    EXPECT_EQ(differing, 0) << "frame " << f;
  }
  EXPECT_EQ(resumed.Labels(), whole.Labels());
  EXPECT_EQ(resumed.SummaryJson()["discoveries"], whole.SummaryJson()["discoveries"]);
  EXPECT_THROW(resumed.LoadState(dir / "no_such_state"), InputError);
}

TEST(MultiObjectStage, LabelNumbersWithAGapRoundTripThroughDynamicVdb) {
  // Scene objects 1 and 3: the grids are p_object_1..3 with p_object_2 empty, and the label grid
  // holds 3 (not the position 2) where the second person is.
  const Rig rig = RingRig(6);
  TempDir dir;
  const AnalyticPerson a = Person(1, -0.5, 0.0, cv::Vec3b(40, 40, 200));
  const AnalyticPerson c = Person(3, 0.5, 0.1, cv::Vec3b(200, 60, 30));
  MultiObjectStageOptions options = FastOptions();
  options.tracker.discover = false;
  const Scene scene = MakeScene(dir, rig, {WriteAppearance(dir, rig, a), WriteAppearance(dir, rig, c)});
  MultiObjectStage stage(scene, rig.cameras, rig.volume, options, dir / "models");
  const AnalyticViews views = RenderAnalyticViews(rig.cameras, {a, c}, 3.0, 300);
  const MultiObjectStageFrame out = stage.Process(0, 0.0, views.bgr, views.log_background, nullptr);
  EXPECT_EQ(stage.Labels(), (std::vector<int>{1, 3}));
  ASSERT_EQ(out.grids.p_object.size(), 3u);
  EXPECT_EQ(out.grids.p_object[1]->activeVoxelCount(), 0u);
  EXPECT_THROW(stage.Process(0, 0.0, views.bgr, views.log_background, nullptr), std::logic_error)
      << "frames must increase";

  openvdb::initialize();
  const auto path = dir / "frames/000000/dynamic.vdb";
  std::filesystem::create_directories(path.parent_path());
  WriteDynamicVdb(path, out.grids, kVoxelM);
  const DynamicFrameGrids back = ReadDynamicVdb(path);
  ASSERT_EQ(back.p_object.size(), 3u);
  ASSERT_TRUE(back.p_object[2] && back.label);
  for (const AnalyticPerson& p : {a, c}) {
    const openvdb::Coord centre(static_cast<int>(std::lround(p.center_xy_m.x() / kVoxelM)),
                                static_cast<int>(std::lround(p.center_xy_m.y() / kVoxelM)), 18);
    EXPECT_EQ(back.label->tree().getValue(centre), static_cast<float>(p.label));
    EXPECT_GT(back.p_object[p.label - 1]->tree().getValue(centre), 0.5f);
  }
}

TEST(MultiObjectStage, BadAppearanceDataNamesTheObjectAndTheFolder) {
  const Rig rig = RingRig(4);
  MultiObjectStageOptions options = FastOptions();
  {  // A camera folder is missing.
    TempDir dir;
    SceneObject object = WriteAppearance(dir, rig, Person(1, 0, 0, cv::Vec3b(40, 40, 200)));
    std::filesystem::remove_all(object.appearance_dir / "cam2");
    const Scene scene = MakeScene(dir, rig, {object});
    try {
      MultiObjectStage stage(scene, rig.cameras, rig.volume, options, dir / "models");
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("object 1"), std::string::npos) << what;
      EXPECT_NE(what.find("cam2"), std::string::npos) << what;
    }
  }
  {  // Every mask is empty: no view has object pixels.
    TempDir dir;
    SceneObject object = WriteAppearance(dir, rig, Person(4, 0, 0, cv::Vec3b(40, 40, 200)));
    for (const Camera& cam : rig.cameras)
      cv::imwrite((object.appearance_dir / cam.name / "000.mask.png").string(),
                  cv::Mat(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0)));
    const Scene scene = MakeScene(dir, rig, {object});
    try {
      MultiObjectStage stage(scene, rig.cameras, rig.volume, options, dir / "models");
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("object 4"), std::string::npos) << what;
      EXPECT_NE(what.find(object.appearance_dir.string()), std::string::npos) << what;
    }
  }
  {  // Invalid options are a usage error.
    TempDir dir;
    MultiObjectStageOptions bad = options;
    bad.label_threshold = 1.5;
    EXPECT_THROW(MultiObjectStage(MakeScene(dir, rig, {}), rig.cameras, rig.volume, bad, dir / "models"), UsageError);
  }
}

TEST(MultiObjectStageOptions, DefaultsAreValid) {
  MultiObjectStageOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error)) << error;
}

}  // namespace
}  // namespace obscura
