// SPDX-License-Identifier: Apache-2.0
/// @file scene_info.h
/// @brief What `obscura info` reports about a scene: cameras, frames, volume, coverage.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "obscura/core/coverage.h"
#include "obscura/core/scene.h"

namespace obscura {

struct SceneInfo {
  std::string name;
  std::string scene_file;
  struct CameraInfo {
    std::string name;
    int width = 0, height = 0;
    double fx = 0, fy = 0;
    bool distortion = false;
    Eigen::Vector3d center_in_world = Eigen::Vector3d::Zero();
    int frames_available = 0;
  };
  std::vector<CameraInfo> cameras;
  FrameRange frame_range;
  std::optional<FrameRange> background_range;
  bool has_masks = false;
  bool frames_are_video = false;
  VolumeSpec volume;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  long long voxel_count = 0;
  CoverageSummary coverage;
};

SceneInfo DescribeScene(const Scene& scene);
nlohmann::json ToJson(const SceneInfo& info);
std::string ToText(const SceneInfo& info);

}  // namespace obscura
