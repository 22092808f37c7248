// SPDX-License-Identifier: Apache-2.0
/// @file calibrate_scene.cc
/// @brief The scene-level driver of `obscura calibrate`: inputs, refinement, calibrate.json, figure.
#include "obscura/calibration/calibrate_scene.h"

#include <Eigen/Geometry>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "obscura/core/atomic_file.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"

namespace obscura::calibration {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

nlohmann::json ToJson(const ViewConsistency& v) {
  return {{"samples", v.samples}, {"mean_gap_px", v.mean_gap_px}, {"rms_gap_px", v.rms_gap_px},
          {"inconsistent_fraction", v.inconsistent}, {"frontier_terms", v.frontier_terms},
          {"frontier_median_abs_px", v.frontier_median_abs_px}};
}

cv::Scalar GapColour(double gap) {
  if (gap < 0) return {128, 128, 128};
  if (gap <= 0.5) return {0, 200, 0};
  if (gap <= 2.0) return {0, 220, 220};
  if (gap <= 5.0) return {0, 140, 255};
  return {0, 0, 255};
}

}  // namespace

bool CalibrateOptions::Check(std::string* error) const {
  if (out_cameras.empty()) return *error = "an output calibration (--out) is required", false;
  return silhouettes.Check(error) && refine.Check(error);
}

nlohmann::json CameraChange(const Camera& before, const Camera& after) {
  const Eigen::Matrix3d delta = after.cam_from_world_R * before.cam_from_world_R.transpose();
  const double angle = Eigen::AngleAxisd(delta).angle() * kRadToDeg;
  return {{"rotation_deg", angle},
          {"center_mm", (after.CenterInWorld() - before.CenterInWorld()).norm() * 1e3},
          {"fx_px", after.K(0, 0) - before.K(0, 0)},
          {"fy_px", after.K(1, 1) - before.K(1, 1)},
          {"k1", after.dist[0] - before.dist[0]},
          {"k2", after.dist[1] - before.dist[1]}};
}

cv::Mat ResidualFigure(const std::vector<Camera>& cameras, const LoadedSilhouettes& silhouettes,
                       const RefineResult& result) {
  const int tile_w = 240, tile_h = 200, columns = 3;
  const int n = static_cast<int>(cameras.size());
  const int rows = (n + columns - 1) / columns;
  cv::Mat figure(rows * (tile_h + 20) + 30, columns * (2 * tile_w + 10), CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(figure, "contour samples by gap: green <= 0.5 px, yellow <= 2, orange <= 5, red > 5 (left before, right after)",
              {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  for (int c = 0; c < n && c < static_cast<int>(silhouettes.figure_masks.size()); ++c) {
    const cv::Mat& mask = silhouettes.figure_masks[c];
    cv::Rect box = cv::boundingRect(mask);
    if (box.area() == 0) box = cv::Rect(0, 0, mask.cols, mask.rows);
    box = cv::Rect(box.x - 10, box.y - 10, box.width + 20, box.height + 20) & cv::Rect(0, 0, mask.cols, mask.rows);
    const double scale = std::min(double(tile_w) / box.width, double(tile_h - 16) / box.height);
    for (int side = 0; side < 2; ++side) {
      const std::vector<double>& gaps = side == 0 ? result.gaps_before : result.gaps_after;
      cv::Mat crop;
      cv::resize(mask(box), crop, cv::Size(), scale, scale, cv::INTER_NEAREST);
      cv::Mat tile(tile_h, tile_w, CV_8UC3, cv::Scalar(40, 40, 40));
      cv::Mat crop_bgr;
      cv::cvtColor(crop / 255 * 110 + 40, crop_bgr, cv::COLOR_GRAY2BGR);
      crop_bgr.copyTo(tile(cv::Rect(0, 0, crop.cols, crop.rows)));
      for (size_t s = 0; s < silhouettes.samples.size(); ++s) {
        const ContourSample& sample = silhouettes.samples[s];
        if (sample.view != c || sample.frame_slot != silhouettes.figure_slot || s >= gaps.size() || gaps[s] < 0) continue;
        const cv::Point p(int((sample.pixel.x() - box.x) * scale), int((sample.pixel.y() - box.y) * scale));
        cv::circle(tile, p, 3, GapColour(gaps[s]), cv::FILLED, cv::LINE_AA);
      }
      const int x0 = (c % columns) * (2 * tile_w + 10) + side * tile_w, y0 = 30 + (c / columns) * (tile_h + 20);
      tile(cv::Rect(0, 0, tile_w, tile_h - 16)).copyTo(figure(cv::Rect(x0, y0 + 16, tile_w, tile_h - 16)));
      const ViewConsistency& v = side == 0 ? result.before.at(c) : result.after.at(c);
      char label[128];
      std::snprintf(label, sizeof(label), "%s %s: gap %.2f, frontier %.2f px", cameras[c].name.c_str(),
                    side == 0 ? "before" : "after", v.mean_gap_px, v.frontier_median_abs_px);
      cv::putText(figure, label, {x0 + 4, y0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    }
  }
  return figure;
}

CalibrateSummary CalibrateScene(const std::filesystem::path& scene_file, const CalibrateOptions& options_in) {
  std::string error;
  if (!options_in.Check(&error)) throw UsageError("calibrate: " + error);
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  const Scene scene = LoadScene(scene_file);
  CalibrateOptions options = options_in;
  if (!options.fixed_names.empty()) {
    options.refine.fixed_cameras.clear();
    for (const std::string& name : options.fixed_names) {
      const int c = scene.CameraIndex(name);
      if (c < 0) throw InputError("--fix: camera '" + name + "' is not a camera of " + scene.scene_file.string());
      options.refine.fixed_cameras.push_back(c);
    }
  }
  if (options.silhouettes.models_dir.empty())
    options.silhouettes.models_dir = options.out_cameras.parent_path() / "calibrate_models";
  const LoadedSilhouettes silhouettes = LoadSilhouettes(scene, options.silhouettes);
  if (silhouettes.samples.empty())
    throw InputError(scene.scene_file.string() + ": no silhouette contour away from the image border in the frames used");
  const RefineResult result =
      RefineCalibration(scene.cameras, silhouettes.frames, silhouettes.samples, scene.volume, options.refine);
  WriteCamerasOpenCv(options.out_cameras, result.cameras);

  CalibrateSummary summary;
  const std::filesystem::path dir = options.out_cameras.parent_path();
  summary.json_path = dir / "calibrate.json";
  summary.figure_path = dir / "calibrate_residuals.png";
  nlohmann::json& j = summary.report;
  j["scene"] = scene.scene_file.string();
  j["input_calibration"] = scene.calibration_file.string();
  j["output"] = options.out_cameras.string();
  j["refine"] = ToString(options.refine.mode);
  j["silhouettes"] = silhouettes.source;
  nlohmann::json frames = nlohmann::json::array(), fixed = nlohmann::json::array();
  for (const auto& f : silhouettes.frames) frames.push_back(f.frame);
  for (int c : options.refine.fixed_cameras) fixed.push_back(scene.cameras[c].name);
  j["frames"] = frames;
  j["fixed_cameras"] = fixed;
  j["samples"] = result.samples;
  nlohmann::json rounds = nlohmann::json::array();
  for (const RoundSummary& r : result.rounds)
    rounds.push_back({{"frontier_terms", r.residual_blocks},
                      {"initial_cost", r.initial_cost}, {"final_cost", r.final_cost}, {"iterations", r.iterations},
                      {"termination", r.termination}, {"search_s", r.search_s}, {"solve_s", r.solve_s}});
  j["ceres"] = {{"rounds", rounds}, {"brief_report", result.ceres_report}};
  nlohmann::json cams = nlohmann::json::array();
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    nlohmann::json cj = {{"name", scene.cameras[c].name}};
    cj["change"] = CameraChange(scene.cameras[c], result.cameras[c]);
    cj["consistency_before"] = ToJson(result.before[c]);
    cj["consistency_after"] = ToJson(result.after[c]);
    cams.push_back(cj);
  }
  j["cameras"] = cams;
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  j["timing"] = {{"silhouettes_s", silhouettes.load_s}, {"refine_s", result.total_s}, {"total_s", total_s},
                 {"cpu_s", CpuSeconds() - cpu0}, {"peak_rss_mib", PeakRssMiB()}};
  WriteTextFileAtomically(summary.json_path, j.dump(2) + "\n");
  const cv::Mat figure = ResidualFigure(scene.cameras, silhouettes, result);
  WriteFileAtomically(summary.figure_path, [&](const std::filesystem::path& tmp) {
    if (!cv::imwrite(tmp.string(), figure)) throw std::runtime_error("cannot write " + tmp.string());
  });
  return summary;
}

}  // namespace obscura::calibration
