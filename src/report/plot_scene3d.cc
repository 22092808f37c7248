// SPDX-License-Identifier: Apache-2.0
/// @file plot_scene3d.cc
/// @brief The report's 3D view data (see plot_scene3d.h).
#include "obscura/report/plot_scene3d.h"

#include <unistd.h>

#include <Eigen/LU>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "obscura/core/atomic_file.h"
#include "obscura/report/plot_canvas.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

constexpr const char* kViewerFiles[] = {"three_bundle.js", "scene3d_view.js"};

std::int64_t PackCell(const Eigen::Vector3i& c) {
  // 21 bits per axis (offset so that negative indices pack), enough for +-10^6 cells.
  constexpr std::int64_t kOffset = 1 << 20;
  return ((c.x() + kOffset) << 42) | ((c.y() + kOffset) << 21) | (c.z() + kOffset);
}

/// Keeps `max` of `n` items evenly spaced (all when n <= max).
std::vector<size_t> EvenSubset(size_t n, size_t max) {
  std::vector<size_t> keep;
  if (n <= max) {
    for (size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  for (size_t i = 0; i < max; ++i) keep.push_back(i * n / max);
  return keep;
}

nlohmann::json Round(const Eigen::Vector3d& v) {
  auto r = [](double x) { return std::round(x * 1000.0) / 1000.0; };  // millimetres are enough
  return {r(v.x()), r(v.y()), r(v.z())};
}

}  // namespace

bool Scene3dOptions::Check(std::string* error) const {
  if (!(cell_size_m > 0 && std::isfinite(cell_size_m))) {
    *error = "cell_size_m must be > 0, got " + std::to_string(cell_size_m);
    return false;
  }
  if (max_cells_per_frame < 1 || max_occluder_cells < 1) {
    *error = "max_cells_per_frame and max_occluder_cells must be >= 1";
    return false;
  }
  if (!(frustum_depth_m > 0 && std::isfinite(frustum_depth_m))) {
    *error = "frustum_depth_m must be > 0, got " + std::to_string(frustum_depth_m);
    return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> CameraFrustumCorners(const Camera& camera, double depth_m) {
  const Eigen::Matrix3d K_inv = camera.K.inverse();
  const Eigen::Matrix3d world_from_cam = camera.cam_from_world_R.transpose();
  const Eigen::Vector3d center = camera.CenterInWorld();
  std::vector<Eigen::Vector3d> out{center};
  // Pixel centres are integers, so the image's outer corners are at -0.5 and w - 0.5 (camera.h).
  const double w = camera.image_width - 0.5, h = camera.image_height - 0.5;
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w, -0.5), Eigen::Vector2d(w, h),
                                    Eigen::Vector2d(-0.5, h)}) {
    const Eigen::Vector3d ray_in_camera = K_inv * Eigen::Vector3d(px.x(), px.y(), 1.0);  // z = 1
    out.push_back(center + world_from_cam * (ray_in_camera * depth_m));
  }
  return out;
}

Scene3dFrame DownsampleLabelGrid(int frame, const openvdb::FloatGrid& label, const Scene3dOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument("scene3d options: " + error);
  // Per cell: voxel counts per label (labels are small integers; U = -1).
  std::unordered_map<std::int64_t, std::pair<Eigen::Vector3i, std::map<int, long>>> cells;
  const openvdb::math::Transform& xf = label.transform();
  long unknown_voxels = 0;
  auto add = [&](const openvdb::Coord& ijk, float value) {
    const int k = static_cast<int>(std::lround(value));
    if (k == 0) return;
    unknown_voxels += k == -1;
    const openvdb::Vec3d p = xf.indexToWorld(ijk);
    const Eigen::Vector3i c(static_cast<int>(std::floor(p.x() / options.cell_size_m + 0.5)),
                            static_cast<int>(std::floor(p.y() / options.cell_size_m + 0.5)),
                            static_cast<int>(std::floor(p.z() / options.cell_size_m + 0.5)));
    auto& entry = cells[PackCell(c)];
    entry.first = c;
    ++entry.second[k];
  };
  for (auto it = label.cbeginValueOn(); it; ++it) {
    if (it.isVoxelValue()) {
      add(it.getCoord(), *it);
    } else {  // a tile: every voxel of it
      const openvdb::CoordBBox box = it.getBoundingBox();
      for (auto c = box.begin(); c; ++c) add(*c, *it);
    }
  }
  Scene3dFrame out;
  out.frame = frame;
  out.unknown_volume_m3 = unknown_voxels * std::pow(label.voxelSize()[0], 3);
  std::vector<std::pair<Eigen::Vector3i, int>> surface;
  for (const auto& [key, entry] : cells) {
    const Eigen::Vector3i& c = entry.first;
    bool inner = true;
    for (int a = 0; a < 3 && inner; ++a)
      for (int s : {-1, 1}) {
        Eigen::Vector3i n = c;
        n[a] += s;
        if (!cells.count(PackCell(n))) {
          inner = false;
          break;
        }
      }
    if (inner) continue;
    int best = 0;
    long best_count = -1;
    for (const auto& [k, count] : entry.second)  // ascending k: ties go to U (-1), then the lower label
      if (count > best_count) best = k, best_count = count;
    surface.emplace_back(c, best);
  }
  // A deterministic order (the hash map's is not): by z, then y, then x.
  std::sort(surface.begin(), surface.end(), [](const auto& a, const auto& b) {
    if (a.first.z() != b.first.z()) return a.first.z() < b.first.z();
    if (a.first.y() != b.first.y()) return a.first.y() < b.first.y();
    return a.first.x() < b.first.x();
  });
  for (size_t i : EvenSubset(surface.size(), static_cast<size_t>(options.max_cells_per_frame))) {
    out.cells.push_back(surface[i].first);
    out.labels.push_back(surface[i].second);
  }
  return out;
}

Scene3dRecorder::Scene3dRecorder(const Scene3dOptions& options) : options_(options) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument("scene3d options: " + error);
}

void Scene3dRecorder::AddFrame(int frame, const openvdb::FloatGrid& label) {
  frames_.push_back(DownsampleLabelGrid(frame, label, options_));
}

std::vector<VolumeSample> Scene3dRecorder::UnknownVolume() const {
  std::vector<VolumeSample> out;
  for (const Scene3dFrame& f : frames_) out.push_back({f.frame, f.unknown_volume_m3});
  return out;
}

nlohmann::json Scene3dRecorder::ToJson(const VolumeSpec& volume, const std::vector<Camera>& cameras,
                                       const OccluderMap* occluder, const OccluderThresholds& thresholds) const {
  nlohmann::json j;
  j["volume"] = {{"min_m", Round(volume.min_m)}, {"max_m", Round(volume.max_m)}, {"voxel_size_m", volume.voxel_size_m}};
  j["cell_size_m"] = options_.cell_size_m;
  nlohmann::json frames = nlohmann::json::array();
  for (const Scene3dFrame& f : frames_) {
    // Flat arrays (x y z per cell; one label per cell): the smallest JSON for many cells.
    std::vector<int> xyz;
    xyz.reserve(f.cells.size() * 3);
    for (const auto& c : f.cells) xyz.insert(xyz.end(), {c.x(), c.y(), c.z()});
    frames.push_back({{"frame", f.frame}, {"cells", xyz}, {"labels", f.labels}});
  }
  j["frames"] = frames;
  // The report's one palette (plot_canvas.h LabelColor), so a label has the same colour here as in
  // the overlays and plots.
  std::set<int> labels;
  for (const Scene3dFrame& f : frames_) labels.insert(f.labels.begin(), f.labels.end());
  nlohmann::json colors = nlohmann::json::object();
  for (int k : labels) {
    const cv::Scalar bgr = LabelColor(k);
    char hex[8];
    std::snprintf(hex, sizeof(hex), "#%02x%02x%02x", int(bgr[2]), int(bgr[1]), int(bgr[0]));
    colors[std::to_string(k)] = hex;
  }
  j["label_colors"] = colors;
  if (occluder) {
    std::vector<Eigen::Vector3i> reliable;
    occluder->ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
      if (s.p_occluder > thresholds.p_threshold && s.reliability > thresholds.reliability_min) reliable.push_back(ijk);
    });
    std::sort(reliable.begin(), reliable.end(), [](const auto& a, const auto& b) {
      return std::tie(a.z(), a.y(), a.x()) < std::tie(b.z(), b.y(), b.x());
    });
    std::vector<int> xyz;
    for (size_t i : EvenSubset(reliable.size(), static_cast<size_t>(options_.max_occluder_cells)))
      xyz.insert(xyz.end(), {reliable[i].x(), reliable[i].y(), reliable[i].z()});
    j["occluder"] = {{"resolution_m", occluder->resolution_m()},
                     {"p_threshold", thresholds.p_threshold},
                     {"reliability_min", thresholds.reliability_min},
                     {"reliable_voxels", reliable.size()},
                     {"cells", xyz}};
  } else {
    j["occluder"] = nullptr;
  }
  nlohmann::json cams = nlohmann::json::array();
  for (const Camera& c : cameras) {
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& p : CameraFrustumCorners(c, options_.frustum_depth_m)) corners.push_back(Round(p));
    cams.push_back({{"name", c.name}, {"frustum", corners}});
  }
  j["cameras"] = cams;
  return j;
}

std::optional<fs::path> ReportAssetsDir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("OBSCURA_REPORT_ASSETS"); env && *env) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "report_assets");
    candidates.push_back(exe.parent_path().parent_path() / "share" / "obscura" / "report_assets");
  }
  for (const fs::path& dir : candidates) {
    bool all = true;
    for (const char* f : kViewerFiles) all = all && fs::exists(dir / f, ec);
    if (all) return dir;
  }
  return std::nullopt;
}

std::vector<fs::path> WriteScene3d(const fs::path& report_dir, const fs::path& assets, const nlohmann::json& data) {
  std::vector<fs::path> written;
  const fs::path data_js = report_dir / "scene3d_data.js";
  WriteTextFileAtomically(data_js, "window.OBSCURA_SCENE3D = " + data.dump() + ";\n");
  written.push_back(data_js);
  for (const char* f : kViewerFiles) {
    const fs::path to = report_dir / f;
    WriteFileAtomically(to, [&](const fs::path& tmp) { fs::copy_file(assets / f, tmp, fs::copy_options::overwrite_existing); });
    written.push_back(to);
  }
  return written;
}

std::string Scene3dReportSection(const fs::path& report_dir, const Scene3dRecorder* recorder, const VolumeSpec& volume,
                                 const std::vector<Camera>& cameras, const OccluderMap* occluder,
                                 const OccluderThresholds& thresholds) {
  const std::optional<fs::path> assets = recorder ? ReportAssetsDir() : std::nullopt;
  if (!recorder || !assets) {  // nothing of an earlier run's view may stay behind
    std::error_code ec;
    fs::remove(report_dir / "scene3d_data.js", ec);
    for (const char* f : kViewerFiles) fs::remove(report_dir / f, ec);
  }
  if (!recorder) return "";
  if (!assets)
    return "<h2>3D view</h2>\n<p>Not written: the viewer files (three.js bundled from npm) were not found. Run "
           "<code>tools/setup.sh</code> (installs the npm packages into tools/report3d/), rebuild, and run "
           "again; or point OBSCURA_REPORT_ASSETS at a folder with three_bundle.js and scene3d_view.js.</p>\n";
  const nlohmann::json data = recorder->ToJson(volume, cameras, occluder, thresholds);
  WriteScene3d(report_dir, *assets, data);
  std::string legend;
  for (const auto& [k, colour] : data["label_colors"].items())
    legend += "<span class=\"swatch\" style=\"background:" + colour.get<std::string>() + "\"></span>" +
              (k == "-1" ? std::string("U (not identified yet)") : "person L" + k) + " &nbsp; ";
  const long reliable = occluder ? data["occluder"]["reliable_voxels"].get<long>() : 0;
  std::ostringstream html;
  html << "<h2>3D view</h2>\n<p>The reconstruction in 3D, one frame at a time (the slider, or play). Drag to "
       << "turn, wheel to zoom, right-drag to pan. People: their surface, in cells of "
       << data["cell_size_m"].get<double>() * 100 << " cm, coloured by label: " << legend
       << "<br><span class=\"swatch\" style=\"background:#d03020\"></span>reliable occluder (p(O) &gt; "
       << thresholds.p_threshold << ", R &gt; " << thresholds.reliability_min << ", eq. 12; " << reliable
       << " voxels)" << (occluder ? "" : ": no occluder map in this run")
       << " &nbsp; <span class=\"swatch\" style=\"background:#66ccff\"></span>cameras (frusta) &nbsp; "
       << "<span class=\"swatch\" style=\"background:#bbbbbb\"></span>reconstruction volume; grid: 1 m on the "
       << "ground (z = 0).</p>\n"
       << "<div id=\"scene3d\"><div id=\"scene3d-canvas\" style=\"width:100%;max-width:1100px;height:560px\"></div>\n"
       << "<div><button id=\"scene3d-play\">play</button> <input id=\"scene3d-frame\" type=\"range\" "
       << "style=\"width:60%\"> <span id=\"scene3d-frame-label\"></span></div>\n"
       << "<p id=\"scene3d-status\">Loading the 3D view (needs JavaScript and WebGL)...</p></div>\n"
       << "<script src=\"three_bundle.js\"></script>\n<script src=\"scene3d_data.js\"></script>\n"
       << "<script src=\"scene3d_view.js\"></script>\n";
  return html.str();
}

}  // namespace obscura
