// SPDX-License-Identifier: Apache-2.0
/// @file occluded_recall.h
/// @brief Recall on the voxels of true people that a static occluder hides from some views: what
///        the occlusion reasoning of Sect. 3.1 exists for (issue #20, docs/eval.md).
///
/// A true object voxel X (gt lattice, in the volume) is *hidden* from camera i at frame t when X's
/// centre is in front of the camera, projects inside its image (nearest pixel), and that pixel is
/// a person in gt/silhouettes (front-most object, static occluders ignored) but background in
/// gt/masks (visible labels): a static occluder covers the person there. (A person in front of
/// another is not "hidden": both images show a person at that pixel.) occluded_recall is the
/// fraction of the voxels hidden from >= 1 view that the result calls foreground, occluded_recall_2
/// the same for >= 2 views. The hull of the true silhouettes scores about 1, the visual hull of
/// the true visible masks about 0.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura::eval {

struct OccludedRecallCounts {
  std::int64_t hidden_1 = 0, found_1 = 0;  ///< true voxels hidden from >= 1 view; of those predicted
  std::int64_t hidden_2 = 0, found_2 = 0;  ///< the same, hidden from >= 2 views
  OccludedRecallCounts& operator+=(const OccludedRecallCounts& o) {
    hidden_1 += o.hidden_1, found_1 += o.found_1, hidden_2 += o.hidden_2, found_2 += o.found_2;
    return *this;
  }
  std::optional<double> Recall1() const;
  std::optional<double> Recall2() const;
};

/// Counts one frame. `truth` (gt `label`) and `predicted` (result `label`, sampled on the gt
/// lattice) share the voxel size `voxel_size_m` (voxel ijk centred at ijk * voxel_size_m); `box` is
/// the volume's index box. `silhouettes[i]`, `visible[i]`: 8UC1 gt/silhouettes and gt/masks of
/// camera i at this frame (camera image size). Predicted foreground: active, rounded value != 0.
OccludedRecallCounts CountOccludedRecall(const openvdb::FloatGrid& truth, const openvdb::FloatGrid& predicted,
                                         const openvdb::CoordBBox& box, double voxel_size_m,
                                         const std::vector<Camera>& cameras, const std::vector<cv::Mat>& silhouettes,
                                         const std::vector<cv::Mat>& visible);

}  // namespace obscura::eval
