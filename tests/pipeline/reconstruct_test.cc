// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct_test.cc
/// @brief RunReconstruction on an analytic sphere scene (pipeline/analytic_scene.h): the output is
///        eq. (24) evaluated by brute force, sparse equals dense, run.json carries the contract
///        keys, outputs are complete, bad frame ranges are errors.
#include "obscura/pipeline/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgcodecs.hpp>

#include "obscura/appearance/pixel_footprint.h"
#include "obscura/core/error.h"
#include "obscura/pipeline/frame_selection.h"
#include "obscura/volume/dynamic_vdb.h"
#include "pipeline/analytic_scene.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::ReadFloatGrid;
using testing::SphereScene;
using testing::TempDir;

ReconstructOptions QuietOptions(const fs::path& out) {
  ReconstructOptions o;
  o.out_dir = out;
  o.report_frames = 1;
  o.report_thumbnail_width = 80;
  return o;
}

/// Posterior of every lattice voxel of `volume`, read from `grid` (p_object_1).
std::vector<float> Sample(const openvdb::FloatGrid& grid, const VolumeSpec& volume) {
  std::vector<float> out;
  auto acc = grid.getConstAccessor();
  const Eigen::Vector3i lo = volume.IndexMin(), hi = volume.IndexMax();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) out.push_back(acc.getValue(openvdb::Coord(i, j, k)));
  return out;
}

/// Frame 0's p_object_1 of the run written by `options`, sampled on `scene`'s lattice (Sample).
std::vector<float> SampleFrame0(const Scene& scene, const ReconstructOptions& options) {
  return Sample(*ReadFloatGrid(options.out_dir / "frames/000000/dynamic.vdb", "p_object_1"), scene.volume);
}

/// Runs `options` on `scene` and samples frame 0's p_object_1.
std::vector<float> RunAndSampleFrame0(const Scene& scene, const ReconstructOptions& options) {
  RunReconstruction(scene, options);
  return SampleFrame0(scene, options);
}

/// QuietOptions for frame 0 only, without a report.
ReconstructOptions FrameZeroOptions(const fs::path& out) {
  ReconstructOptions o = QuietOptions(out);
  o.frames = FrameRange{0, 0};
  o.report = false;
  return o;
}

/// Two sampled posteriors compared voxel by voxel: the p >= 0.5 sets and the largest |dp|.
struct SampledComparison {
  size_t intersection = 0, union_voxels = 0, occupied_b = 0;
  double max_dp = 0;
};

SampledComparison Compare(const std::vector<float>& a, const std::vector<float>& b) {
  SampledComparison c;
  for (size_t i = 0; i < a.size(); ++i) {
    c.intersection += a[i] >= 0.5f && b[i] >= 0.5f;
    c.union_voxels += a[i] >= 0.5f || b[i] >= 0.5f;
    c.occupied_b += b[i] >= 0.5f;
    c.max_dp = std::max(c.max_dp, static_cast<double>(std::abs(a[i] - b[i])));
  }
  return c;
}

class SphereSceneTest : public ::testing::Test {
 protected:
  void SetUp() override { sphere_ = testing::WriteSphereScene(data_.path()); }
  TempDir data_, out_;
  SphereScene sphere_;
};

TEST_F(SphereSceneTest, MasksGivenPosteriorIsBruteForceEq24) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.frames = FrameRange{1, 1};
  const ReconstructSummary s = RunReconstruction(scene, o);
  ASSERT_EQ(s.evidence_source, "masks");
  ASSERT_EQ(s.per_frame.size(), 1u);
  const auto grid = ReadFloatGrid(out_.path() / "frames/000001/dynamic.vdb", "p_object_1");
  ASSERT_TRUE(grid);
  std::vector<cv::Mat> evidence;
  for (const cv::Mat& m : sphere_.masks) evidence.push_back(EvidenceFromMask(m, o.evidence.sensor));
  const std::vector<float> p = Sample(*grid, scene.volume);
  const Eigen::Vector3i lo = scene.volume.IndexMin(), hi = scene.volume.IndexMax();
  size_t n = 0, set_mismatch = 0, occupied = 0, skipped = 0;
  double max_dp = 0;
  std::string worst;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i, ++n) {
        bool ambiguous = false;
        const double logit = testing::BruteForceLogOdds(scene.cameras, evidence,
                                                         scene.volume.VoxelCenter({i, j, k}), 0.5, &ambiguous);
        if (ambiguous) {
          ++skipped;
          continue;
        }
        const double expected = 1.0 / (1.0 + std::exp(-logit));
        if (std::abs(expected - p[n]) > max_dp) {
          max_dp = std::abs(expected - p[n]);
          worst = "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                  "): brute-force logit " + std::to_string(logit) + ", got p " + std::to_string(p[n]);
        }
        set_mismatch += (expected >= 0.5) != (p[n] >= 0.5f);
        occupied += expected >= 0.5;
      }
  EXPECT_GT(occupied, 1000u);
  EXPECT_LT(skipped, n / 20) << "too many voxels project onto pixel boundaries to be a fair check";
  EXPECT_EQ(set_mismatch, 0u) << "of " << occupied << " occupied voxels";
  EXPECT_LE(max_dp, 0.05) << worst;
}

// The strict visual hull (inside every mask) is always inside the p >= 0.5 set. The converse does
// not hold with the symmetric silhouette sensor of method part A (see docs/reconstruct.md): a voxel
// outside one silhouette but inside the others has logit p = (#in - #out) log(P_d / (1 - P_d)) > 0.
TEST_F(SphereSceneTest, MasksGivenStrictVisualHullIsInsidePosteriorSet) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.frames = FrameRange{0, 0};
  o.report = false;
  RunReconstruction(scene, o);
  const auto grid = ReadFloatGrid(out_.path() / "frames/000000/dynamic.vdb", "p_object_1");
  const std::vector<float> p = Sample(*grid, scene.volume);
  const Eigen::Vector3i lo = scene.volume.IndexMin(), hi = scene.volume.IndexMax();
  size_t n = 0, hull = 0, hull_missing = 0, result = 0, both = 0;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i, ++n) {
        const bool in_hull = testing::InsideAllMasks(scene.cameras, sphere_.masks, scene.volume.VoxelCenter({i, j, k}));
        const bool in_result = p[n] >= 0.5f;
        hull += in_hull;
        result += in_result;
        both += in_hull && in_result;
        hull_missing += in_hull && !in_result;
      }
  EXPECT_GT(hull, 1000u);
  EXPECT_EQ(hull_missing, 0u);
  const double iou = static_cast<double>(both) / (hull + result - both);
  std::cout << "[ measure  ] strict visual hull " << hull << " voxels, p >= 0.5 set " << result
            << " voxels, IoU " << iou << "\n";
}

// Acceptance criterion of issue 4 ("with true masks given, the result is the visual hull of those
// masks"), with the consistent fusion rule (silhouette_sensor.h ViewFusion::kConsistent: every view
// that sees a voxel must explain it). With the default independent rule it is a majority vote.
TEST_F(SphereSceneTest, MasksGivenConsistentFusionPosteriorSetIsStrictVisualHull) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.frames = FrameRange{0, 0};
  o.report = false;
  o.evidence.sensor.fusion = ViewFusion::kConsistent;
  RunReconstruction(scene, o);
  const auto grid = ReadFloatGrid(out_.path() / "frames/000000/dynamic.vdb", "p_object_1");
  const std::vector<float> p = Sample(*grid, scene.volume);
  const Eigen::Vector3i lo = scene.volume.IndexMin(), hi = scene.volume.IndexMax();
  size_t n = 0, mismatch = 0;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i, ++n)
        mismatch += testing::InsideAllMasks(scene.cameras, sphere_.masks, scene.volume.VoxelCenter({i, j, k})) !=
                    (p[n] >= 0.5f);
  EXPECT_EQ(mismatch, 0u);
}

TEST_F(SphereSceneTest, SparseEqualsDense) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions sparse = FrameZeroOptions(out_.path() / "sparse");
  ReconstructOptions dense = sparse;
  dense.out_dir = out_.path() / "dense";
  dense.hull.dense = true;
  const auto ps = RunAndSampleFrame0(scene, sparse);
  const auto pd = RunAndSampleFrame0(scene, dense);
  ASSERT_EQ(ps.size(), pd.size());
  const SampledComparison c = Compare(ps, pd);
  ASSERT_GT(c.union_voxels, 0u);
  EXPECT_GE(static_cast<double>(c.intersection) / c.union_voxels, 0.99);
  EXPECT_LE(c.max_dp, 0.05);
}

TEST_F(SphereSceneTest, RunJsonHasContractKeysAndOutputsAreComplete) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.meshes = true;
  const ReconstructSummary s = RunReconstruction(scene, o, "obscura reconstruct test");
  ASSERT_EQ(s.per_frame.size(), 3u);
  std::ifstream in(out_.path() / "run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("version"), "0.3.0");
  EXPECT_EQ(j.at("command"), "reconstruct");
  EXPECT_TRUE(j.at("parameters").is_object());
  EXPECT_EQ(j.at("parameters").at("hull").at("dense"), false);
  EXPECT_EQ(j.at("parameters").at("frames"), nlohmann::json({0, 2}));
  EXPECT_EQ(j.at("inputs").at("scene"), sphere_.scene_file.string());
  EXPECT_EQ(j.at("inputs").at("cameras"), 6);
  EXPECT_EQ(j.at("inputs").at("frames"), nlohmann::json({0, 2}));
  for (const char* stage : {"read", "likelihoods", "hull", "write"})
    EXPECT_GE(j.at("timing").at("stages").at(stage).get<double>(), 0.0) << stage;
  EXPECT_GT(j.at("timing").at("total_s").get<double>(), 0.0);
  EXPECT_GT(j.at("timing").at("per_frame_median_s").get<double>(), 0.0);
  EXPECT_GT(j.at("peak_rss_mb").get<double>(), 1.0);
  EXPECT_GT(j.at("voxels").at("active_median").get<double>(), 0.0);
  EXPECT_TRUE(j.at("warnings").is_array());
  for (int f = 0; f < 3; ++f) {
    char dir[32];
    std::snprintf(dir, sizeof(dir), "frames/%06d", f);
    const DynamicFrameGrids grids = ReadDynamicVdb(out_.path() / dir / "dynamic.vdb");
    EXPECT_EQ(grids.frame, f);
    EXPECT_NEAR(grids.time_s, f / 10.0, 1e-6);
    ASSERT_EQ(grids.p_object.size(), 1u);
    ASSERT_TRUE(grids.label);
    EXPECT_EQ(grids.label->activeVoxelCount(), static_cast<openvdb::Index64>(s.per_frame[f].occupied_voxels));
    EXPECT_GT(fs::file_size(out_.path() / dir / "object_1.ply"), 100u);
  }
  const cv::Mat sheet = cv::imread((out_.path() / "report/contact_sheet.png").string());
  EXPECT_FALSE(sheet.empty());
  EXPECT_EQ(s.contact_sheet, out_.path() / "report/contact_sheet.png");
  EXPECT_TRUE(fs::exists(out_.path() / "report/index.html"));
  // The occluder map is on by default: its three files and run.json "occluder" (outputs.md).
  for (const char* f : {"occluder/occluder.ot", "occluder/occluder.bt", "occluder/occluder.vdb"})
    EXPECT_TRUE(fs::exists(out_.path() / f)) << f;
  EXPECT_EQ(j.at("occluder").at("updates"), 3);
  EXPECT_EQ(j.at("occluder").at("volume").size(), 3u);
  for (const auto& e : fs::recursive_directory_iterator(out_.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// The report's reprojection covers each mask: every mask pixel's ray meets the sphere, whose voxels
// are inside every silhouette. (Its IoU is lower: p >= 0.5 is a superset of the visual hull.)
TEST_F(SphereSceneTest, ReportReprojectionCoversEveryMask) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.report_frames = 2;
  const ReconstructSummary s = RunReconstruction(scene, o);
  ASSERT_EQ(s.reprojection.size(), 2u);
  EXPECT_EQ(s.reprojection[0].frame, 0);
  EXPECT_EQ(s.reprojection[1].frame, 2);
  for (const auto& rec : s.reprojection)
    for (size_t v = 0; v < rec.coverage_per_view.size(); ++v) {
      EXPECT_GE(rec.coverage_per_view[v], 0.97) << scene.cameras[v].name;
      EXPECT_GT(rec.iou_per_view[v], 0.0);
      std::cout << "[ measure  ] frame " << rec.frame << " " << scene.cameras[v].name << " IoU "
                << rec.iou_per_view[v] << " coverage " << rec.coverage_per_view[v] << "\n";
    }
}

TEST_F(SphereSceneTest, BackgroundSubtractionMatchesMasks) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions by_masks = FrameZeroOptions(out_.path() / "masks");
  ReconstructOptions by_background = by_masks;
  by_background.out_dir = out_.path() / "background";
  by_background.use_masks = false;
  RunReconstruction(scene, by_masks);
  const ReconstructSummary s = RunReconstruction(scene, by_background);
  EXPECT_EQ(s.evidence_source, "background");
  EXPECT_TRUE(fs::exists(out_.path() / "background/models"));
  const SampledComparison c = Compare(SampleFrame0(scene, by_masks), SampleFrame0(scene, by_background));
  EXPECT_GE(static_cast<double>(c.intersection) / c.union_voxels, 0.97);
}

// Likelihoods evaluated on each camera's footprint of the volume only (the default) give the
// grid of the whole-image evaluation: the hull reads no pixel outside the footprint.
TEST_F(SphereSceneTest, BackgroundSubtractionOnTheVolumeFootprintEqualsWholeImage) {
  const Scene scene = LoadScene(sphere_.scene_file);
  double min_share = 1.0;
  for (const Camera& cam : scene.cameras)
    min_share = std::min(min_share, static_cast<double>(VolumeFootprint(cam, scene.volume).PixelCount(
                                        {cam.image_width, cam.image_height})) /
                                        (cam.image_width * cam.image_height));
  ASSERT_LT(min_share, 0.9);  // some view has pixels to skip
  ReconstructOptions footprint = FrameZeroOptions(out_.path() / "footprint");
  footprint.use_masks = false;
  ASSERT_TRUE(footprint.appearance.skip_outside_volume);
  ReconstructOptions whole = footprint;
  whole.out_dir = out_.path() / "whole";
  whole.appearance.skip_outside_volume = false;
  const auto pf = RunAndSampleFrame0(scene, footprint);
  const auto pw = RunAndSampleFrame0(scene, whole);
  ASSERT_EQ(pf.size(), pw.size());
  const SampledComparison c = Compare(pf, pw);
  EXPECT_GT(c.occupied_b, 100u);
  EXPECT_LE(c.max_dp, 1e-6);
}

TEST_F(SphereSceneTest, AdaptiveFusionWritesItsViewMissEstimateToRunJson) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path() / "adaptive");
  o.frames = FrameRange{0, 0};
  o.report = false;
  o.use_masks = false;
  o.evidence.sensor.fusion = ViewFusion::kRobust;
  o.evidence.estimate_view_miss = true;  // `--fusion adaptive`
  RunReconstruction(scene, o);
  const auto read_json = [](const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json vm = read_json(o.out_dir / "run.json").at("view_miss");
  ASSERT_TRUE(vm.is_object()) << vm;
  ASSERT_EQ(vm.at("views").size(), scene.cameras.size());
  const double scale = vm.at("scale").get<double>();
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    const nlohmann::json& v = vm.at("views")[c];
    EXPECT_EQ(v.at("camera"), scene.cameras[c].name);
    const ViewMissEstimationOptions& vo = o.evidence.view_miss;  // ε_i = clamp(λ ε_i^EM)
    EXPECT_NEAR(v.at("p_view_miss").get<double>(),
                std::clamp(scale * v.at("p_view_miss_em").get<double>(), vo.min_p_view_miss, vo.max_p_view_miss), 1e-12);
  }
  ReconstructOptions masks = QuietOptions(out_.path() / "masks");
  masks.frames = FrameRange{0, 0};
  masks.report = false;
  RunReconstruction(scene, masks);
  EXPECT_TRUE(read_json(masks.out_dir / "run.json").at("view_miss").is_null()) << "no estimate with given masks";
}

TEST_F(SphereSceneTest, FramesOutsideTheSceneAreAnInputErrorAndWriteNothing) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path() / "out");
  o.frames = FrameRange{2, 5};
  EXPECT_THROW(RunReconstruction(scene, o), InputError);
  EXPECT_FALSE(fs::exists(out_.path() / "out/run.json"));
  EXPECT_FALSE(fs::exists(out_.path() / "out/frames"));
}

TEST_F(SphereSceneTest, InvalidOptionsAreAUsageError) {
  const Scene scene = LoadScene(sphere_.scene_file);
  ReconstructOptions o = QuietOptions(out_.path());
  o.max_frames_in_flight = 0;
  EXPECT_THROW(RunReconstruction(scene, o), UsageError);
  o = QuietOptions(out_.path());
  o.hull.p_object_prior = 0.3;  // differs from evidence.sensor.p_object_prior
  EXPECT_THROW(RunReconstruction(scene, o), UsageError);
}

TEST(ParseFrameRange, AcceptsRangesAndSingleFrames) {
  const FrameRange r = ParseFrameRange("3:7");
  EXPECT_EQ(r.first, 3);
  EXPECT_EQ(r.last, 7);
  const FrameRange one = ParseFrameRange("4");
  EXPECT_EQ(one.first, 4);
  EXPECT_EQ(one.last, 4);
}

TEST(ParseFrameRange, MalformedIsAUsageError) {
  for (const char* bad : {"", ":", "3:", ":3", "7:3", "-1:2", "a:b", "1:2:3", "1.5"})
    EXPECT_THROW(ParseFrameRange(bad), UsageError) << bad;
}

}  // namespace
}  // namespace obscura
