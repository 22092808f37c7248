// SPDX-License-Identifier: Apache-2.0
/// @file occluded_recall.cc
/// @brief Recall on true voxels hidden by static occluders (see occluded_recall.h).
#include "obscura/eval/occluded_recall.h"

#include <cmath>
#include <stdexcept>

namespace obscura::eval {

std::optional<double> OccludedRecallCounts::Recall1() const {
  if (hidden_1 <= 0) return std::nullopt;
  return static_cast<double>(found_1) / static_cast<double>(hidden_1);
}

std::optional<double> OccludedRecallCounts::Recall2() const {
  if (hidden_2 <= 0) return std::nullopt;
  return static_cast<double>(found_2) / static_cast<double>(hidden_2);
}

OccludedRecallCounts CountOccludedRecall(const openvdb::FloatGrid& truth, const openvdb::FloatGrid& predicted,
                                         const openvdb::CoordBBox& box, double voxel_size_m,
                                         const std::vector<Camera>& cameras, const std::vector<cv::Mat>& silhouettes,
                                         const std::vector<cv::Mat>& visible) {
  if (silhouettes.size() != cameras.size() || visible.size() != cameras.size())
    throw std::invalid_argument("CountOccludedRecall: one silhouette and one visible mask per camera");
  OccludedRecallCounts counts;
  const openvdb::FloatGrid::ConstAccessor prediction = predicted.getConstAccessor();
  auto visit = [&](const openvdb::Coord& ijk) {
    if (!box.isInside(ijk)) return;
    const Eigen::Vector3d centre = Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()) * voxel_size_m;
    int hidden = 0;
    for (size_t i = 0; i < cameras.size(); ++i) {
      Eigen::Vector2d px;
      if (!cameras[i].Project(centre, &px)) continue;  // behind the camera
      const int u = static_cast<int>(std::floor(px.x() + 0.5)), v = static_cast<int>(std::floor(px.y() + 0.5));
      const cv::Mat& s = silhouettes[i];
      if (u < 0 || v < 0 || u >= s.cols || v >= s.rows) continue;
      if (s.at<uint8_t>(v, u) > 0 && visible[i].at<uint8_t>(v, u) == 0) ++hidden;
    }
    if (hidden == 0) return;
    float value = 0;
    const bool found = prediction.probeValue(ijk, value) && std::lround(value) != 0;
    ++counts.hidden_1;
    counts.found_1 += found;
    if (hidden >= 2) ++counts.hidden_2, counts.found_2 += found;
  };
  for (auto it = truth.cbeginValueOn(); it; ++it) {
    if (std::lround(*it) <= 0) continue;
    if (it.isVoxelValue()) {
      visit(it.getCoord());
    } else {  // an active tile: every voxel it covers
      const openvdb::CoordBBox tile = it.getBoundingBox();
      for (auto c = tile.begin(); c; ++c) visit(*c);
    }
  }
  return counts;
}

}  // namespace obscura::eval
