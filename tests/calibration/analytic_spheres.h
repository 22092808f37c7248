// SPDX-License-Identifier: Apache-2.0
/// @file analytic_spheres.h
/// @brief The calibration tests' analytic scene: spheres moving over a few frames, seen by a ring
///        of exact look-at cameras; masks are rendered by exact ray-sphere tests at pixel centres.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/calibration/contour_samples.h"
#include "obscura/calibration/silhouette_source.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/synth/camera_rig.h"

namespace obscura::testing {

struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

struct SphereScene {
  std::vector<Camera> cameras;
  std::vector<std::vector<Sphere>> frames;  // spheres per frame
  VolumeSpec volume;
};

/// `views` cameras on a ring of radius 4.5 m, 2.2 m high, width x (3/4 width) px; `frames` frames of three
/// spheres (radii 0.25..0.35 m) moving on curves inside a 4 x 4 x 2 m volume.
inline SphereScene MakeSphereScene(int views = 6, int frames = 6, int width = 320) {
  SphereScene scene;
  for (int c = 0; c < views; ++c) {
    const double a = 2.0 * M_PI * (c + 0.1) / views;
    scene.cameras.push_back(synth::MakeLookAtCamera("cam" + std::to_string(c), {4.5 * std::cos(a), 4.5 * std::sin(a), 2.2},
                                                    {0, 0, 0.7}, width, width * 3 / 4, 62.0));
  }
  for (int f = 0; f < frames; ++f) {
    const double t = 2.0 * M_PI * f / frames;
    scene.frames.push_back({{{1.0 * std::cos(t), 0.8 * std::sin(t), 0.5}, 0.35},
                            {{-1.2 * std::cos(1.3 * t + 1), 1.1 * std::sin(t + 2), 1.0 + 0.4 * std::sin(t)}, 0.25},
                            {{0.5 * std::sin(t), -1.2 + 0.4 * std::cos(t), 1.5}, 0.30}});
  }
  scene.volume.min_m = {-2, -2, 0};
  scene.volume.max_m = {2, 2, 2};
  return scene;
}

/// Mask of the spheres in `camera`: the fraction of a pixel's 3 x 3 sub-pixel rays that hit a
/// sphere, as a 0..255 probability (the dataset's mask format).
inline cv::Mat RenderSpheres(const Camera& camera, const std::vector<Sphere>& spheres) {
  cv::Mat mask(camera.image_height, camera.image_width, CV_8UC1, cv::Scalar(0));
  auto hits = [&](const Ray& ray) {
    for (const Sphere& s : spheres) {
      const Eigen::Vector3d oc = ray.origin_in_world - s.center;
      const double b = oc.dot(ray.direction_in_world), c = oc.squaredNorm() - s.radius * s.radius;
      if (b * b - c >= 0 && -b > 0) return true;
    }
    return false;
  };
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      int count = 0;
      for (int sv = -1; sv <= 1; ++sv)
        for (int su = -1; su <= 1; ++su) count += hits(camera.PixelRay({u + su / 3.0, v + sv / 3.0})) ? 1 : 0;
      mask.at<unsigned char>(v, u) = static_cast<unsigned char>(std::lround(255.0 * count / 9.0));
    }
  return mask;
}

/// The masks of every frame and view, from the true cameras.
inline std::vector<std::vector<cv::Mat>> RenderAll(const SphereScene& scene) {
  std::vector<std::vector<cv::Mat>> masks;
  for (const auto& spheres : scene.frames) {
    masks.emplace_back();
    for (const Camera& cam : scene.cameras) masks.back().push_back(RenderSpheres(cam, spheres));
  }
  return masks;
}

/// Fields and contour samples of the given masks.
inline void BuildSilhouettes(const std::vector<std::vector<cv::Mat>>& masks, const calibration::SampleOptions& options,
                             std::vector<calibration::FrameSilhouettes>* frames,
                             std::vector<calibration::ContourSample>* samples, double far_px = 48.0) {
  frames->clear();
  samples->clear();
  for (size_t f = 0; f < masks.size(); ++f) {
    frames->push_back(calibration::MakeFrameSilhouettes(static_cast<int>(f), masks[f], far_px));
    for (size_t c = 0; c < masks[f].size(); ++c) {
      cv::Mat mask, level;
      calibration::MaskAndLevel(masks[f][c], &mask, &level);
      const auto s = calibration::SampleContours(mask, frames->back().fields[c], static_cast<int>(f),
                                                 static_cast<int>(c), options);
      samples->insert(samples->end(), s.begin(), s.end());
    }
  }
}

}  // namespace obscura::testing
