// SPDX-License-Identifier: Apache-2.0
/// @file contour_samples.h
/// @brief Contour samples of the silhouettes and the search for their rim points along the viewing
///        ray (docs/calibration.md, "Samples" and "Consistency gap", eq. C5).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/calibration/silhouette_field.h"
#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura::calibration {

/// The silhouettes of one frame: one field per view (scene camera order).
struct FrameSilhouettes {
  int frame = 0;
  std::vector<SilhouetteField> fields;
};

struct SampleOptions {
  int max_samples_per_view = 1500; // per view and frame, evenly spaced along the outer contours
  double min_spacing_px = 1.0;     // at most one sample per this much contour length
  int border_margin_px = 6;        // contour pixels this close to the image border are not sampled
  double min_blob_area_px = 150.0; // smaller blobs (noise) are not sampled
  bool Check(std::string* error) const;
};

struct ContourSample {
  int frame_slot = 0;       // index into the FrameSilhouettes list
  int view = 0;
  int contour = 0;          // index of its contour in that view and frame; samples follow it in order
  Eigen::Vector2d pixel;    // sub-pixel boundary point (d = 0), pixel centres at integers
  Eigen::Vector2d normal;   // unit outward normal of the contour (gradient of d)
};

/// Evenly spaced samples on the outer contours of `mask` (8UC1), away from the border.
std::vector<ContourSample> SampleContours(const cv::Mat& mask, const SilhouetteField& field, int frame_slot,
                                          int view, const SampleOptions& options);

struct RaySearchOptions {
  double step_m = 0.02;        // coarse step along the ray; refined 8x around the chosen point
  double box_margin_m = 2.0;   // the search covers the volume grown sideways by this much (and z by -0.1, +0.5 m)
  int min_other_views = 2;     // the point must project into at least this many other images
  bool Check(std::string* error) const;
};

struct RaySearchResult {
  bool found = false;
  double gap_px = 0.0;              // eq. C5: max(0, min_lambda max_j d_j), pixels of view j
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
};

/// Eq. C5 along the ray of `sample` with the given cameras: the point of the ray that is deepest
/// inside (or least outside) the other views' silhouettes. Where the ray enters the others' hull
/// at several places, the most grazing entry (largest non-positive local minimum) is the rim point.
RaySearchResult SearchRimPoint(const std::vector<Camera>& cameras, const FrameSilhouettes& frame,
                               const ContourSample& sample, const VolumeSpec& volume,
                               const RaySearchOptions& options);

}  // namespace obscura::calibration
