// SPDX-License-Identifier: Apache-2.0
/// @file refine_calibration_test.cc
/// @brief Silhouette-consistency refinement on analytic spheres: the frontier residual (eq. C4)
///        vanishes at the true cameras and grows with a known perturbation; a correct calibration stays put; a
///        perturbed one comes back; a corrupted view does not pull the others away.
#include <gtest/gtest.h>

#include <numeric>
#include <opencv2/imgproc.hpp>

#include "analytic_spheres.h"
#include "obscura/calibration/refine_calibration.h"
#include "obscura/eval/calibration_score.h"
#include "obscura/synth/perturb_calibration.h"

namespace obscura::calibration {
namespace {

using testing::BuildSilhouettes;
using testing::MakeSphereScene;
using testing::RenderAll;

constexpr double kRadToDeg = 180.0 / M_PI;

double MeanGap(const std::vector<ViewConsistency>& views) {
  double sum = 0;
  int n = 0;
  for (const auto& v : views) {
    sum += v.mean_gap_px * v.samples;
    n += v.samples;
  }
  return n > 0 ? sum / n : 0.0;
}

/// The largest rotation (deg) and centre (mm) difference between two rigs, without alignment,
/// over the cameras not in `skip`.
std::pair<double, double> MaxDifference(const std::vector<Camera>& a, const std::vector<Camera>& b, int skip = -1) {
  double rot = 0, center = 0;
  for (size_t c = 0; c < a.size(); ++c) {
    if (static_cast<int>(c) == skip) continue;
    rot = std::max(rot, Eigen::AngleAxisd(a[c].cam_from_world_R * b[c].cam_from_world_R.transpose()).angle() * kRadToDeg);
    center = std::max(center, (a[c].CenterInWorld() - b[c].CenterInWorld()).norm() * 1e3);
  }
  return {rot, center};
}

/// The largest per-view median |frontier residual|.
double FrontierMedian(const std::vector<ViewConsistency>& views) {
  double worst = 0;
  for (const auto& v : views) worst = std::max(worst, v.frontier_median_abs_px);
  return worst;
}

TEST(SilhouetteConsistency, FrontierResidualVanishesAtTrueCamerasAndGrowsWithPerturbation) {
  const auto scene = MakeSphereScene(6, 4);
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  RefineOptions options;
  BuildSilhouettes(RenderAll(scene), options.samples, &frames, &samples);
  ASSERT_GT(samples.size(), 2000u);
  const auto truth = MeasureConsistency(scene.cameras, frames, samples, scene.volume, options);
  const double rms_truth = FrontierMedian(truth);
  EXPECT_LT(rms_truth, 0.3);  // discretisation of the masks only
  EXPECT_LT(MeanGap(truth), 0.15);
  for (const auto& v : truth) EXPECT_GT(v.frontier_terms, 20);
  double previous = rms_truth;
  for (double deg : {0.25, 0.5, 1.0}) {
    std::vector<Camera> cams = scene.cameras;
    const Eigen::Vector3d center = cams[2].CenterInWorld();
    cams[2].cam_from_world_R = Eigen::AngleAxisd(deg / kRadToDeg, Eigen::Vector3d(0.3, 1, 0.2).normalized()) *
                               cams[2].cam_from_world_R;
    cams[2].cam_from_world_t = -cams[2].cam_from_world_R * center;
    const double rms = FrontierMedian(MeasureConsistency(cams, frames, samples, scene.volume, options));
    EXPECT_GT(rms, previous * 1.3) << deg << " deg";
    previous = rms;
  }
  EXPECT_GT(previous, 5 * rms_truth);
}

TEST(RefineCalibration, CorrectCalibrationStaysWithinTwoHundredthsOfADegreeAndTwoMillimetres) {
  // 640 x 480: 0.02 degree is 0.19 px there (f = 532 px).
  const auto scene = MakeSphereScene(6, 12, 640);
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  RefineOptions options;
  BuildSilhouettes(RenderAll(scene), options.samples, &frames, &samples);
  const RefineResult result = RefineCalibration(scene.cameras, frames, samples, scene.volume, options);
  const auto [rot, center] = MaxDifference(result.cameras, scene.cameras);
  const auto score = eval::ScoreCalibration(result.cameras, scene.cameras);
  std::printf("unaligned: %.4f deg, %.2f mm; aligned: %.4f deg, %.2f mm\n", rot, center, score.max_rotation_deg,
              score.max_center_mm);
  EXPECT_LT(score.max_rotation_deg, 0.02);
  EXPECT_LT(score.max_center_mm, 2.0);
}

TEST(RefineCalibration, PerturbedCalibrationComesBackWithinTheAcceptanceLines) {
  const auto scene = MakeSphereScene(6, 6);
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  RefineOptions options;
  BuildSilhouettes(RenderAll(scene), options.samples, &frames, &samples);
  const auto perturbed = synth::PerturbCameras(scene.cameras, {1.0, 0.03, 7});
  const RefineResult result = RefineCalibration(perturbed, frames, samples, scene.volume, options);
  const auto before = eval::ScoreCalibration(perturbed, scene.cameras);
  const auto after = eval::ScoreCalibration(result.cameras, scene.cameras);
  EXPECT_GT(before.max_rotation_deg, 0.5);
  EXPECT_LT(after.max_rotation_deg, 0.1);
  EXPECT_LT(after.max_center_mm, 10.0);
  EXPECT_LT(FrontierMedian(result.after), FrontierMedian(result.before));
}

/// A view whose silhouettes are corrupted: `missing` drops sphere 1 from view `view`'s masks on all
/// but two frames (occlusion, a missed detection); otherwise a foreign disc is added to them.
void CorruptView(std::vector<std::vector<cv::Mat>>* masks, const testing::SphereScene& scene, int view, bool missing) {
  for (size_t f = 0; f + 2 < masks->size(); ++f) {
    cv::Mat& m = (*masks)[f][view];
    if (missing) {
      std::vector<testing::Sphere> kept = {scene.frames[f][0], scene.frames[f][2]};
      m = testing::RenderSpheres(scene.cameras[view], kept);
    } else {
      cv::circle(m, cv::Point(60 + 10 * static_cast<int>(f), 170), 18, cv::Scalar(255), cv::FILLED);
    }
  }
}

class CorruptedView : public ::testing::TestWithParam<bool> {};

TEST_P(CorruptedView, DoesNotPullTheOtherCamerasBeyondTheAcceptanceLines) {
  const auto scene = MakeSphereScene(6, 12);
  auto masks = RenderAll(scene);
  const int corrupted = 3;
  CorruptView(&masks, scene, corrupted, GetParam());
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  RefineOptions options;
  BuildSilhouettes(masks, options.samples, &frames, &samples);
  const auto perturbed = synth::PerturbCameras(scene.cameras, {1.0, 0.03, 3});
  const RefineResult result = RefineCalibration(perturbed, frames, samples, scene.volume, options);
  // The other cameras, similarity-aligned among themselves (the scale gauge is the input's).
  std::vector<Camera> others, others_truth;
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    if (static_cast<int>(c) == corrupted) continue;
    others.push_back(result.cameras[c]);
    others_truth.push_back(scene.cameras[c]);
  }
  const auto score = eval::ScoreCalibration(others, others_truth);
  EXPECT_LT(score.max_rotation_deg, 0.1);
  EXPECT_LT(score.max_center_mm, 10.0);
}

INSTANTIATE_TEST_SUITE_P(MissingSphereOrForeignBlob, CorruptedView, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "MissingSphere" : "ForeignBlob"; });

}  // namespace
}  // namespace obscura::calibration
