// SPDX-License-Identifier: Apache-2.0
/// @file gt_masks.cc
/// @brief True silhouettes -> 0/255 masks and the ceiling scene (see gt_masks.h).
#include "obscura/synth/gt_masks.h"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/core/progress.h"
#include "obscura/core/scene.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

std::string FrameFile(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d.png", frame);
  return buf;
}

std::string YamlDoubleQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// `path` relative to `base` if it lies inside it, else absolute (both made absolute first).
std::string PathForScene(const fs::path& path, const fs::path& base) {
  const fs::path p = fs::weakly_canonical(fs::absolute(path)), b = fs::weakly_canonical(fs::absolute(base));
  const fs::path rel = p.lexically_relative(b);
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return p.generic_string();
}

}  // namespace

bool GtMasksOptions::Check(std::string* error) const {
  if (ceiling_scene_name.empty() || fs::path(ceiling_scene_name).has_parent_path()) {
    *error = "ceiling_scene_name must be a plain file name, got '" + ceiling_scene_name + "'";
    return false;
  }
  if (ceiling_scene_name == "scene.yaml") {  // also with `visible`
    *error = "ceiling_scene_name must not overwrite scene.yaml";
    return false;
  }
  return true;
}

std::string CeilingSceneYaml(const std::string& scene_yaml, const std::string& masks_pattern,
                             const std::string& comment) {
  const std::string masks_line = "masks: " + YamlDoubleQuoted(masks_pattern) + "  # gt-masks: " + comment;
  std::istringstream in(scene_yaml);
  std::ostringstream out;
  std::string line;
  bool replaced = false, skipping = false;
  while (std::getline(in, line)) {
    if (skipping) {
      // Continuation lines of a multi-line `masks:` value are indented.
      if (!line.empty() && (line[0] == ' ' || line[0] == '\t')) continue;
      skipping = false;
    }
    if (line.rfind("masks:", 0) == 0) {
      out << masks_line << "\n";
      replaced = skipping = true;
      continue;
    }
    out << line << "\n";
  }
  if (!replaced) out << masks_line << "\n";
  return out.str();
}

GtMasksSummary WriteGtMasks(const fs::path& dataset, const GtMasksOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckOptions(options, "gt-masks");
  const fs::path scene_file = fs::is_directory(dataset) ? dataset / "scene.yaml" : dataset;
  SceneLoadOptions load;
  load.check_images = false;
  const Scene scene = LoadScene(scene_file, load);
  // The true silhouettes (occluders ignored), or with `visible` the visible labels (gt/masks).
  const fs::path silhouettes = scene.root_dir / "gt" / (options.visible ? "masks" : "silhouettes");
  if (!fs::is_directory(silhouettes))
    throw InputError(silhouettes.string() + ": no true silhouettes (gt/" + silhouettes.filename().string() +
                     "/<camera>/NNNNNN.png); "
                     "gt-masks needs a dataset with ground truth, such as one from `obscura synth`");
  for (const Camera& cam : scene.cameras)
    if (!fs::is_directory(silhouettes / cam.name))
      throw InputError((silhouettes / cam.name).string() + ": missing, camera " + cam.name + " has no true silhouettes");

  GtMasksSummary summary;
  summary.masks_dir = fs::absolute(!options.out_dir.empty() ? options.out_dir
                                   : scene.root_dir / (options.visible ? "gt_visible_masks" : "gt_masks"));
  summary.cameras = static_cast<int>(scene.cameras.size());
  summary.frames = scene.frame_range.Count();
  const long total = static_cast<long>(summary.cameras) * summary.frames;
  spdlog::info("gt-masks: {} cameras x {} frames from {} to {}", summary.cameras, summary.frames,
               silhouettes.string(), summary.masks_dir.string());
  for (const Camera& cam : scene.cameras) fs::create_directories(summary.masks_dir / cam.name);

  std::unique_ptr<ProgressBar> bar;
  if (options.progress) bar = std::make_unique<ProgressBar>("gt-masks", total);
  std::atomic<long> written{0};
  std::mutex sum_mutex;
  double fg_sum = 0;
  tbb::parallel_for(long(0), total, [&](long n) {
    const Camera& cam = scene.cameras[static_cast<size_t>(n / summary.frames)];
    const int frame = scene.frame_range.first + static_cast<int>(n % summary.frames);
    const fs::path src = silhouettes / cam.name / FrameFile(frame);
    if (!fs::exists(src))
      throw InputError(src.string() + ": missing true silhouette of camera " + cam.name + ", frame " +
                       std::to_string(frame));
    const cv::Mat labels = cv::imread(src.string(), cv::IMREAD_UNCHANGED);
    if (labels.empty()) throw InputError(src.string() + ": unreadable image (camera " + cam.name + ", frame " +
                                         std::to_string(frame) + ")");
    if (labels.type() != CV_8UC1)
      throw InputError(src.string() + ": a true silhouette must be an 8-bit single-channel label image");
    if (labels.cols != cam.image_width || labels.rows != cam.image_height)
      throw InputError(src.string() + ": " + std::to_string(labels.cols) + "x" + std::to_string(labels.rows) +
                       ", but camera " + cam.name + " is " + std::to_string(cam.image_width) + "x" +
                       std::to_string(cam.image_height));
    const cv::Mat mask = labels > 0;  // 255 where any object is the front-most (occluders ignored)
    const fs::path dst = summary.masks_dir / cam.name / FrameFile(frame);
    WriteImageAtomically(dst, mask);
    {
      std::lock_guard<std::mutex> lock(sum_mutex);
      fg_sum += static_cast<double>(cv::countNonZero(mask)) / mask.total();
    }
    ++written;
    if (bar) bar->Tick();
  });
  if (bar) bar->Finish();
  summary.masks_written = written;
  summary.mean_foreground_fraction = total > 0 ? fg_sum / total : 0;

  // The ceiling scene: scene.yaml with `masks:` pointing at the new masks.
  std::ifstream in(scene.scene_file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string pattern = PathForScene(summary.masks_dir, scene.root_dir) + "/{camera}/{frame:06d}.png";
  const bool default_name = options.ceiling_scene_name == GtMasksOptions().ceiling_scene_name;
  summary.ceiling_scene = scene.root_dir / (options.visible && default_name ? "scene_visible.yaml" : options.ceiling_scene_name);
  WriteTextFileAtomically(summary.ceiling_scene,
                          CeilingSceneYaml(text.str(), pattern,
                                           options.visible ? "true visible masks (a perfect segmentation of the images)"
                                                           : "true silhouettes (the visual-hull ceiling)"));
  LoadScene(summary.ceiling_scene);  // validates it, first masks included; throws InputError
  summary.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.message = "wrote " + std::to_string(summary.masks_written) + " masks to " + summary.masks_dir.string() +
                    " and " + summary.ceiling_scene.string();
  return summary;
}

}  // namespace obscura
