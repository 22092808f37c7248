// SPDX-License-Identifier: Apache-2.0
/// @file plot_scene3d.h
/// @brief The report's 3D view (docs/report.md): the reconstructed people per frame (downsampled
///        voxels coloured by label), the reliable occluder and the cameras as frusta, written as
///        report/scene3d_data.js for the three.js viewer (report/scene3d_view.js).
///
/// Data (kept small): every frame's `label` grid (k >= 1 objects, -1 = U) is resampled on a
/// coarser cubic lattice of cell_size_m (a cell takes the label most of its voxels carry) and only
/// the cells with at least one empty face neighbour (the surface) are kept, as integer cell
/// indices. The occluder is the map's conservative occluder (p(O) > 0.5 and R > 0.8, eq. 12) at
/// the map's resolution. Each camera is its centre and the four rays through its image corners,
/// cut at frustum_depth_m along the optical axis.
///
/// The file is a classic script, `window.OBSCURA_SCENE3D = {...};`, loaded by index.html with
/// <script src>, so that the report works from file:// (no fetch, no ES modules). The viewer and
/// three.js (three_bundle.js) are copied from the report assets folder (ReportAssetsDir()).
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/report/plot_label_volume.h"

namespace obscura {

struct Scene3dOptions {
  /// Edge of the cells the people are drawn with, metres (>= the voxel size is useful).
  double cell_size_m = 0.05;
  /// At most this many surface cells per frame (the rest are dropped evenly), >= 1.
  int max_cells_per_frame = 4000;
  /// At most this many reliable occluder voxels (dropped evenly beyond), >= 1.
  int max_occluder_cells = 20000;
  /// Distance along the optical axis at which the drawn frusta end, metres (> 0).
  double frustum_depth_m = 0.8;
  bool Check(std::string* error) const;
};

/// One frame of people: surface cells (indices on the cell_size_m lattice) and their labels.
struct Scene3dFrame {
  int frame = 0;
  std::vector<Eigen::Vector3i> cells;
  std::vector<int> labels;  // k >= 1, or -1 for U; one per cell
  /// Exact volume of the grid's U voxels (label -1), m^3: the grey curve of the per-label volume
  /// plot (Fig. 14), counted in the same pass.
  double unknown_volume_m3 = 0;
};

/// The corners of a camera's frustum, world metres: centre, then the image corners (0,0), (w,0),
/// (w,h), (0,h) at depth `depth_m` along the optical axis (distortion ignored).
std::vector<Eigen::Vector3d> CameraFrustumCorners(const Camera& camera, double depth_m);

/// The surface cells of a label grid resampled on the cell_size_m lattice (see the file comment).
Scene3dFrame DownsampleLabelGrid(int frame, const openvdb::FloatGrid& label, const Scene3dOptions& options);

/// Collects the frames during a run (AddFrame from the pipeline's serial write stage), then writes
/// the data file.
class Scene3dRecorder {
 public:
  explicit Scene3dRecorder(const Scene3dOptions& options = {});
  void AddFrame(int frame, const openvdb::FloatGrid& label);
  const std::vector<Scene3dFrame>& frames() const { return frames_; }
  /// Per recorded frame, the volume of U (report input `unknown_volume`).
  std::vector<VolumeSample> UnknownVolume() const;
  const Scene3dOptions& options() const { return options_; }

  /// The data as JSON: volume, cell size, frames, occluder (when given), cameras.
  nlohmann::json ToJson(const VolumeSpec& volume, const std::vector<Camera>& cameras, const OccluderMap* occluder,
                        const OccluderThresholds& thresholds) const;

 private:
  Scene3dOptions options_;
  std::vector<Scene3dFrame> frames_;
};

/// Where the viewer files (three_bundle.js, scene3d_view.js) are: $OBSCURA_REPORT_ASSETS, else
/// <executable>/../report_assets (the build tree), else <executable>/../share/obscura/report_assets.
/// nullopt when none holds three_bundle.js (tools/setup.sh was not run before the build).
std::optional<std::filesystem::path> ReportAssetsDir();

/// Writes report_dir/scene3d_data.js and copies the viewer files from `assets` into report_dir.
/// Returns the files written.
std::vector<std::filesystem::path> WriteScene3d(const std::filesystem::path& report_dir,
                                                const std::filesystem::path& assets, const nlohmann::json& data);

/// index.html's "3D view" section. With `recorder` and the assets: writes the files (WriteScene3d)
/// and returns the section (canvas, frame slider, legend, the <script> tags). With `recorder` but
/// no assets: a note saying how to get the view. Without `recorder`: "". Files of an earlier run
/// that this one does not write are removed.
std::string Scene3dReportSection(const std::filesystem::path& report_dir, const Scene3dRecorder* recorder,
                                 const VolumeSpec& volume, const std::vector<Camera>& cameras,
                                 const OccluderMap* occluder, const OccluderThresholds& thresholds);

}  // namespace obscura
