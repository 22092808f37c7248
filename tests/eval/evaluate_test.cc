// SPDX-License-Identifier: Apache-2.0
/// @file evaluate_test.cc
/// @brief The evaluator on hand-built gt and result folders with known answers.
///
/// All scenes live in a 1 m cube at 2 cm (see eval_dataset.h). Each test states the analytic value
/// it expects: a box of n voxels along x shifted by one voxel has IoU (n - 1) / (n + 1); a ghost
/// blob far from the truth has exactly its own volume; a label swap is 2 identity switches.
#include "obscura/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/eval_dataset.h"
#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

using testing::Box;
using testing::EmptyGrid;
using testing::EvalDataset;
using testing::SetBox;

constexpr double kVoxelM3 = testing::kEvalVoxelM * testing::kEvalVoxelM * testing::kEvalVoxelM;

openvdb::FloatGrid::Ptr BoxGrid(const openvdb::CoordBBox& box, float label, double h = testing::kEvalVoxelM) {
  auto g = EmptyGrid("label", h);
  SetBox(*g, box, label);
  return g;
}

EvalOptions NoOccluder() {
  EvalOptions o;
  o.score_occluder = false;
  o.threaded = false;
  return o;
}

TEST(EvaluateResult, ResultIdenticalToTheTruthScoresPerfectly) {
  EvalDataset ds(3);
  for (int f = 0; f < 3; ++f) {
    auto truth = BoxGrid(Box(f, -3, 5, f + 9, 3, 30), 1.0f);
    SetBox(*truth, Box(-20, -20, 0, -15, -15, 40), 2.0f);
    ds.WriteTruth(f, truth);
    ds.WriteResult(f, truth->deepCopy());
  }
  ds.WriteEmptyOccluders();
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result());
  ASSERT_TRUE(s.foreground_iou && s.object_iou && s.label_precision);
  EXPECT_DOUBLE_EQ(*s.foreground_iou, 1.0);
  EXPECT_DOUBLE_EQ(*s.object_iou, 1.0);
  EXPECT_DOUBLE_EQ(*s.label_precision, 1.0);
  EXPECT_EQ(s.ghost_m3_per_frame, 0.0);
  EXPECT_EQ(s.id_switches, 0);
  EXPECT_EQ(s.objects_true, 2);
  EXPECT_EQ(s.objects_matched, 2);
  EXPECT_EQ(s.per_frame.size(), 3u);
  EXPECT_NEAR(s.per_frame[0].true_m3, (10 * 7 * 26 + 6 * 6 * 41) * kVoxelM3, 1e-12);
  EXPECT_FALSE(s.track_error_mm);  // no tracks.csv
  ASSERT_TRUE(s.occluder);
  EXPECT_FALSE(s.occluder->raw.precision);  // nothing predicted, nothing true: undefined
}

TEST(EvaluateResult, BoxShiftedByOneVoxelHasIouNMinusOneOverNPlusOne) {
  const int n = 10;
  EvalDataset ds(1);
  ds.WriteTruth(0, BoxGrid(Box(0, 0, 5, n - 1, 3, 8), 1.0f));
  ds.WriteResult(0, BoxGrid(Box(1, 0, 5, n, 3, 8), 4.0f));
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_NEAR(*s.foreground_iou, double(n - 1) / (n + 1), 1e-12);
  EXPECT_NEAR(*s.object_iou, double(n - 1) / (n + 1), 1e-12);
  EXPECT_NEAR(*s.label_precision, double(n - 1) / n, 1e-12);
  EXPECT_EQ(s.ghost_m3_per_frame, 0.0);  // one voxel away is within 10 cm
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].predicted_label, 4);
  EXPECT_NEAR(s.per_frame[0].object_iou.at(1), double(n - 1) / (n + 1), 1e-12);
}

TEST(EvaluateResult, LabelSwapOverTimeIsCountedAsIdSwitches) {
  // Objects A (label 1) and B (label 2); predicted labels 7 / 8 swap at frame 4 of 6.
  EvalDataset ds(6);
  const openvdb::CoordBBox a = Box(-20, -20, 5, -14, -14, 20), b = Box(10, 10, 5, 16, 16, 20);
  for (int f = 0; f < 6; ++f) {
    auto truth = BoxGrid(a, 1.0f);
    SetBox(*truth, b, 2.0f);
    ds.WriteTruth(f, truth);
    const bool swapped = f >= 4;
    auto result = BoxGrid(a, swapped ? 8.0f : 7.0f);
    SetBox(*result, b, swapped ? 7.0f : 8.0f);
    ds.WriteResult(f, result);
  }
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_EQ(s.id_switches, 2);
  EXPECT_EQ(s.per_frame[4].id_switches, 2);
  EXPECT_EQ(s.per_frame[5].id_switches, 0);
  EXPECT_DOUBLE_EQ(*s.foreground_iou, 1.0);  // label-agnostic
  EXPECT_NEAR(*s.label_precision, 4.0 / 6.0, 1e-12);
  // Object A matched to 7: 4 perfect frames, then 2 frames with no intersection and union 2 |A|.
  EXPECT_NEAR(*s.object_iou, 4.0 / 8.0, 1e-12);
}

TEST(EvaluateResult, GhostBlobFarAwayCountsWithItsExactVolume) {
  EvalDataset ds(2);
  const openvdb::CoordBBox truth_box = Box(0, 0, 5, 9, 9, 20);
  for (int f = 0; f < 2; ++f) {
    ds.WriteTruth(f, BoxGrid(truth_box, 1.0f));
    auto result = BoxGrid(truth_box, 1.0f);
    SetBox(*result, Box(-25, 0, 5, -23, 2, 7), 3.0f);  // 27 voxels, 46..50 cm away: ghost
    result->tree().setValueOn(openvdb::Coord(-5, 4, 10), 3.0f);  // exactly 10 cm away: not a ghost
    result->tree().setValueOn(openvdb::Coord(-6, 4, 10), 3.0f);  // 12 cm away: ghost
    // 4 voxels diagonally off the corner (0,0,5): 11.3 cm (Euclidean), a ghost although a cube
    // neighbourhood of 5 voxels would contain it.
    result->tree().setValueOn(openvdb::Coord(-4, -4, 5), 3.0f);
    if (f == 1) result->tree().setValueOn(openvdb::Coord(0, 20, 30), -1.0f);  // a U voxel far away
    ds.WriteResult(f, result);
  }
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_NEAR(s.per_frame[0].ghost_m3, 29 * kVoxelM3, 1e-15);
  EXPECT_NEAR(s.per_frame[1].ghost_m3, 30 * kVoxelM3, 1e-15);
  EXPECT_NEAR(s.ghost_m3_per_frame, 29.5 * kVoxelM3, 1e-15);
  EXPECT_NEAR(s.per_frame[1].unknown_m3, kVoxelM3, 1e-15);
  const double n = 10 * 10 * 16;
  EXPECT_NEAR(*s.per_frame[0].foreground_iou, n / (n + 30), 1e-12);
  EXPECT_EQ(s.unmatched_predicted_labels, std::vector<int>{3});
}

TEST(EvaluateResult, CoarserResultIsSampledAtTruthVoxelCentres) {
  // Coarse voxel I (4 cm) holds the 2 cm centres 2I - 1 and 2I, so coarse [0, 3] = fine [-1, 6].
  EvalDataset ds(1);
  ds.WriteTruth(0, BoxGrid(Box(-1, -1, 3, 6, 2, 6), 1.0f));
  ds.WriteResult(0, BoxGrid(Box(0, 0, 2, 3, 1, 3), 1.0f, 0.04));
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_TRUE(s.resampled);
  EXPECT_DOUBLE_EQ(s.result_voxel_size_m, 0.04);
  EXPECT_DOUBLE_EQ(*s.foreground_iou, 1.0);
  // One coarse voxel less along x removes 2 fine columns of 4 x 4: IoU = 6 / 8.
  ds.WriteResult(0, BoxGrid(Box(0, 0, 2, 2, 1, 3), 1.0f, 0.04));
  EXPECT_NEAR(*EvaluateResult(ds.dataset(), ds.result(), NoOccluder()).foreground_iou, 6.0 / 8.0, 1e-12);
}

TEST(EvaluateResult, TilesCountAsTheVoxelsTheyCover) {
  EvalDataset ds(1);
  ds.WriteTruth(0, BoxGrid(Box(0, 0, 8, 15, 7, 15), 1.0f));  // two leaves, voxel by voxel
  auto result = EmptyGrid("label");
  result->tree().fill(Box(0, 0, 8, 7, 7, 15), 1.0f, true);  // one leaf as a tile
  ASSERT_EQ(result->tree().activeTileCount(), 1u);
  ds.WriteResult(0, result);
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_NEAR(*s.foreground_iou, 0.5, 1e-12);
  EXPECT_NEAR(s.per_frame[0].predicted_m3, 512 * kVoxelM3, 1e-15);
}

TEST(EvaluateResult, OnlyThePartOfATrueObjectInsideTheVolumeCounts) {
  EvalDataset ds(1);
  ds.WriteTruth(0, BoxGrid(Box(20, 0, 0, 29, 3, 3), 1.0f));  // x = 26..29 lie outside (max 25)
  ds.WriteResult(0, BoxGrid(Box(20, 0, 0, 25, 3, 3), 1.0f));
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_DOUBLE_EQ(*s.foreground_iou, 1.0);
  EXPECT_EQ(s.predicted_voxels_outside_volume, 0);
}

TEST(EvaluateResult, TrackErrorIsTheGroundPlaneDistanceOfMatchedLabels) {
  EvalDataset ds(2);
  for (int f = 0; f < 2; ++f) {
    ds.WriteTruth(f, BoxGrid(Box(0, 0, 5, 9, 9, 20), 1.0f));
    ds.WriteResult(f, BoxGrid(Box(0, 0, 5, 9, 9, 20), 5.0f));
  }
  testing::WriteText(ds.dataset() / "gt/objects.json",
                     R"({"objects": [{"label": 1, "path": [[0, 0], [1, 1]]}],
                         "frames": [{"frame": 0, "objects": [{"label": 1, "ground": [0.1, 0.2], "partly_in_volume": true}]},
                                    {"frame": 1, "objects": [{"label": 1, "ground": [0.2, 0.2], "partly_in_volume": true},
                                                             {"label": 2, "ground": [3.0, 3.0], "partly_in_volume": false}]}]})");
  testing::WriteText(ds.result() / "tracks.csv",
                     "frame,label,x,y,z,volume_m3,state\n"
                     "0,5,0.13,0.24,0.9,0.1,new\n"       // 30, 40 mm off: 50 mm
                     "1,5,0.2,0.17,0.9,0.1,tracked\n"    // 30 mm off
                     "1,9,3.0,3.0,0.9,0.1,tracked\n"     // unmatched label: ignored
                     "1,5,9.0,9.0,0.9,0.1,lost\n");      // lost: ignored
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  ASSERT_TRUE(s.track_error_mm);
  EXPECT_EQ(s.track_truth, "objects.json");
  EXPECT_EQ(s.track_samples, 2);
  EXPECT_NEAR(*s.track_error_mm, 40.0, 1e-9);
  EXPECT_NEAR(s.per_frame[0].track_error_mm.at(1), 50.0, 1e-9);

  // Without objects.json the truth is the voxel centroid: box centre (4.5, 4.5) * 2 cm.
  std::filesystem::remove(ds.dataset() / "gt/objects.json");
  testing::WriteText(ds.result() / "tracks.csv", "frame,label,x,y,z,volume_m3,state\n0,5,0.09,0.12,0.9,0.1,new\n");
  const EvalSummary c = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  EXPECT_EQ(c.track_truth, "occupancy_centroid");
  EXPECT_NEAR(*c.track_error_mm, 30.0, 1e-9);
}

TEST(EvaluateResult, DiscoveryLatencyReentryAndSpuriousLabelsFromTheFolders) {
  // Object 1: partly in at frame 1, wholly in at 2 and 3 (objects.json), gone at 4, back at 5.
  // Predicted label 5 covers it from frame 3 on; label 9 is a ghost far away at frames 0-1.
  EvalDataset ds(6);
  const openvdb::CoordBBox person = Box(0, 0, 5, 9, 9, 20), ghost = Box(-20, -20, 5, -15, -15, 10);
  for (int f = 0; f < 6; ++f) {
    ds.WriteTruth(f, f == 0 || f == 4 ? EmptyGrid("label") : BoxGrid(person, 1.0f));
    auto result = EmptyGrid("label");
    if (f == 3 || f == 5) SetBox(*result, person, 5.0f);
    if (f <= 1) SetBox(*result, ghost, 9.0f);
    ds.WriteResult(f, result);
  }
  testing::WriteText(ds.dataset() / "gt/objects.json",
                     R"({"frames": [{"frame": 1, "objects": [{"label": 1, "ground": [0.1, 0.1], "in_volume": false}]},
                                    {"frame": 2, "objects": [{"label": 1, "ground": [0.1, 0.1], "in_volume": true}]},
                                    {"frame": 3, "objects": [{"label": 1, "ground": [0.1, 0.1], "in_volume": true}]},
                                    {"frame": 5, "objects": [{"label": 1, "ground": [0.1, 0.1], "in_volume": true}]}]})");
  testing::WriteText(ds.result() / "tracks.csv", "frame,label,x,y,z,volume_m3,state\n3,5,0.1,0.1,0.9,0.1,new\n");
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), NoOccluder());
  ASSERT_TRUE(s.discovery);
  const DiscoveryScore& d = *s.discovery;
  ASSERT_EQ(d.objects.size(), 1u);
  ASSERT_EQ(d.objects[0].episodes.size(), 2u);
  EXPECT_EQ(d.objects[0].episodes[0].first_frame, 1);
  EXPECT_EQ(d.objects[0].episodes[0].entered_frame, 2);
  EXPECT_EQ(d.objects[0].episodes[0].latency_frames, 1);
  EXPECT_EQ(d.objects[0].episodes[1].latency_frames, 0);
  EXPECT_EQ(d.objects[0].keeps_label, true);
  EXPECT_EQ(d.max_latency_frames, 1);
  ASSERT_EQ(d.spurious.size(), 1u);
  EXPECT_EQ(d.spurious[0].label, 9);
  EXPECT_EQ(d.max_spurious_run_frames, 2);
  // Every predicted voxel on the person carries its matched label; the ghost is off every object.
  EXPECT_DOUBLE_EQ(*s.label_accuracy_on_objects, 1.0);
  EXPECT_LT(*s.label_precision, 1.0);
  EXPECT_NE(ToText(s).find("keeps its label"), std::string::npos);
  EXPECT_EQ(ToJson(s)["discovery"]["max_spurious_run_frames"], 2);

  std::filesystem::remove(ds.result() / "tracks.csv");  // a single-label run: no discovery block
  EXPECT_FALSE(EvaluateResult(ds.dataset(), ds.result(), NoOccluder()).discovery);
}

TEST(EvaluateResult, OccluderPrecisionAndRecallOnAWallWithAPersonBehind) {
  // Camera cam0 (at index x = -100.7) looks along +x through a one-voxel wall (x = -4, y and z in
  // [-10, 10] x [15, 35]) at a person (x = 5..8, y = -8..-3) behind it: the revealed wall is the
  // person's "shadow" on it, all at y <= -3 (the other camera looks along +y, away from the
  // person). The DDA itself is checked against brute force in revealed_occluder_test.
  EvalDataset ds(2);
  const openvdb::CoordBBox wall = Box(-4, -10, 15, -4, 10, 35);
  for (int f = 0; f < 2; ++f) {
    ds.WriteTruth(f, BoxGrid(Box(5, -8, 22, 8, -3, 28), 1.0f));
    ds.WriteResult(f, BoxGrid(Box(5, -8, 22, 8, -3, 28), 1.0f));
  }
  ds.WriteTruthOccluder(BoxGrid(wall, 1.0f));
  // Predicted: x = -3..-2. x = -3 is within one voxel of the truth, x = -2 is not: precision 1/2.
  // Reliable only where y >= 2 (within one voxel: y >= 1), away from the revealed shadow.
  auto p = EmptyGrid("p_occluder", testing::kEvalVoxelM, 0.1f);
  auto r = EmptyGrid("reliability");
  SetBox(*p, Box(-3, -10, 15, -2, 10, 35), 0.9f);
  SetBox(*r, Box(-3, -10, 15, -2, 1, 35), 0.5f);
  SetBox(*r, Box(-3, 2, 15, -2, 10, 35), 0.95f);
  ds.WriteResultOccluder(p, r);
  EvalOptions options;
  options.threaded = false;
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result(), options);
  ASSERT_TRUE(s.occluder);
  const OccluderScore& o = *s.occluder;
  EXPECT_EQ(o.truth_voxels, 21 * 21);
  EXPECT_GT(o.revealed_voxels, 20);
  EXPECT_LT(o.revealed_voxels, o.truth_voxels / 2);
  EXPECT_NEAR(o.revealed_m3, o.revealed_voxels * kVoxelM3, 1e-15);
  EXPECT_EQ(o.raw.predicted_voxels, 2 * 21 * 21);
  EXPECT_NEAR(*o.raw.precision, 0.5, 1e-12);
  EXPECT_NEAR(*o.raw.recall, 1.0, 1e-12);
  EXPECT_NEAR(*o.raw.recall_all, 1.0, 1e-12);
  EXPECT_EQ(o.reliable.predicted_voxels, 2 * 9 * 21);
  EXPECT_NEAR(*o.reliable.precision, 0.5, 1e-12);
  EXPECT_NEAR(*o.reliable.recall, 0.0, 1e-12);               // the revealed shadow is not reliable
  EXPECT_NEAR(*o.reliable.recall_all, 10.0 / 21.0, 1e-12);   // rows y = 1..10 of the wall
}

TEST(EvaluateResult, CoarserOccluderMapIsScoredWithinOneMapVoxel) {
  // A 4 cm map cell I holds the 2 cm centres 2I - 1, 2I. Truth wall at fine x = -4 -> map x = -2.
  EvalDataset ds(1);
  ds.WriteTruth(0, BoxGrid(Box(5, -8, 22, 8, -3, 28), 1.0f));
  ds.WriteResult(0, BoxGrid(Box(5, -8, 22, 8, -3, 28), 1.0f));
  ds.WriteTruthOccluder(BoxGrid(Box(-4, -10, 15, -4, 10, 35), 1.0f));
  auto p = EmptyGrid("p_occluder", 0.04, 0.1f);
  auto r = EmptyGrid("reliability", 0.04);
  SetBox(*p, Box(-3, -5, 8, -1, 5, 17), 0.9f);  // map x = -3, -2, -1: all within one map voxel of -2
  SetBox(*p, Box(1, -5, 8, 1, 5, 17), 0.9f);    // map x = 1: 3 map voxels away
  ds.WriteResultOccluder(p, r);
  const EvalSummary s = EvaluateResult(ds.dataset(), ds.result());
  ASSERT_TRUE(s.occluder);
  EXPECT_DOUBLE_EQ(s.occluder->map_voxel_size_m, 0.04);
  EXPECT_NEAR(*s.occluder->raw.precision, 3.0 / 4.0, 1e-12);
  EXPECT_NEAR(*s.occluder->raw.recall_all, 1.0, 1e-12);
  EXPECT_FALSE(s.occluder->reliable.precision);  // no reliable voxel
}

TEST(EvaluateResult, MissingFilesAreInputErrorsNamingTheFile) {
  EvalDataset ds(2);
  ds.WriteTruth(0, BoxGrid(Box(0, 0, 5, 3, 3, 8), 1.0f));
  ds.WriteTruth(1, BoxGrid(Box(0, 0, 5, 3, 3, 8), 1.0f));
  ds.WriteResult(0, BoxGrid(Box(0, 0, 5, 3, 3, 8), 1.0f));
  auto expect_names = [&](const std::string& fragment, const EvalOptions& options) {
    try {
      EvaluateResult(ds.dataset(), ds.result(), options);
      FAIL() << "expected InputError naming " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_names("frames/000001/dynamic.vdb", NoOccluder());
  ds.WriteResult(1, BoxGrid(Box(0, 0, 5, 3, 3, 8), 1.0f));
  EvalOptions with_occluder = NoOccluder();
  with_occluder.score_occluder = true;
  expect_names("gt/occluder.vdb", with_occluder);
  EvalOptions frames = NoOccluder();
  frames.frames = FrameRange{0, 2};
  expect_names("gt/occupancy/000002.vdb", frames);
}

TEST(EvaluateResult, SerialAndParallelAgree) {
  EvalDataset ds(4);
  for (int f = 0; f < 4; ++f) {
    ds.WriteTruth(f, BoxGrid(Box(f, 0, 5, f + 6, 6, 20), 1.0f));
    auto result = BoxGrid(Box(f + 1, 0, 5, f + 8, 6, 18), f < 2 ? 1.0f : 2.0f);
    SetBox(*result, Box(-20, -20, 5, -18, -18, 7), 3.0f);
    ds.WriteResult(f, result);
  }
  EvalOptions parallel = NoOccluder();
  parallel.threaded = true;
  const nlohmann::json a = ToJson(EvaluateResult(ds.dataset(), ds.result(), NoOccluder()));
  const nlohmann::json b = ToJson(EvaluateResult(ds.dataset(), ds.result(), parallel));
  for (const char* key : {"foreground_iou", "object_iou", "label_precision", "ghost_m3_per_frame", "id_switches"})
    EXPECT_EQ(a[key], b[key]) << key;
  EXPECT_EQ(a["id_switches"], 1);  // the object is relabelled 1 -> 2 at frame 2
}

TEST(EvalOptions, CheckRejectsInvalidValues) {
  EvalOptions o;
  std::string error;
  EXPECT_TRUE(o.Check(&error));
  o.ghost_distance_m = -1;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("ghost_distance_m"), std::string::npos);
  o = EvalOptions();
  o.occluder.reliability = 1.5;
  EXPECT_FALSE(o.Check(&error));
}

}  // namespace
}  // namespace obscura::eval
