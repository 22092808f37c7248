// SPDX-License-Identifier: Apache-2.0
/// @file cmd_calibrate.cc
/// @brief `obscura calibrate <scene.yaml> --out refined.yaml [--frames a:b] [--refine MODE]
///        [--fix cam,...] [--json]`: camera refinement from silhouette consistency (docs/calibration.md).
#include <iostream>
#include <sstream>

#include "command_registry.h"
#include "obscura/calibration/calibrate_scene.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"
#include "obscura/pipeline/frame_selection.h"

namespace {

struct CalibrateArgs {
  std::string scene;
  std::string out;
  std::string frames;
  std::string refine = "pose";
  std::string fix;
  std::string silhouettes = "auto";
  int max_frames = obscura::calibration::SilhouetteLoadOptions{}.max_frames;
  int samples = obscura::calibration::SampleOptions{}.max_samples_per_view;
  int rounds = obscura::calibration::RefineOptions{}.rounds;
  int threads = obscura::calibration::RefineOptions{}.threads;
  bool json = false;
};

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ','))
    if (!name.empty()) names.push_back(name);
  return names;
}

void PrintText(const nlohmann::json& j) {
  std::cout << "calibrate: " << j["frames"].size() << " frames, " << j["samples"] << " contour samples ("
            << j["silhouettes"].get<std::string>() << "), refine " << j["refine"].get<std::string>() << "\n";
  std::printf("%-12s %10s %10s %8s %9s %9s %13s %13s\n", "camera", "rot_deg", "centre_mm", "fx_px", "gap_bef", "gap_aft",
              "frontier_bef", "frontier_aft");
  for (const auto& c : j["cameras"])
    std::printf("%-12s %10.4f %10.2f %8.2f %9.3f %9.3f %13.3f %13.3f\n", c["name"].get<std::string>().c_str(),
                c["change"]["rotation_deg"].get<double>(), c["change"]["center_mm"].get<double>(),
                c["change"]["fx_px"].get<double>(), c["consistency_before"]["mean_gap_px"].get<double>(),
                c["consistency_after"]["mean_gap_px"].get<double>(),
                c["consistency_before"]["frontier_median_abs_px"].get<double>(),
                c["consistency_after"]["frontier_median_abs_px"].get<double>());
  std::cout << "calibrate: " << j["ceres"]["brief_report"].get<std::string>() << "\n"
            << "calibrate: " << j["timing"]["total_s"].get<double>() << " s (CPU " << j["timing"]["cpu_s"].get<double>()
            << " s, peak RSS " << j["timing"]["peak_rss_mib"].get<double>() << " MiB)\n";
}

void SetupCalibrate(CLI::App& root) {
  auto* cmd = root.add_subcommand("calibrate", "Refine the cameras of a scene from silhouette consistency (Ceres)");
  auto a = std::make_shared<CalibrateArgs>();
  cmd->add_option("scene", a->scene, "scene.yaml (or its folder)")->required();
  cmd->add_option("--out", a->out, "Refined calibration, OpenCV YAML; calibrate.json and calibrate_residuals.png go next to it")->required();
  cmd->add_option("--frames", a->frames, "Frames to choose from, a:b (default: the scene's frame_range)");
  cmd->add_option("--refine", a->refine, "pose | pose+focal | pose+focal+distortion")->capture_default_str();
  cmd->add_option("--fix", a->fix, "Cameras that do not move, by name, comma-separated (default: the first)");
  cmd->add_option("--silhouettes", a->silhouettes, "auto (masks if the scene has them) | masks | background")->capture_default_str();
  cmd->add_option("--max-frames", a->max_frames, "Most informative frames used")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--samples", a->samples, "Contour samples per view and frame")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--rounds", a->rounds, "Rim-point search + solve rounds")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--threads", a->threads, "Ceres threads")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--json", a->json, "Print calibrate.json instead of a table");
  cmd->callback([a] {
    obscura::calibration::CalibrateOptions o;
    o.out_cameras = a->out;
    o.fixed_names = SplitNames(a->fix);
    o.refine.mode = obscura::calibration::ParseRefineMode(a->refine);
    o.refine.rounds = a->rounds;
    o.refine.threads = a->threads;
    o.silhouettes.source = obscura::calibration::ParseSilhouetteSource(a->silhouettes);
    o.silhouettes.max_frames = a->max_frames;
    o.silhouettes.samples.max_samples_per_view = a->samples;
    o.refine.samples = o.silhouettes.samples;
    if (!a->frames.empty()) {
      o.silhouettes.frames = obscura::ParseFrameRange(a->frames);
      obscura::ValidateFrameRange(obscura::LoadScene(a->scene, {false}), o.silhouettes.frames);
    }
    const auto summary = obscura::calibration::CalibrateScene(a->scene, o);
    if (a->json) std::cout << summary.report.dump(2) << "\n";
    else PrintText(summary.report);
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupCalibrate);
