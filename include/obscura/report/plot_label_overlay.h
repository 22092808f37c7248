// SPDX-License-Identifier: Apache-2.0
/// @file plot_label_overlay.h
/// @brief Report plot: the frame's `label` grid (label_grid.h) reprojected on the camera images,
///        one colour per label (plot_canvas.h LabelColor), the unidentified label U in grey.
///
/// Design. Each label's voxel set is rasterized into the view exactly as the contact sheet does
/// (reprojection.h: boundary voxels, convex hull of the 8 projected corners). Where two labels'
/// images overlap, the label whose centroid is nearer to the camera is drawn on top (painter's
/// order per view: exact for people who do not interpenetrate, which is what inter-occlusion
/// between objects looks like, Sect. 3.2). A tinted fill (alpha) plus a contour per label.
///
/// How to read it: every person should carry one colour in every view; a person split over two
/// colours, or two people under one, is a labelling error; grey (U) on a person means it has
/// not been identified (yet); colour where nobody stands is a ghost.
#pragma once

#include <openvdb/openvdb.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/report/contact_sheet.h"
#include "obscura/report/report.h"

namespace obscura {

/// The labels present in a label grid (integral values k >= 1, and -1 for U), ascending.
std::vector<int> LabelsInGrid(const openvdb::FloatGrid& label);

/// One view: the image scaled to `width_px` (height by aspect) with every label's reprojection
/// tinted (opacity `alpha` in [0, 1]) and outlined.
cv::Mat RenderLabelOverlay(const cv::Mat& image_bgr, const openvdb::FloatGrid& label, const Camera& camera,
                           int width_px, double alpha);

/// The sheet of every (frame, view) of the frames that have a label grid (frame-major, the
/// contact sheet's layout and thumbnail size), under a legend strip of the labels present.
/// Returns an empty Mat when no frame has a label grid.
cv::Mat RenderLabelOverlaySheet(const std::vector<ReportFrame>& frames, const std::vector<Camera>& cameras,
                                const ContactSheetOptions& sheet, double alpha = 0.5);

}  // namespace obscura
