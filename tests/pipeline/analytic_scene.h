// SPDX-License-Identifier: Apache-2.0
/// @file analytic_scene.h
/// @brief Test fixture: a small dataset of an analytic sphere seen by a ring of cameras, with its
///        exact binary silhouettes as masks, colour frames over a textured background, and
///        background frames; plus the brute-force references the pipeline is checked against.
///
/// Scene: sphere of radius 0.3 m centred at (0, 0, 0.5); `cameras` cameras on a ring of radius
/// 3 m at height ~1.5 m looking at ~(0, 0, 0.5); volume
/// [-0.4, 0.4]^2 x [0.1, 0.9] at 2 cm. A pixel is inside the silhouette iff its viewing ray passes
/// within the radius of the centre (exact ray-sphere test). Colour frames: a fixed random texture
/// (the background) with the sphere's pixels painted a flat colour far from every background
/// colour; background frames: the texture plus small per-frame noise.
#pragma once

#include <openvdb/openvdb.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/test_dataset.h"
#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::testing {

struct SphereScene {
  Eigen::Vector3d center_in_world{0, 0, 0.5};
  double radius_m = 0.3;
  std::vector<Camera> cameras;
  VolumeSpec volume;
  std::filesystem::path scene_file;
  std::vector<cv::Mat> masks;  // per camera, 8UC1 0/255 (the same for every frame)
};

struct SphereSceneOptions {
  int cameras = 6;
  int width = 160;
  int height = 120;
  int frames = 3;
  int background_frames = 3;
  /// Multiplies the colour frames (not the background): a global illumination change.
  double frame_gain = 1.0;
};

inline cv::Mat SphereMask(const Camera& cam, const Eigen::Vector3d& c, double r) {
  cv::Mat mask(cam.image_height, cam.image_width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < cam.image_height; ++y)
    for (int x = 0; x < cam.image_width; ++x) {
      const Ray ray = cam.PixelRay(Eigen::Vector2d(x, y));
      const Eigen::Vector3d oc = c - ray.origin_in_world;
      const double along = oc.dot(ray.direction_in_world);
      if (along > 0 && (oc - along * ray.direction_in_world).norm() <= r) mask.at<uint8_t>(y, x) = 255;
    }
  return mask;
}

/// Writes the dataset into `dir` and returns its description.
inline SphereScene WriteSphereScene(const std::filesystem::path& dir, const SphereSceneOptions& o = {}) {
  SphereScene s;
  // A ring of cameras (radius 3 m, about 1.5 m high, looking near (0, 0, 0.5)), slightly irregular
  // so that lattice points do not project exactly onto pixel boundaries by symmetry.
  for (int i = 0; i < o.cameras; ++i) {
    const double a = 2 * M_PI * i / o.cameras + 0.1;
    s.cameras.push_back(LookAtCamera("cam" + std::to_string(i), {3 * std::cos(a), 3 * std::sin(a), 1.5 + 0.03 * i},
                                     {0.013, -0.007, 0.5}, o.width, o.height, 1.013 * o.width));
  }
  s.volume.min_m = Eigen::Vector3d(-0.4, -0.4, 0.1);
  s.volume.max_m = Eigen::Vector3d(0.4, 0.4, 0.9);
  s.volume.voxel_size_m = 0.02;
  WriteCamerasOpenCv(dir / "calib/cameras.yaml", s.cameras);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> texture(40, 200);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (const Camera& cam : s.cameras) {
    s.masks.push_back(SphereMask(cam, s.center_in_world, s.radius_m));
    cv::Mat background(cam.image_height, cam.image_width, CV_8UC3);
    // A blocky texture: 4x4 patches of random grey-ish colours.
    for (int y = 0; y < cam.image_height; y += 4)
      for (int x = 0; x < cam.image_width; x += 4) {
        const cv::Vec3b colour(texture(rng), texture(rng), texture(rng));
        for (int dy = 0; dy < 4 && y + dy < cam.image_height; ++dy)
          for (int dx = 0; dx < 4 && x + dx < cam.image_width; ++dx) background.at<cv::Vec3b>(y + dy, x + dx) = colour;
      }
    auto noisy = [&](const cv::Mat& img, double gain) {
      cv::Mat out = img.clone();
      for (int y = 0; y < out.rows; ++y)
        for (int x = 0; x < out.cols; ++x)
          for (int k = 0; k < 3; ++k)
            out.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(gain * img.at<cv::Vec3b>(y, x)[k] + noise(rng));
      return out;
    };
    std::filesystem::create_directories(dir / "background" / cam.name);
    for (int f = 0; f < o.background_frames; ++f) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      cv::imwrite((dir / "background" / cam.name / name).string(), noisy(background, 1.0));
    }
    cv::Mat frame = background.clone();
    frame.setTo(cv::Scalar(20, 230, 20), s.masks.back());  // a saturated green object
    std::filesystem::create_directories(dir / "frames" / cam.name);
    std::filesystem::create_directories(dir / "masks" / cam.name);
    for (int f = 0; f < o.frames; ++f) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      cv::imwrite((dir / "frames" / cam.name / name).string(), noisy(frame, o.frame_gain));
      cv::imwrite((dir / "masks" / cam.name / name).string(), s.masks.back());
    }
  }
  WriteText(dir / "scene.yaml",
            "name: sphere\n"
            "calibration: calib/cameras.yaml\n"
            "frames: \"frames/{camera}/{frame:06d}.png\"\n"
            "background: \"background/{camera}/{frame:06d}.png\"\n"
            "masks: \"masks/{camera}/{frame:06d}.png\"\n"
            "frame_range: [0, " + std::to_string(o.frames - 1) + "]\n"
            "background_range: [0, " + std::to_string(o.background_frames - 1) + "]\n"
            "fps: 10\n"
            "volume:\n  min: [-0.4, -0.4, 0.1]\n  max: [0.4, 0.4, 0.9]\n"
            "voxel_size: 0.02\n");
  s.scene_file = dir / "scene.yaml";
  return s;
}

/// Brute-force eq. (24) at one voxel: logit p = logit prior + Σ_i evidence_i(nearest pixel of the
/// projected centre); views the centre does not project into contribute nothing. `*ambiguous` is set
/// when a projection lies within 1e-4 pixel of a rounding boundary (x.5), where another correct
/// implementation (float arithmetic, another operation order) may pick the neighbouring pixel.
inline double BruteForceLogOdds(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                                const Eigen::Vector3d& x, double prior, bool* ambiguous = nullptr) {
  double logit = std::log(prior / (1 - prior));
  if (ambiguous) *ambiguous = false;
  for (size_t i = 0; i < cameras.size(); ++i) {
    Eigen::Vector2d px;
    if (!cameras[i].Project(x, &px)) continue;
    auto near_half = [](double c) { return std::abs(c - std::floor(c) - 0.5) < 1e-4; };
    if (ambiguous && (near_half(px.x()) || near_half(px.y()))) *ambiguous = true;
    const long u = std::lround(px.x()), v = std::lround(px.y());
    if (u < 0 || v < 0 || u >= cameras[i].image_width || v >= cameras[i].image_height) continue;
    logit += evidence[i].at<float>(static_cast<int>(v), static_cast<int>(u));
  }
  return logit;
}

/// Strict visual hull: the voxel centre projects inside every view's mask (>= 128).
inline bool InsideAllMasks(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& masks,
                           const Eigen::Vector3d& x) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    Eigen::Vector2d px;
    if (!cameras[i].Project(x, &px)) return false;
    const long u = std::lround(px.x()), v = std::lround(px.y());
    if (u < 0 || v < 0 || u >= cameras[i].image_width || v >= cameras[i].image_height) return false;
    if (masks[i].at<uint8_t>(static_cast<int>(v), static_cast<int>(u)) < 128) return false;
  }
  return true;
}

/// Reads one FloatGrid from a .vdb file.
inline openvdb::FloatGrid::Ptr ReadFloatGrid(const std::filesystem::path& file, const std::string& name) {
  openvdb::initialize();
  openvdb::io::File f(file.string());
  f.open();
  openvdb::GridBase::Ptr base = f.readGrid(name);
  f.close();
  return openvdb::gridPtrCast<openvdb::FloatGrid>(base);
}

}  // namespace obscura::testing
