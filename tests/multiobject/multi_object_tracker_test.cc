// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_tracker_test.cc
/// @brief Algorithm 1 on short analytic sequences: discovery of a person entering from the
///        boundary, re-identification after leaving and returning, known objects, output grids.
#include "obscura/multiobject/multi_object_tracker.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <map>

#include "obscura/core/error.h"
#include "obscura/multiobject/analytic_scene.h"

namespace obscura::multiobject {
namespace {

struct Rig {
  std::vector<Camera> cameras;
  VolumeSpec volume;
};

Rig SmallRig() {
  Rig r;
  r.cameras = MakeRingCameras(6, 4.5, 2.5, Eigen::Vector3d(0, 0, 0.9), 128, 96, 90);
  r.volume.min_m = Eigen::Vector3d(-1.6, -1.6, 0.0);
  r.volume.max_m = Eigen::Vector3d(1.6, 1.6, 1.8);
  r.volume.voxel_size_m = 0.05;
  return r;
}

MultiObjectOptions FastOptions() {
  MultiObjectOptions o;
  o.hull.coarsest_voxel_size_m = 0.4;
  o.appearance.gmm.components = 2;
  return o;
}

MultiObjectFrameInput Frame(const Rig& rig, const std::vector<AnalyticPerson>& persons, int f) {
  const AnalyticViews views = RenderAnalyticViews(rig.cameras, persons, 3.0, 100 + f);
  MultiObjectFrameInput in;
  in.frame = f;
  in.time_s = f * 0.1;
  in.bgr = views.bgr;
  in.log_background = views.log_background;
  return in;
}

AnalyticPerson Walker(double x, double y) {
  AnalyticPerson p;
  p.label = 1;
  p.center_xy_m = {x, y};
  p.bgr = cv::Vec3b(30, 160, 60);  // green
  return p;
}

TEST(MultiObjectTracker, PersonEnteringFromTheBoundaryGetsOneLabelAndKeepsItOnReturn) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, FastOptions());
  // x positions: enters from the -x side, walks in, leaves through the -x side, comes back.
  std::vector<double> xs;
  for (double x = -1.75; x <= 0.0; x += 0.25) xs.push_back(x);  // enter
  for (double x = -0.25; x >= -2.6; x -= 0.35) xs.push_back(x);  // leave (ends outside)
  xs.push_back(-3.0);
  for (double x = -1.75; x <= -0.5; x += 0.25) xs.push_back(x);  // return
  int first_label_frame = -1;
  std::vector<int> created;
  std::string last_state;
  for (int f = 0; f < static_cast<int>(xs.size()); ++f) {
    const MultiObjectFrameResult r = tracker.ProcessFrame(Frame(rig, {Walker(xs[f], 0.1)}, f));
    created.insert(created.end(), r.new_labels.begin(), r.new_labels.end());
    if (!r.new_labels.empty() && first_label_frame < 0) first_label_frame = f;
    ASSERT_EQ(r.tracks.size(), static_cast<size_t>(tracker.NumObjects()));
    if (!r.tracks.empty()) last_state = r.tracks[0].state;
  }
  ASSERT_EQ(created.size(), 1u) << "exactly one label for the one person";
  EXPECT_GE(first_label_frame, 2);
  EXPECT_LE(first_label_frame, 6);
  EXPECT_EQ(tracker.NumObjects(), 1) << "the returning person keeps label 1";
  EXPECT_EQ(last_state, "tracked");
}

TEST(MultiObjectTracker, KnownObjectsAreTrackedAndWrittenAsGrids) {
  const Rig rig = SmallRig();
  MultiObjectOptions opt = FastOptions();
  opt.discover = false;
  MultiObjectTracker tracker(rig.cameras, rig.volume, opt);
  AnalyticPerson a = Walker(-0.4, 0.0), b = Walker(0.45, 0.1);
  a.label = 1;
  a.bgr = cv::Vec3b(40, 40, 200);
  b.label = 2;
  b.bgr = cv::Vec3b(200, 60, 30);
  for (const AnalyticPerson& p : {a, b}) {
    std::vector<ColorGmm> models;
    for (const Camera& c : rig.cameras) models.push_back(UniformColorModel(p.bgr, 8.0, p.label, c.name));
    tracker.AddObject(p.label, models);
  }
  MultiObjectFrameResult r;
  for (int f = 0; f < 3; ++f) {
    a.center_xy_m.x() += 0.05;
    r = tracker.ProcessFrame(Frame(rig, {a, b}, f));
  }
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].state, "tracked");
  EXPECT_LE(std::hypot(r.tracks[0].x_m - a.center_xy_m.x(), r.tracks[0].y_m - a.center_xy_m.y()), 0.1);
  EXPECT_LE(std::hypot(r.tracks[1].x_m - b.center_xy_m.x(), r.tracks[1].y_m - b.center_xy_m.y()), 0.1);
  openvdb::initialize();
  const DynamicFrameGrids g = BuildMultiObjectGrids(r, 0.01);
  ASSERT_EQ(g.p_object.size(), 2u);
  EXPECT_EQ(g.p_object[0]->getName(), "p_object_1");
  EXPECT_EQ(g.p_unknown->getName(), "p_unknown");
  // Label grid: the voxel at each person's centre carries its label.
  for (const AnalyticPerson& p : {a, b}) {
    const openvdb::Coord c(static_cast<int>(std::lround(p.center_xy_m.x() / 0.05)),
                           static_cast<int>(std::lround(p.center_xy_m.y() / 0.05)), 18);
    EXPECT_EQ(g.label->tree().getValue(c), static_cast<float>(p.label));
  }
}

// Issue 6 (plaza-s1: labels of people not yet in the scene kept a few stray voxels for 20-40
// frames): a known label that localization finds absent is "lost" in tracks.csv and has no voxel
// in the output grids; its posterior mass went to U. Here the absent label's colour model matches
// a small unmodelled object (a bag: 0.12 m radius, 0.8 m high) whose volume is below the
// localization's presence volume (raised to 0.1 m3 for this scene), so the inference gives the
// absent label voxels (counted, so the check is not vacuous).
TEST(MultiObjectTracker, AbsentKnownLabelHasNoVoxelsInTheOutputGrids) {
  const Rig rig = SmallRig();
  MultiObjectOptions opt = FastOptions();
  opt.discover = false;
  opt.localization.min_volume_m3 = 0.1;
  MultiObjectTracker tracker(rig.cameras, rig.volume, opt);
  AnalyticPerson a = Walker(-0.4, 0.0), bag = Walker(0.5, 0.2);
  a.bgr = cv::Vec3b(40, 40, 200);
  bag.label = 3;
  bag.radius_m = 0.12;
  bag.height_m = 0.8;
  bag.bgr = cv::Vec3b(200, 60, 30);
  for (const cv::Vec3b& bgr : {a.bgr, bag.bgr}) {
    std::vector<ColorGmm> models;
    for (const Camera& c : rig.cameras) models.push_back(UniformColorModel(bgr, 8.0, tracker.NumObjects() + 1, c.name));
    tracker.AddObject(tracker.NumObjects() + 1, models);
  }
  size_t moved = 0;
  MultiObjectFrameResult r;
  openvdb::initialize();
  for (int f = 0; f < 3; ++f) {
    r = tracker.ProcessFrame(Frame(rig, {a, bag}, f));
    moved += r.absent_label_voxels;
    ASSERT_EQ(r.tracks.size(), 2u);
    EXPECT_EQ(r.tracks[0].state, "tracked");
    EXPECT_EQ(r.tracks[1].state, "lost");
    for (size_t v = 0; v < r.refined.voxels(); ++v) {
      const float* p = r.refined.Row(v);
      ASSERT_EQ(p[2], 0.f) << "the absent label keeps no posterior";
      ASSERT_NEAR(p[0] + p[1] + p[3], 1.f, 1e-5f);
    }
    const DynamicFrameGrids g = BuildMultiObjectGrids(r, 0.01);
    EXPECT_EQ(g.p_object[1]->activeVoxelCount(), 0u);
    for (auto it = g.label->cbeginValueOn(); it; ++it) ASSERT_NE(*it, 2.f);
  }
  EXPECT_GT(moved, 0u) << "the scene must give the absent label stray voxels, else this checks nothing";
}

/// Three known people in a row (the middle one occluded by the others in some views), added to
/// `tracker` with their colour models.
std::vector<AnalyticPerson> AddThreeKnownPeople(const Rig& rig, MultiObjectTracker* tracker) {
  const cv::Vec3b colours[3] = {{40, 40, 200}, {200, 60, 30}, {30, 160, 60}};
  std::vector<AnalyticPerson> persons;
  for (int k = 0; k < 3; ++k) {
    AnalyticPerson p = Walker(-0.5 + 0.5 * k, 0.15 * (k % 2));
    p.label = k + 1;
    p.bgr = colours[k];
    persons.push_back(p);
    std::vector<ColorGmm> models;
    for (const Camera& c : rig.cameras) models.push_back(UniformColorModel(p.bgr, 8.0, p.label, c.name));
    tracker->AddObject(p.label, models);
  }
  return persons;
}

/// The three people of AddThreeKnownPeople, two frames.
std::vector<MultiObjectFrameResult> RunThreeKnownPeople(const MultiObjectOptions& options) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, options);
  const std::vector<AnalyticPerson> persons = AddThreeKnownPeople(rig, &tracker);
  std::vector<MultiObjectFrameResult> out;
  for (int f = 0; f < 2; ++f) out.push_back(tracker.ProcessFrame(Frame(rig, persons, f)));
  return out;
}

int64_t VoxelKey(const Eigen::Vector3i& c) {
  return (static_cast<int64_t>(c.x() + 4096) << 26) | (static_cast<int64_t>(c.y() + 4096) << 13) | (c.z() + 4096);
}

int Argmax(const LabelDistributions& d, size_t v) {
  const float* p = d.Row(v);
  return static_cast<int>(std::max_element(p, p + d.num_labels) - p);
}

TEST(MultiObjectTracker, DroppingDecidedEmptyVoxelsKeepsTheFullEvaluationsLabels) {
  MultiObjectOptions full = FastOptions();
  full.discover = false;
  full.decided_empty_p = 1.0;  // every active voxel through every pass (the paper)
  full.blocks.enabled = false;  // the voxel-resolution rule alone (blocks: the next test)
  MultiObjectOptions dropped = full;
  dropped.decided_empty_p = 0.99;
  const MultiObjectFrameResult a = RunThreeKnownPeople(full).back();
  const MultiObjectFrameResult b = RunThreeKnownPeople(dropped).back();
  EXPECT_EQ(a.decided_empty_voxels, 0u);
  ASSERT_GT(b.decided_empty_voxels, a.active.size() / 4) << "the scene must have decided voxels to drop";
  EXPECT_LT(b.refined_evaluations, a.refined_evaluations);
  std::map<int64_t, size_t> kept;
  for (size_t v = 0; v < b.active.size(); ++v) kept[VoxelKey(b.active.ijk[v])] = v;
  // Stated tolerance: at most 0.5 % of the full evaluation's labelled voxels change their argmax
  // (a dropped voxel counts as ∅), and every dropped voxel was ∅ in the full evaluation but as many.
  long labelled = 0, changed = 0, dropped_labelled = 0;
  for (size_t v = 0; v < a.active.size(); ++v) {
    const int la = Argmax(a.refined, v);
    const auto it = kept.find(VoxelKey(a.active.ijk[v]));
    const int lb = it == kept.end() ? 0 : Argmax(b.refined, it->second);
    labelled += la != 0;
    changed += la != lb && (la != 0 || lb != 0);
    dropped_labelled += it == kept.end() && la != 0;
  }
  ASSERT_GT(labelled, 500);
  EXPECT_LE(changed, 0.005 * labelled) << changed << " of " << labelled;
  EXPECT_LE(dropped_labelled, 0.005 * labelled) << dropped_labelled << " of " << labelled;
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    EXPECT_NEAR(a.tracks[k].x_m, b.tracks[k].x_m, 0.01) << "label " << a.tracks[k].label;
    EXPECT_NEAR(a.tracks[k].y_m, b.tracks[k].y_m, 0.01) << "label " << a.tracks[k].label;
  }
}

std::vector<AnalyticPerson> ThreePeople() {
  const cv::Vec3b colours[3] = {{40, 40, 200}, {200, 60, 30}, {30, 160, 60}};
  std::vector<AnalyticPerson> persons;
  for (int k = 0; k < 3; ++k) {
    AnalyticPerson p = Walker(-0.5 + 0.5 * k, 0.15 * (k % 2));  // as RunThreeKnownPeople
    p.label = k + 1;
    p.bgr = colours[k];
    persons.push_back(p);
  }
  return persons;
}

/// Label precision against the analytic people (argmax != ∅ voxels whose centre lies in the
/// person of that label) and the labelled volume outside every person (ghost, voxels).
std::pair<double, long> PrecisionAndGhost(const MultiObjectFrameResult& r,
                                          const std::vector<AnalyticPerson>& persons) {
  long labelled = 0, correct = 0, ghost = 0;
  for (size_t v = 0; v < r.active.size(); ++v) {
    const int l = Argmax(r.refined, v);
    if (l == 0 || l > static_cast<int>(persons.size())) continue;
    ++labelled;
    bool inside_any = false;
    for (const AnalyticPerson& p : persons) inside_any |= p.Contains(r.active.Center(v));
    correct += persons[l - 1].Contains(r.active.Center(v));
    ghost += !inside_any;
  }
  return {labelled > 0 ? double(correct) / labelled : 0.0, ghost};
}

TEST(MultiObjectTracker, CoarseToFineBlocksKeepTheFullEvaluationsLabelsExceptAtBoundaries) {
  // MultiObjectOptions::blocks (block_inference.h) against the full evaluation (every active voxel
  // through every pass at voxel resolution, the paper): three people, 6 views (128x96), 5 cm
  // voxels, so 10 cm blocks against people of radius 0.2 m: most labelled voxels lie within a
  // voxel of a label boundary, the hardest case for blocks.
  MultiObjectOptions full = FastOptions();
  full.discover = false;
  full.decided_empty_p = 1.0;
  full.blocks.enabled = false;
  MultiObjectOptions blocks = FastOptions();
  blocks.discover = false;
  ASSERT_TRUE(blocks.blocks.enabled);
  const MultiObjectFrameResult a = RunThreeKnownPeople(full).back();
  const MultiObjectFrameResult b = RunThreeKnownPeople(blocks).back();
  ASSERT_GT(b.block_evaluations, 0u);
  EXPECT_LT(b.refined_evaluations, a.refined_evaluations / 2) << "the blocks must save work";
  std::map<int64_t, size_t> in_a, in_b;
  for (size_t v = 0; v < a.active.size(); ++v) in_a[VoxelKey(a.active.ijk[v])] = v;
  for (size_t v = 0; v < b.active.size(); ++v) in_b[VoxelKey(b.active.ijk[v])] = v;
  // A boundary voxel of the full evaluation: one of its 26 neighbours has another argmax (an
  // inactive neighbour counts as ∅).
  auto label_a = [&](const Eigen::Vector3i& c) {
    const auto it = in_a.find(VoxelKey(c));
    return it == in_a.end() ? 0 : Argmax(a.refined, it->second);
  };
  long labelled = 0, boundary_labelled = 0, changed = 0, changed_inside = 0, inside = 0;
  double sum_abs_inside = 0;
  const int L = a.refined.num_labels;
  for (size_t v = 0; v < a.active.size(); ++v) {
    const Eigen::Vector3i c = a.active.ijk[v];
    const int la = Argmax(a.refined, v);
    const auto it = in_b.find(VoxelKey(c));
    const int lb = it == in_b.end() ? 0 : Argmax(b.refined, it->second);
    bool boundary = false;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) boundary |= label_a(c + Eigen::Vector3i(dx, dy, dz)) != la;
    labelled += la != 0;
    boundary_labelled += la != 0 && boundary;
    if (la != lb && (la != 0 || lb != 0)) {
      ++changed;
      changed_inside += !boundary;
    }
    if (boundary || la == 0) continue;
    ++inside;  // interior of a label region: posterior bound
    for (int l = 0; l < L; ++l) {
      const double pb = it == in_b.end() ? (l == 0 ? 1.0 : 0.0) : b.refined.Row(it->second)[l];
      sum_abs_inside += std::abs(a.refined.Row(v)[l] - pb);
    }
  }
  ASSERT_GT(labelled, 500);
  ASSERT_GT(inside, 100);
  // Stated tolerance (docs/multiobject.md): away from label boundaries the labels are those of the
  // full evaluation (<= 0.5 % of the labelled voxels differ; measured 0.1 %) and the posterior's
  // L1 distance is <= 0.3 on average (measured 0.25: the block's prior-decided interior); at
  // boundaries (here 82 % of the labelled voxels) up to 20 % of the labelled voxels differ
  // (measured 16 %, mostly voxels the full evaluation calls ∅), and against the truth the label
  // precision is at most 0.03 lower (measured 0.831 -> 0.810) and the ghost at most 1.5x
  // (measured 1.36x; blocks.fine_passes = 2: 0.836 and 1.13x).
  EXPECT_LE(changed_inside, 0.005 * labelled) << changed_inside << " of " << labelled;
  EXPECT_LE(changed, 0.20 * labelled) << changed << " of " << labelled << " (" << boundary_labelled
                                      << " at boundaries)";
  EXPECT_LE(sum_abs_inside / inside, 0.3);
  const auto persons = ThreePeople();
  const auto [precision_a, ghost_a] = PrecisionAndGhost(a, persons);
  const auto [precision_b, ghost_b] = PrecisionAndGhost(b, persons);
  EXPECT_GE(precision_b, precision_a - 0.03) << "full " << precision_a << ", blocks " << precision_b;
  EXPECT_LE(ghost_b, 1.5 * ghost_a) << "full " << ghost_a << ", blocks " << ghost_b;
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    EXPECT_NEAR(a.tracks[k].x_m, b.tracks[k].x_m, 0.02) << "label " << a.tracks[k].label;
    EXPECT_NEAR(a.tracks[k].y_m, b.tracks[k].y_m, 0.02) << "label " << a.tracks[k].label;
  }
  std::printf("labelled %ld (%ld at boundaries), changed %ld (%ld inside), mean L1 inside %.3f, "
              "precision %.3f -> %.3f, ghost %ld -> %ld voxels, evaluations %zu -> %zu\n",
              labelled, boundary_labelled, changed, changed_inside, sum_abs_inside / inside, precision_a,
              precision_b, ghost_a, ghost_b, a.refined_evaluations, b.refined_evaluations);
}

TEST(MultiObjectTracker, IdenticalInputGivesBitwiseIdenticalResultsWhateverTheThreadCount) {
  // Every parallel loop of the tracker (hull, projections, terms, coarse, buffers, refined) writes
  // disjoint outputs in a fixed order, so a second run, and a run on one thread, are bit for bit
  // the same as the first.
  MultiObjectOptions options = FastOptions();
  options.discover = false;
  const std::vector<MultiObjectFrameResult> a = RunThreeKnownPeople(options);
  std::vector<MultiObjectFrameResult> b = RunThreeKnownPeople(options);
  for (size_t f = 0; f < a.size(); ++f) EXPECT_EQ(a[f].refined.p, b[f].refined.p) << "second run, frame " << f;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    b = RunThreeKnownPeople(options);
  }
  ASSERT_EQ(a.size(), b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(a[f].active.ijk, b[f].active.ijk) << "frame " << f;
    EXPECT_EQ(a[f].coarse.p, b[f].coarse.p) << "frame " << f;
    EXPECT_EQ(a[f].refined.p, b[f].refined.p) << "frame " << f;
  }
}

TEST(MultiObjectTracker, SavedAndReloadedStateContinuesExactlyAsAnUninterruptedRun) {
  const Rig rig = SmallRig();
  // The walker enters (discovery candidates, then a new label with online colour models), leaves
  // and returns (re-identification): the state crosses the split at frame 10 in every form.
  std::vector<double> xs;
  for (double x = -1.75; x <= 0.0; x += 0.25) xs.push_back(x);
  for (double x = -0.25; x >= -2.6; x -= 0.35) xs.push_back(x);
  xs.push_back(-3.0);
  for (double x = -1.75; x <= -0.5; x += 0.25) xs.push_back(x);
  xs.resize(20);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("obscura_tracker_state_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       std::to_string(reinterpret_cast<uintptr_t>(&rig)));
  std::filesystem::remove_all(dir);
  MultiObjectTracker whole(rig.cameras, rig.volume, FastOptions());
  MultiObjectTracker first(rig.cameras, rig.volume, FastOptions());
  std::vector<MultiObjectFrameResult> expected, got;
  for (int f = 0; f < 20; ++f) expected.push_back(whole.ProcessFrame(Frame(rig, {Walker(xs[f], 0.1)}, f)));
  for (int f = 0; f < 10; ++f) got.push_back(first.ProcessFrame(Frame(rig, {Walker(xs[f], 0.1)}, f)));
  first.SaveState(dir);
  MultiObjectTracker resumed(rig.cameras, rig.volume, FastOptions());
  resumed.LoadState(dir);
  EXPECT_EQ(resumed.NumObjects(), first.NumObjects());
  for (int f = 10; f < 20; ++f) got.push_back(resumed.ProcessFrame(Frame(rig, {Walker(xs[f], 0.1)}, f)));
  std::filesystem::remove_all(dir);
  int labelled_frames = 0;
  for (int f = 0; f < 20; ++f) {
    const MultiObjectFrameResult& a = expected[f];
    const MultiObjectFrameResult& b = got[f];
    ASSERT_EQ(a.label_ids, b.label_ids) << "frame " << f;
    EXPECT_EQ(a.new_labels, b.new_labels) << "frame " << f;
    EXPECT_EQ(a.reidentified_labels, b.reidentified_labels) << "frame " << f;
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    for (size_t t = 0; t < a.tracks.size(); ++t) {
      EXPECT_EQ(a.tracks[t].state, b.tracks[t].state) << "frame " << f;
      EXPECT_NEAR(a.tracks[t].x_m, b.tracks[t].x_m, 1e-6);
      EXPECT_NEAR(a.tracks[t].y_m, b.tracks[t].y_m, 1e-6);
    }
    ASSERT_EQ(a.refined.p.size(), b.refined.p.size()) << "frame " << f;
    for (size_t k = 0; k < a.refined.p.size(); ++k) ASSERT_NEAR(a.refined.p[k], b.refined.p[k], 1e-4) << "frame " << f;
    labelled_frames += !a.label_ids.empty() && f >= 10;
  }
  EXPECT_GT(labelled_frames, 0) << "the label must exist after the split for the test to mean something";
}

TEST(MultiObjectTracker, LoadStateRejectsAMissingOrForeignState) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, FastOptions());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("obscura_tracker_state_bad_" + std::to_string(reinterpret_cast<uintptr_t>(&rig)));
  std::filesystem::remove_all(dir);
  EXPECT_THROW(tracker.LoadState(dir), InputError);
  tracker.SaveState(dir);
  Rig other = SmallRig();
  other.cameras.pop_back();
  MultiObjectTracker fewer(other.cameras, other.volume, FastOptions());
  EXPECT_THROW(fewer.LoadState(dir), InputError);
  std::filesystem::remove_all(dir);
}

TEST(MultiObjectTracker, RejectsMismatchedInputs) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, FastOptions());
  MultiObjectFrameInput in;
  EXPECT_THROW(tracker.ProcessFrame(in), InputError);
  EXPECT_THROW(tracker.AddObject(1, {}), InputError);
}


// Issue 6, the cluster-s1 ghost (docs/multiobject.md, "Ghosts on cluster-s1"): the labels can only
// remove voxels from the caller's active set, never add any, so a ghost voxel of the multi-object
// output is always a voxel the caller's hull kept (with background subtraction, 83 % of them were
// floor shadows that the independent-fusion hull keeps and the adaptive one rejects). With
// coarse-to-fine blocks, a settled labelled block gives its posterior to its voxels: only to its
// active ones. Here the active set is the three people's cylinders (grown by a voxel) with one
// horizontal layer removed through all of them, so every block at that layer is half active.
TEST(MultiObjectTracker, LabelsOnlyVoxelsOfTheCallersActiveSetEvenInsideSettledBlocks) {
  const Rig rig = SmallRig();
  MultiObjectOptions options = FastOptions();
  options.discover = false;
  ASSERT_TRUE(options.blocks.enabled);
  MultiObjectTracker tracker(rig.cameras, rig.volume, options);
  const std::vector<AnalyticPerson> persons = AddThreeKnownPeople(rig, &tracker);
  const double s = rig.volume.voxel_size_m;
  const int removed_k = 17;  // z = 0.85 m; blocks pair layers (16, 17)
  ActiveVoxels active;
  active.voxel_size_m = s;
  for (int k = 0; k <= 36; ++k)
    for (int j = -32; j <= 32; ++j)
      for (int i = -32; i <= 32; ++i) {
        const Eigen::Vector3d x(i * s, j * s, k * s);
        bool near = false;
        for (const AnalyticPerson& p : persons)
          near |= x.z() <= p.height_m + s && (x.head<2>() - p.center_xy_m).norm() <= p.radius_m + s;
        if (near && k != removed_k) active.ijk.emplace_back(i, j, k);
      }
  MultiObjectFrameResult r;
  for (int f = 0; f < 2; ++f) {
    MultiObjectFrameInput in = Frame(rig, persons, f);
    in.active = &active;
    r = tracker.ProcessFrame(in);
  }
  ASSERT_LT(r.fine_voxels, r.active.size()) << "some blocks must settle for the check to mean anything";
  std::map<int64_t, int> given;
  for (const Eigen::Vector3i& c : active.ijk) given[VoxelKey(c)] = 1;
  long labelled_next_to_layer = 0;
  for (size_t v = 0; v < r.active.size(); ++v) {
    const Eigen::Vector3i c = r.active.ijk[v];
    EXPECT_TRUE(given.count(VoxelKey(c))) << "voxel " << c.transpose() << " is not in the given active set";
    labelled_next_to_layer += Argmax(r.refined, v) != 0 && (c.z() == removed_k - 1 || c.z() == removed_k + 1);
  }
  ASSERT_GT(labelled_next_to_layer, 50) << "the layers around the removed one must be labelled";
  openvdb::initialize();
  const DynamicFrameGrids g = BuildMultiObjectGrids(r, 0.01);
  long in_removed_layer = 0;
  for (auto it = g.label->cbeginValueOn(); it; ++it) in_removed_layer += it.getCoord().z() == removed_k;
  EXPECT_EQ(in_removed_layer, 0);
}

namespace start_window {  // issue 22: people inside the volume at the run's (chunk's) first frame

/// Frame f of a sequence where two people are inside from the first frame: label 1 stands, label 2
/// walks back and forth along x (about 0.09 m per frame); `distractor` adds a third person outside
/// the volume (x = 2.3 m; the volume ends at 1.6 m), seen by the cameras.
std::vector<AnalyticPerson> PeopleInside(int f, bool distractor = false) {
  AnalyticPerson a = Walker(0.5, -0.5), b = Walker(0.9 * std::sin(0.1 * f), 0.55);
  a.label = 1;
  a.bgr = cv::Vec3b(40, 40, 200);
  b.label = 2;
  b.bgr = cv::Vec3b(200, 60, 30);
  std::vector<AnalyticPerson> persons = {a, b};
  if (distractor) {
    AnalyticPerson d = Walker(2.3, 0.1 * std::cos(0.1 * f));
    d.label = 3;
    d.bgr = cv::Vec3b(30, 160, 60);
    persons.push_back(d);
  }
  return persons;
}

struct StartRun {
  std::vector<int> new_label_frames;
  std::map<int, int> person_of_label;  // label id -> true person label at its creation
  int switches = 0;                     // frames where a label's track is nearer another person
  double accuracy = 0;                  // last frame: correct label among the labelled true-object voxels
  int true_voxels = 0;
};

int NearestPerson(const std::vector<AnalyticPerson>& persons, double x, double y) {
  int best = 0;
  double best_d = 1e9;
  for (const AnalyticPerson& p : persons) {
    const double d = std::hypot(p.center_xy_m.x() - x, p.center_xy_m.y() - y);
    if (d < best_d) best_d = d, best = p.label;
  }
  return best;
}

StartRun RunFrom(int first_frame, int frames, bool distractor) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, FastOptions());
  StartRun out;
  MultiObjectFrameResult r;
  std::vector<AnalyticPerson> persons;
  for (int f = first_frame; f < first_frame + frames; ++f) {
    persons = PeopleInside(f, distractor);
    r = tracker.ProcessFrame(Frame(rig, persons, f));
    for (const TrackRecord& t : r.tracks) {
      if (t.state == "lost") continue;
      const int person = NearestPerson(persons, t.x_m, t.y_m);
      if (t.state == "new") {
        out.new_label_frames.push_back(f);
        out.person_of_label[t.label] = person;
      } else if (out.person_of_label.count(t.label) && out.person_of_label[t.label] != person) {
        ++out.switches;
      }
    }
  }
  int correct = 0, labelled = 0;
  const int L = r.refined.num_labels;
  for (size_t v = 0; v < r.active.size(); ++v) {
    const int truth = TrueLabelAt(persons, r.active.Center(v));
    if (truth == 0) continue;
    ++out.true_voxels;
    const float* p = r.refined.Row(v);
    const int k = static_cast<int>(std::max_element(p, p + L) - p);
    if (k == 0 || k == L - 1) continue;  // ∅ or U
    ++labelled;
    correct += out.person_of_label[r.label_ids[k - 1]] == truth;
  }
  out.accuracy = labelled ? static_cast<double>(correct) / labelled : 0.0;
  return out;
}

void ExpectEachInsidePersonLabelledOnce(const StartRun& run, int first_frame) {
  ASSERT_EQ(run.new_label_frames.size(), 2u) << "one label per person inside, none for anything else";
  for (int f : run.new_label_frames) EXPECT_LE(f, first_frame + 4) << "within 5 frames of the run's start";
  std::vector<int> persons;
  for (const auto& [label, person] : run.person_of_label) persons.push_back(person);
  std::sort(persons.begin(), persons.end());
  EXPECT_EQ(persons, (std::vector<int>{1, 2})) << "each label on a different person inside the volume";
  EXPECT_EQ(run.switches, 0);
  EXPECT_GT(run.true_voxels, 100);
  EXPECT_GE(run.accuracy, 0.95) << "colour models trained from each person's own unoccluded pixels";
}

TEST(MultiObjectTracker, PeopleStandingAndWalkingInsideFromFrameZeroGetOneLabelEach) {
  ExpectEachInsidePersonLabelledOnce(RunFrom(0, 8, false), 0);
}

TEST(MultiObjectTracker, ChunkStartingMidSequenceLabelsThePeopleInsideAtItsFirstFrame) {
  ExpectEachInsidePersonLabelledOnce(RunFrom(50, 8, false), 50);
}

TEST(MultiObjectTracker, DistractorOutsideTheVolumeGetsNoLabelAtTheRunsStart) {
  const StartRun run = RunFrom(0, 8, true);
  ExpectEachInsidePersonLabelledOnce(run, 0);
  for (const auto& [label, person] : run.person_of_label) EXPECT_NE(person, 3) << "label " << label;
}

// The start window ends: the same people appearing inside only after it (an interior blob that
// did not cross the boundary, as a hull ghost would) get no label.
TEST(MultiObjectTracker, PeopleAppearingInsideAfterTheStartWindowGetNoLabel) {
  const Rig rig = SmallRig();
  MultiObjectTracker tracker(rig.cameras, rig.volume, FastOptions());
  int created = 0;
  for (int f = 0; f < 12; ++f)
    created += static_cast<int>(
        tracker.ProcessFrame(Frame(rig, f < 5 ? std::vector<AnalyticPerson>{} : PeopleInside(f), f)).new_labels.size());
  EXPECT_EQ(created, 0);
}

// A state saved inside the start window (start-window candidates with their colours) resumes
// exactly as the uninterrupted run.
TEST(MultiObjectTracker, StateSavedInTheStartWindowResumesItExactly) {
  const Rig rig = SmallRig();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("obscura_tracker_start_state_" + std::to_string(reinterpret_cast<uintptr_t>(&rig)));
  std::filesystem::remove_all(dir);
  MultiObjectTracker whole(rig.cameras, rig.volume, FastOptions()), first(rig.cameras, rig.volume, FastOptions());
  std::vector<std::vector<int>> expected, got;
  for (int f = 20; f < 26; ++f) expected.push_back(whole.ProcessFrame(Frame(rig, PeopleInside(f), f)).new_labels);
  for (int f = 20; f < 22; ++f) got.push_back(first.ProcessFrame(Frame(rig, PeopleInside(f), f)).new_labels);
  first.SaveState(dir);
  MultiObjectTracker resumed(rig.cameras, rig.volume, FastOptions());
  resumed.LoadState(dir);
  std::filesystem::remove_all(dir);
  for (int f = 22; f < 26; ++f) got.push_back(resumed.ProcessFrame(Frame(rig, PeopleInside(f), f)).new_labels);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(whole.NumObjects(), 2);
  EXPECT_EQ(resumed.NumObjects(), 2);
}

}  // namespace start_window

}  // namespace
}  // namespace obscura::multiobject
