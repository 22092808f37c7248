// SPDX-License-Identifier: Apache-2.0
/// @file reprojection.h
/// @brief Silhouettes of a reconstruction reprojected into the cameras, and their IoU with a mask.
///
/// Design: the voxels with p >= threshold (tiles expanded to voxels) form a solid set S. Its image
/// in a view is the union of the images of its voxels, and every viewing ray that meets S leaves it
/// through a face of a voxel whose face neighbour is not in S; so it is enough to rasterize the
/// *boundary* voxels of S (those with at least one of the 6 face neighbours outside S). Each one is
/// drawn as the convex hull of its 8 projected corners (exact for a pinhole camera, and a very
/// close approximation under lens distortion). Pixels are filled with OpenCV's rule (pixel centres
/// inside the polygon, 1/16 pixel sub-pixel precision). Views are processed in parallel.
///
/// This is what the contact sheet draws and what the reprojection-IoU checks of the tests and of
/// run.json measure.
#pragma once

#include <openvdb/openvdb.h>

#include <opencv2/core.hpp>
#include <vector>

#include "obscura/core/camera.h"

namespace obscura {

/// Per-view reprojection IoU of one frame (report frames only): what WriteReport measures and
/// run.json's "reprojection" lists.
struct ReprojectionRecord {
  int frame = 0;
  std::vector<double> iou_per_view;       // in scene camera order
  std::vector<double> coverage_per_view;  // fraction of the reference silhouette covered
  /// With an occluder map: IoU on the part not hidden by the reliable occluder, and the fraction of
  /// the reprojection hidden (plot_view_occlusion.h); without one, equal to iou_per_view and 0.
  std::vector<double> iou_visible_per_view;
  std::vector<double> occluded_fraction_per_view;
};

/// The boundary voxels of {p >= threshold} in `grid` (index space).
std::vector<openvdb::Coord> OccupiedBoundaryVoxels(const openvdb::FloatGrid& grid, float threshold);

/// Rasterizes the given voxels (cubes of the grid's voxel size, centred at indexToWorld(ijk)) into
/// an 8-bit mask of the camera's size: 255 where covered, 0 elsewhere. Voxels with a corner behind
/// the camera are skipped.
cv::Mat RasterizeVoxels(const std::vector<openvdb::Coord>& voxels, double voxel_size_m,
                        const Camera& camera);

/// RasterizeVoxels(OccupiedBoundaryVoxels(grid, threshold), ...) for every camera (in parallel).
std::vector<cv::Mat> ReprojectOccupancy(const openvdb::FloatGrid& grid, float threshold,
                                        const std::vector<Camera>& cameras);

/// Fraction of {reference >= 128} that {covered >= 128} covers (recall). Returns 1 if the
/// reference is empty.
double MaskCoverage(const cv::Mat& covered, const cv::Mat& reference);

/// Intersection over union of {a >= 128} and {b >= 128} (8-bit masks of the same size). Returns 1
/// if both are empty.
double MaskIoU(const cv::Mat& a, const cv::Mat& b);

}  // namespace obscura
