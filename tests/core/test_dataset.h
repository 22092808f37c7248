// SPDX-License-Identifier: Apache-2.0
/// @file test_dataset.h
/// @brief Test helpers: temporary folders, analytic cameras and a tiny generated dataset.
///
/// The generated dataset follows shared/spec/dataset-format.md exactly (calib/cameras.yaml written
/// by WriteCamerasOpenCv, PNG frames and background written by cv::imwrite, a scene.yaml), so tests
/// can break one thing at a time and check that the error names the culprit.
#pragma once

#include <unistd.h>

#include <Eigen/Geometry>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/temp_dir.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/camera.h"

namespace obscura::testing {

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A camera at `center_in_world` looking at `target_in_world`, world +z up, image y down.
inline Camera LookAtCamera(const std::string& name, const Eigen::Vector3d& center_in_world,
                           const Eigen::Vector3d& target_in_world, int width, int height, double focal_px) {
  const Eigen::Vector3d forward = (target_in_world - center_in_world).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  cam.K << focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1;
  cam.cam_from_world_R.row(0) = right.transpose();
  cam.cam_from_world_R.row(1) = down.transpose();
  cam.cam_from_world_R.row(2) = forward.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * center_in_world;
  return cam;
}

/// A random camera: random rotation, centre 2..5 m from the origin, random K without skew and
/// (optionally) realistic distortion. Deterministic for a given generator state.
inline Camera RandomCamera(std::mt19937& rng, const std::string& name, bool with_distortion) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Camera cam;
  cam.name = name;
  cam.image_width = 640 + static_cast<int>(160 * (u(rng) + 1));
  cam.image_height = 480 + static_cast<int>(120 * (u(rng) + 1));
  const double f = 600 + 200 * u(rng);
  cam.K << f, 0, cam.image_width / 2.0 + 20 * u(rng), 0, f * (1 + 0.05 * u(rng)),
      cam.image_height / 2.0 + 20 * u(rng), 0, 0, 1;
  if (with_distortion) cam.dist << -0.2 + 0.1 * u(rng), 0.05 * u(rng), 0.002 * u(rng), 0.002 * u(rng), 0.01 * u(rng);
  const Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  cam.cam_from_world_R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d center = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * (3.5 + 1.5 * u(rng));
  cam.cam_from_world_t = -cam.cam_from_world_R * center;
  return cam;
}

/// A ring of `count` cameras at radius 3 m, 1.5 m high, looking at (0, 0, 0.5).
inline std::vector<Camera> RingCameras(int count, int width, int height) {
  std::vector<Camera> cams;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count;
    cams.push_back(LookAtCamera("cam" + std::to_string(i), {3 * std::cos(a), 3 * std::sin(a), 1.5}, {0, 0, 0.5}, width,
                                height, width));
  }
  return cams;
}

struct TinyDatasetOptions {
  int cameras = 3;
  int width = 32;
  int height = 24;
  int frames = 3;
  int background_frames = 2;
};

/// The scene.yaml of the tiny dataset; tests edit it to make one thing wrong.
inline std::string TinySceneYaml(const TinyDatasetOptions& o = {}) {
  return "name: tiny\n"
         "calibration: calib/cameras.yaml\n"
         "frames: \"frames/{camera}/{frame:06d}.png\"\n"
         "background: \"background/{camera}/{frame:06d}.png\"\n"
         "frame_range: [0, " + std::to_string(o.frames - 1) + "]\n"
         "background_range: [0, " + std::to_string(o.background_frames - 1) + "]\n"
         "fps: 25\n"
         "ground_z: 0.0\n"
         "volume:\n"
         "  min: [-0.5, -0.5, 0.0]\n"
         "  max: [0.5, 0.5, 1.0]\n"
         "voxel_size: 0.1\n";
}

/// Writes a complete, valid dataset into `root`; returns the path of its scene.yaml.
inline std::filesystem::path WriteTinyDataset(const std::filesystem::path& root, const TinyDatasetOptions& o = {}) {
  const std::vector<Camera> cams = RingCameras(o.cameras, o.width, o.height);
  WriteCamerasOpenCv(root / "calib/cameras.yaml", cams);
  cv::Mat img(o.height, o.width, CV_8UC3);
  cv::RNG rng(7);
  for (const Camera& cam : cams) {
    std::filesystem::create_directories(root / "frames" / cam.name);
    std::filesystem::create_directories(root / "background" / cam.name);
    for (int f = 0; f < o.frames; ++f) {
      rng.fill(img, cv::RNG::UNIFORM, 0, 255);
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      cv::imwrite((root / "frames" / cam.name / name).string(), img);
      if (f < o.background_frames) cv::imwrite((root / "background" / cam.name / name).string(), img);
    }
  }
  WriteText(root / "scene.yaml", TinySceneYaml(o));
  return root / "scene.yaml";
}

}  // namespace obscura::testing
