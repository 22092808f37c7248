// SPDX-License-Identifier: Apache-2.0
/// @file report.h
/// @brief report/ of a run (shared/spec/outputs.md): the contact sheet PNG of the reconstruction
///        reprojected on the camera images, the plots that have data (docs/report.md), and an
///        index.html that shows them with captions and the per-view reprojection IoU table.
///
/// Files (each only when its input is present): contact_sheet.png, occluder_top.png and
/// occluder_side.png (input.occluder), occluder_volume.png (input.occluder_volume),
/// label_volume.png (input.tracks or input.unknown_volume), tracks_top.png (input.tracks),
/// label_overlay.png (frames with a `label` grid), index.html.
///
/// For each report frame and view: the p >= threshold voxels are reprojected (reprojection.h) and
/// compared with the reference silhouette (the given mask, or the sensor's per-pixel decision
/// evidence > 0 with background subtraction) by IoU. Files are written atomically.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/multiobject/tracks_csv.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/report/contact_sheet.h"
#include "obscura/report/plot_label_volume.h"
#include "obscura/report/plot_occluder_slices.h"
#include "obscura/report/plot_occluder_volume.h"
#include "obscura/report/plot_run_summary.h"
#include "obscura/report/plot_scene3d.h"
#include "obscura/report/plot_tracks.h"
#include "obscura/report/reprojection.h"

namespace obscura {

struct ReportFrame {
  int frame = 0;
  std::vector<cv::Mat> images;     // per view, 8UC3 BGR camera images
  std::vector<cv::Mat> reference;  // per view, 8UC1 reference silhouettes (>= 128 = inside)
  openvdb::FloatGrid::ConstPtr p_object;
  /// Optional (multi-object runs): the frame's label grid (k >= 1 objects, -1 = U, 0 empty), drawn
  /// as per-label colour overlays on the camera images.
  openvdb::FloatGrid::ConstPtr label;
};

struct ReportInput {
  std::string title;
  std::string reference;  // what `reference` holds: "masks" or "evidence"
  std::vector<std::string> camera_names;
  std::vector<ReportFrame> frames;
  /// The reconstruction volume (bounds of the slice and track plots).
  VolumeSpec volume;
  /// Optional: the occluder map after the last frame: top and side p(O) slices, unreliable
  /// voxels (R <= 0.8) masked.
  const OccluderMap* occluder = nullptr;
  /// Optional: occluder volume after each occluder update.
  std::vector<OccluderVolumeSample> occluder_volume;
  /// Optional (multi-object runs): the tracks.csv rows: per-label volume over time (Fig. 14) and
  /// the top-view track plot.
  std::vector<multiobject::TrackRecord> tracks;
  /// Optional (multi-object runs): volume of the unidentified label U per frame, the grey curve
  /// of the per-label volume plot (Fig. 14: U rises when a person enters, before discovery).
  std::vector<VolumeSample> unknown_volume;
  /// Optional: the people of every frame, for the 3D view (plot_scene3d.h), with the occluder and
  /// the cameras. Without the report assets (three.js) index.html says why there is no 3D view.
  const Scene3dRecorder* scene3d = nullptr;
};

struct ReportOptions {
  ContactSheetOptions sheet;
  /// Posterior threshold of the reprojected set.
  float threshold = 0.5f;
  /// Occluder p(O) top and side views (plot_occluder_slices.h).
  OccluderSliceOptions occluder_slices;
  /// Top-view track plot (plot_tracks.h).
  TrackPlotOptions tracks;
  /// Opacity of the label overlays' fill, in [0, 1] (plot_label_overlay.h).
  double label_overlay_alpha = 0.5;
  bool Check(std::string* error) const;
};

struct ReportResult {
  std::filesystem::path contact_sheet;  // report/contact_sheet.png
  std::filesystem::path index_html;     // report/index.html
  std::vector<ReprojectionRecord> reprojection;
  std::vector<std::filesystem::path> plots;  ///< every other PNG written (slices, series, tracks)
};

/// Renders and writes the report files into `report_dir`. Throws OptionsError (core/error.h) on invalid
/// options.
ReportResult WriteReport(const std::filesystem::path& report_dir, const std::vector<Camera>& cameras,
                         const ReportInput& input, const ReportOptions& options);

}  // namespace obscura
