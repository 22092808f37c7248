// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/scene_info.h"

#include <iomanip>
#include <sstream>

#include "obscura/core/frame_source.h"

namespace obscura {

SceneInfo DescribeScene(const Scene& scene) {
  SceneInfo info;
  info.name = scene.name;
  info.scene_file = scene.scene_file.string();
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  info.frames_are_video = frames.IsVideo();
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    const Camera& cam = scene.cameras[c];
    SceneInfo::CameraInfo ci;
    ci.name = cam.name;
    ci.width = cam.image_width;
    ci.height = cam.image_height;
    ci.fx = cam.K(0, 0);
    ci.fy = cam.K(1, 1);
    ci.distortion = cam.HasDistortion();
    ci.center_in_world = cam.CenterInWorld();
    ci.frames_available = frames.CountAvailable(static_cast<int>(c));
    info.cameras.push_back(ci);
  }
  info.frame_range = scene.frame_range;
  info.background_range = scene.background_range;
  info.has_masks = scene.masks.has_value();
  info.volume = scene.volume;
  info.dims = scene.volume.Dims();
  info.voxel_count = scene.volume.VoxelCount();
  info.coverage = ComputeCoverage(scene.cameras, scene.volume);
  return info;
}

nlohmann::json ToJson(const SceneInfo& info) {
  nlohmann::json j;
  j["name"] = info.name;
  j["scene"] = info.scene_file;
  j["cameras"] = nlohmann::json::array();
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const auto& ci = info.cameras[c];
    j["cameras"].push_back({{"name", ci.name},
                            {"image_width", ci.width},
                            {"image_height", ci.height},
                            {"fx", ci.fx},
                            {"fy", ci.fy},
                            {"distortion", ci.distortion},
                            {"center_in_world_m", {ci.center_in_world.x(), ci.center_in_world.y(), ci.center_in_world.z()}},
                            {"frames_available", ci.frames_available},
                            {"coverage", info.coverage.fraction_seen_by_camera[c]}});
  }
  j["frames"] = {{"range", {info.frame_range.first, info.frame_range.last}},
                 {"count", info.frame_range.Count()},
                 {"video", info.frames_are_video}};
  if (info.background_range)
    j["background"] = {{"range", {info.background_range->first, info.background_range->last}},
                       {"count", info.background_range->Count()}};
  j["masks"] = info.has_masks;
  j["volume"] = {{"min_m", {info.volume.min_m.x(), info.volume.min_m.y(), info.volume.min_m.z()}},
                 {"max_m", {info.volume.max_m.x(), info.volume.max_m.y(), info.volume.max_m.z()}},
                 {"voxel_size_m", info.volume.voxel_size_m},
                 {"dims", {info.dims.x(), info.dims.y(), info.dims.z()}},
                 {"voxel_count", info.voxel_count}};
  j["coverage"] = {{"seen_by_at_least_2", info.coverage.fraction_seen_by_at_least_2},
                   {"seen_by_at_least_3", info.coverage.fraction_seen_by_at_least_3},
                   {"seen_by_all", info.coverage.fraction_seen_by_all},
                   {"samples", info.coverage.samples}};
  return j;
}

std::string ToText(const SceneInfo& info) {
  std::ostringstream os;
  os << std::fixed;
  os << "scene   " << info.name << "  (" << info.scene_file << ")\n";
  os << "frames  " << info.frame_range.first << ".." << info.frame_range.last << "  (" << info.frame_range.Count()
     << (info.frames_are_video ? " frames, video)" : " frames)");
  if (info.background_range) os << "   background " << info.background_range->Count() << " frames";
  if (info.has_masks) os << "   masks given";
  os << "\n";
  os << "volume  [" << std::setprecision(3) << info.volume.min_m.transpose() << "] .. [" << info.volume.max_m.transpose()
     << "] m at " << info.volume.voxel_size_m * 100 << " cm: " << info.dims.x() << " x " << info.dims.y() << " x "
     << info.dims.z() << " = " << info.voxel_count << " voxels\n";
  os << "cameras " << info.cameras.size() << "\n";
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const auto& ci = info.cameras[c];
    os << "  " << std::left << std::setw(12) << ci.name << std::right << std::setw(5) << ci.width << "x"
       << std::setw(4) << std::left << ci.height << std::right << "  f " << std::setprecision(1) << ci.fx
       << (ci.distortion ? "  distorted" : "           ") << "  sees " << std::setprecision(1)
       << 100.0 * info.coverage.fraction_seen_by_camera[c] << "% of the volume, " << ci.frames_available
       << " frames\n";
  }
  os << "coverage  >=2 cameras " << std::setprecision(1) << 100.0 * info.coverage.fraction_seen_by_at_least_2
     << "%   >=3 cameras " << 100.0 * info.coverage.fraction_seen_by_at_least_3 << "%   all cameras "
     << 100.0 * info.coverage.fraction_seen_by_all << "%\n";
  return os.str();
}

}  // namespace obscura
