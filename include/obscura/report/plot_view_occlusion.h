// SPDX-License-Identifier: Apache-2.0
/// @file plot_view_occlusion.h
/// @brief The part of a view where the reconstruction is hidden behind the known occluder, and the
///        reprojection IoU on the visible part (the report's camera views, docs/report.md).
///
/// A person behind a pillar is, rightly, reconstructed whole (the other views see them); in the
/// view the pillar hides them from, the reference silhouette is cut, and the plain reprojection
/// IoU scores the hidden part as a miss. That is the method working, not an error. So, per view:
///  - a boundary voxel X of {p >= threshold} (reprojection.h) is *hidden* when the reliable
///    occluder in front of it along the view's ray has p(Ô) >= p_front_min (FrontOccluderBuffer,
///    Sect. 3.1.6: the occluder voxels with R > 0.8 and p(O) >= 0.5 nearer than X);
///  - the occluded part is the image of the hidden voxels minus that of the visible ones (a pixel
///    where any reconstructed voxel is in sight is scored);
///  - IoU_visible = IoU(reprojection \ occluded, reference \ occluded).
/// The "known occluder" is the run's map after its last frame (the occluder is static).
#pragma once

#include <openvdb/openvdb.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/occluder/occlusion_prior.h"

namespace obscura {

/// Per view, 8UC1: 255 where the reprojected reconstruction is hidden by the occluder, 0 elsewhere.
/// `front` holds one buffer per camera (FrontOccluderBuffer::Build); p_front_min in (0, 1].
std::vector<cv::Mat> OccludedReprojection(const openvdb::FloatGrid& p_object, float threshold,
                                          const std::vector<Camera>& cameras,
                                          const std::vector<FrontOccluderBuffer>& front, double p_front_min = 0.5);

/// IoU of {a >= 128} and {b >= 128} over the pixels where excluded < 128 (excluded may be empty:
/// plain IoU). Returns 1 if both are empty there.
double MaskIoUOutside(const cv::Mat& a, const cv::Mat& b, const cv::Mat& excluded);

/// The camera image with the occluded part hatched (diagonal lines in `colour_bgr`, every 6 px,
/// and its outline), so the contact sheet shows what the IoU leaves out. Returns a copy.
cv::Mat DrawOccludedPart(const cv::Mat& image_bgr, const cv::Mat& occluded,
                         const cv::Scalar& colour_bgr = cv::Scalar(255, 255, 0));

/// One cell of index.html's IoU table: the plain IoU, or, where the occluder hides part of the
/// reconstruction, the visible-part IoU with the plain one and the hidden share beside it.
std::string ReprojectionCellHtml(double iou, double iou_visible, double occluded_fraction);
/// The note under that table (how to read the hatched views).
std::string ReprojectionTableNoteHtml();

}  // namespace obscura
