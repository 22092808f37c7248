// SPDX-License-Identifier: Apache-2.0
/// @file pixel_footprint_test.cc
/// @brief The volume's footprint holds the nearest pixel of every voxel centre (brute force over
///        the lattice, several cameras; a corners-only footprint fails the same check), falls back
///        to the whole image where it cannot be exact, and likelihood maps restricted to it equal
///        the whole-image maps inside and say "background" outside.
#include "obscura/appearance/pixel_footprint.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/test_dataset.h"
#include "obscura/appearance/foreground_evidence.h"

namespace obscura {
namespace {

using obscura::testing::LookAtCamera;

VolumeSpec SmallVolume(double voxel_size_m) {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-0.55, -0.42, 0.0);
  v.max_m = Eigen::Vector3d(0.61, 0.47, 0.93);
  v.voxel_size_m = voxel_size_m;
  return v;
}

// Voxel centres whose nearest pixel (as the hull's: inside iff the centre is in
// [-0.5, w - 0.5) x [-0.5, h - 0.5), pixel (int)(u + 0.5)) lies outside `footprint`; also the
// number of voxels that project into the image.
long MissedVoxels(const Camera& cam, const VolumeSpec& volume, const PixelFootprint& footprint, long* in_image) {
  long missed = 0;
  *in_image = 0;
  const Eigen::Vector3i lo = volume.IndexMin(), hi = volume.IndexMax();
  for (int i = lo.x(); i <= hi.x(); ++i)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int k = lo.z(); k <= hi.z(); ++k) {
        Eigen::Vector2d px;
        if (!cam.Project(volume.VoxelCenter({i, j, k}), &px)) continue;
        if (!(px.x() >= -0.5 && px.y() >= -0.5 && px.x() < cam.image_width - 0.5 && px.y() < cam.image_height - 0.5))
          continue;
        ++*in_image;
        missed += !footprint.Contains(static_cast<int>(px.x() + 0.5), static_cast<int>(px.y() + 0.5));
      }
  return missed;
}

std::vector<Camera> TestCameras() {
  return {LookAtCamera("far", {3.0, -2.0, 1.6}, {0, 0, 0.4}, 160, 120, 150),
          LookAtCamera("near", {0.9, 0.6, 0.8}, {-0.2, -0.1, 0.3}, 160, 120, 110),  // the box leaves the image
          LookAtCamera("above", {0.2, 0.1, 3.0}, {0.0, 0.0, 0.0}, 160, 120, 130),
          LookAtCamera("side", {-2.5, 0.3, 0.5}, {0.3, 0.0, 0.5}, 160, 120, 200)};
}

TEST(VolumeFootprint, HoldsTheNearestPixelOfEveryVoxelCentre) {
  for (const Camera& cam : TestCameras())
    for (double voxel_m : {0.03, 0.04, 0.011}) {  // the hull's lattice and coarser / finer ones
      const VolumeSpec volume = SmallVolume(voxel_m);
      const PixelFootprint footprint = VolumeFootprint(cam, volume, 0.0);
      ASSERT_FALSE(footprint.Whole()) << cam.name;
      long in_image = 0;
      EXPECT_EQ(MissedVoxels(cam, volume, footprint, &in_image), 0) << cam.name << " " << voxel_m;
      EXPECT_GT(in_image, 1000) << cam.name;
    }
}

TEST(VolumeFootprint, IsTightAndSkipsMostOfAFarView) {
  // Against the per-row spans of the nearest pixels of a fine lattice: holds the row's span, and
  // lies within pad + 2 px of the spans of the rows within pad + 1 of it (the padded band).
  const Camera cam = TestCameras()[0];
  const VolumeSpec fine = SmallVolume(0.004);
  const double pad = 2.0;
  const PixelFootprint footprint = VolumeFootprint(cam, fine, pad);
  std::vector<int> lo(cam.image_height, cam.image_width), hi(cam.image_height, -1);
  const Eigen::Vector3i a = fine.IndexMin(), b = fine.IndexMax();
  for (int i = a.x(); i <= b.x(); ++i)
    for (int j = a.y(); j <= b.y(); ++j)
      for (int k = a.z(); k <= b.z(); ++k) {
        const Eigen::Vector2d px = *cam.Project(fine.VoxelCenter({i, j, k}));
        const int x = static_cast<int>(px.x() + 0.5), y = static_cast<int>(px.y() + 0.5);
        if (px.x() < -0.5 || px.y() < -0.5 || x >= cam.image_width || y >= cam.image_height) continue;
        lo[y] = std::min(lo[y], x);
        hi[y] = std::max(hi[y], x);
      }
  int first = cam.image_height, last = -1;
  for (int y = 0; y < cam.image_height; ++y)
    if (hi[y] >= 0) first = std::min(first, y), last = std::max(last, y);
  ASSERT_LE(first, last);
  for (int y = 0; y < cam.image_height; ++y) {
    int begin = 0, end = 0;
    footprint.Span(y, cam.image_width, &begin, &end);
    if (hi[y] < 0) {  // no voxel on this row: only the pad rows may hold pixels
      if (y < first - pad - 1 || y > last + pad + 1) EXPECT_GE(begin, end) << "row " << y;
      continue;
    }
    EXPECT_LE(begin, lo[y]) << "row " << y;
    EXPECT_GT(end, hi[y]) << "row " << y;
    int band_lo = lo[y], band_hi = hi[y];
    for (int d = -static_cast<int>(pad) - 1; d <= static_cast<int>(pad) + 1; ++d)
      if (y + d >= 0 && y + d < cam.image_height && hi[y + d] >= 0) {
        band_lo = std::min(band_lo, lo[y + d]);
        band_hi = std::max(band_hi, hi[y + d]);
      }
    EXPECT_GE(begin, band_lo - pad - 2) << "row " << y;
    EXPECT_LE(end, band_hi + pad + 3) << "row " << y;
  }
  const double share = static_cast<double>(footprint.PixelCount({cam.image_width, cam.image_height})) /
                       (cam.image_width * cam.image_height);
  EXPECT_LT(share, 0.5);
  EXPECT_GT(share, 0.05);
}

TEST(VolumeFootprint, CornersOnlySpansMissVoxels) {
  // A deliberately broken footprint (each row spans only the corners projecting into that row's
  // band) fails the brute-force check: the check can fail.
  const Camera cam = TestCameras()[0];
  const VolumeSpec volume = SmallVolume(0.03);
  PixelFootprint broken;
  broken.x_begin.assign(cam.image_height, cam.image_width);
  broken.x_end.assign(cam.image_height, 0);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? volume.max_m.x() : volume.min_m.x(), (c & 2) ? volume.max_m.y() : volume.min_m.y(),
                                 (c & 4) ? volume.max_m.z() : volume.min_m.z());
    const Eigen::Vector2d px = *cam.Project(corner);
    const int y = std::clamp(static_cast<int>(px.y() + 0.5), 0, cam.image_height - 1);
    broken.x_begin[y] = std::min(broken.x_begin[y], static_cast<int>(px.x() + 0.5));
    broken.x_end[y] = std::max(broken.x_end[y], static_cast<int>(px.x() + 0.5) + 1);
  }
  long in_image = 0;
  EXPECT_GT(MissedVoxels(cam, volume, broken, &in_image), in_image / 2);
}

TEST(VolumeFootprint, WholeImageWithDistortionOrABoxReachingTheCameraPlane) {
  Camera distorted = TestCameras()[0];
  distorted.dist << -0.2, 0.05, 0, 0, 0;
  EXPECT_TRUE(VolumeFootprint(distorted, SmallVolume(0.03)).Whole());
  const Camera inside = LookAtCamera("inside", {0.0, 0.0, 0.5}, {1.0, 0.0, 0.5}, 160, 120, 100);
  EXPECT_TRUE(VolumeFootprint(inside, SmallVolume(0.03)).Whole());
}

// A textured background model and a frame with a square of another colour.
struct Scene2d {
  BackgroundModel model;
  cv::Mat frame;
};

Scene2d MakeScene2d() {
  constexpr int w = 96, h = 64;
  cv::Mat tex(h, w, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(tex, cv::RNG::UNIFORM, 40, 201);
  cv::GaussianBlur(tex, tex, cv::Size(5, 5), 1.0);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 12; ++i) {
    cv::Mat noise(h, w, CV_8UC3), f;
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    cv::add(tex, noise, f);
    frames.push_back(f);
  }
  Scene2d s;
  s.model = LearnBackgroundModel([&](int f) { return frames.at(f); }, {"cam0", "", 0, 11, 1}, {});
  s.frame = frames[0].clone();
  s.frame(cv::Rect(20, 10, 50, 30)).setTo(cv::Scalar(230, 30, 120));
  cv::Mat shade = s.frame(cv::Rect(5, 40, 30, 20));
  shade.convertTo(shade, -1, 0.6);  // a shadow-like patch
  return s;
}

PixelFootprint RandomSpans(int w, int h, int seed) {
  cv::RNG rng(seed);
  PixelFootprint f;
  for (int y = 0; y < h; ++y) {
    const int a = rng.uniform(-5, w), b = rng.uniform(-5, w + 5);
    f.x_begin.push_back(std::min(a, b));
    f.x_end.push_back(y % 7 == 3 ? f.x_begin.back() : std::max(a, b));  // some rows empty
  }
  return f;
}

TEST(FootprintLikelihoods, EqualWholeImageInsideAndBackgroundOutside) {
  const Scene2d s = MakeScene2d();
  cv::Mat samples(1500, 1, CV_8UC3);
  cv::RNG(8).fill(samples, cv::RNG::NORMAL, cv::Scalar(230, 30, 120), cv::Scalar::all(4));
  ColorGmmOptions gmm_options;
  gmm_options.components = 2;
  const ColorGmm gmm = ColorGmm::Train(samples, {"cam0", 1}, gmm_options);
  BackgroundModel clipped = s.model;
  const PixelFootprint footprint = RandomSpans(s.frame.cols, s.frame.rows, 11);
  clipped.SetFootprint(footprint);
  ForegroundEvidenceOptions options;  // compensation, window and shadows on
  for (const ViewFusion fusion : {ViewFusion::kIndependent, ViewFusion::kConsistent, ViewFusion::kRobust})
    for (const bool with_gmm : {false, true}) {
      options.sensor.fusion = fusion;
      const std::vector<const ColorGmm*> objects = with_gmm ? std::vector<const ColorGmm*>{&gmm} : std::vector<const ColorGmm*>{};
      const PixelLikelihoods whole_l = ComputePixelLikelihoods(s.frame, s.model, objects, options.Likelihood());
      const PixelLikelihoods clip_l = ComputePixelLikelihoods(s.frame, clipped, objects, options.Likelihood());
      const cv::Mat whole = ComputeForegroundEvidence(s.frame, s.model, options, objects).evidence;
      const cv::Mat clip = ComputeForegroundEvidence(s.frame, clipped, options, objects).evidence;
      cv::Mat saturated_lb(1, 1, CV_32FC1, cv::Scalar(0.0f)), no_object(1, 1, CV_32FC1, cv::Scalar(-INFINITY));
      const float background_value = EvidenceFromLogLikelihoods(saturated_lb, no_object, options.sensor).at<float>(0);
      EXPECT_LT(background_value, 0.0f);
      long inside = 0, outside = 0;
      for (int y = 0; y < s.frame.rows; ++y)
        for (int x = 0; x < s.frame.cols; ++x) {
          if (footprint.Contains(x, y)) {
            ++inside;
            ASSERT_EQ(clip.at<float>(y, x), whole.at<float>(y, x)) << x << "," << y;
            ASSERT_EQ(clip_l.log_background.at<float>(y, x), whole_l.log_background.at<float>(y, x));
            for (size_t k = 0; k < objects.size(); ++k)
              ASSERT_EQ(clip_l.log_objects[k].at<float>(y, x), whole_l.log_objects[k].at<float>(y, x));
          } else {
            ++outside;
            ASSERT_EQ(clip.at<float>(y, x), background_value) << x << "," << y;
            ASSERT_TRUE(std::isfinite(clip_l.log_background.at<float>(y, x)));
            ASSERT_EQ(clip_l.LogUniformMap().at<float>(y, x), -INFINITY);
            for (size_t k = 0; k < objects.size(); ++k) ASSERT_EQ(clip_l.log_objects[k].at<float>(y, x), -INFINITY);
          }
        }
      EXPECT_GT(inside, 500);
      EXPECT_GT(outside, 500);
    }
  // The square is foreground in the whole-image evidence (the scene exercises both labels).
  options.sensor.fusion = ViewFusion::kIndependent;
  EXPECT_GT(ComputeForegroundEvidence(s.frame, s.model, options).evidence.at<float>(20, 40), 0.0f);
}

TEST(FootprintLikelihoods, FootprintOfAnotherRowCountIsRejected) {
  Scene2d s = MakeScene2d();
  PixelFootprint f = RandomSpans(s.frame.cols, s.frame.rows + 1, 2);
  EXPECT_THROW(s.model.SetFootprint(f), std::invalid_argument);
}

}  // namespace
}  // namespace obscura
