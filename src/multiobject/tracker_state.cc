// SPDX-License-Identifier: Apache-2.0
/// @file tracker_state.cc
/// @brief MultiObjectTracker::SaveState / LoadState: the state Algorithm 1 carries from frame to
///        frame (labels, colour models, priors, positions, discovery candidates).
#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <string>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/multiobject/multi_object_tracker.h"

namespace obscura::multiobject {

namespace {
constexpr const char* kStateFormat = "obscura-multiobject-tracker-state";
constexpr int kStateVersion = 1;

std::string ModelFile(int label, int view) {
  return "object_" + std::to_string(label) + "_view" + std::to_string(view) + ".yml.gz";
}
}  // namespace

void MultiObjectTracker::SaveState(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  const int n = static_cast<int>(cameras_.size());
  for (const Object& o : objects_)
    for (int i = 0; i < n; ++i)
      if (!o.models[i].Empty()) o.models[i].Save(dir / ModelFile(o.label, i));
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "format" << kStateFormat << "version" << kStateVersion;
  fs << "cameras" << "[";
  for (const Camera& c : cameras_) fs << c.name;
  fs << "]";
  fs << "objects" << "[";
  for (const Object& o : objects_) {
    fs << "{" << "label" << o.label << "localized" << static_cast<int>(o.prior.localized) << "x_m" << o.prior.xy_m.x()
       << "y_m" << o.prior.xy_m.y() << "last_x_m" << o.last_xyz.x() << "last_y_m" << o.last_xyz.y() << "last_z_m"
       << o.last_xyz.z() << "present" << static_cast<int>(o.present) << "models" << "[";
    for (int i = 0; i < n; ++i) fs << (o.models[i].Empty() ? std::string() : ModelFile(o.label, i));
    fs << "]" << "}";
  }
  fs << "]";
  fs << "candidates" << "[";
  for (const DiscoveryTracker::Candidate& c : discovery_.candidates()) {
    fs << "{" << "x_m" << c.xy_m.x() << "y_m" << c.xy_m.y() << "first_frame" << c.first_frame << "last_frame"
       << c.last_frame << "frames" << c.frames << "entered_at_boundary" << static_cast<int>(c.entered_at_boundary)
       << "max_volume_m3" << c.max_volume_m3 << "present_at_start" << static_cast<int>(c.present_at_start)
       << "consistent_steps" << c.consistent_steps << "view_pixels" << c.appearance.pixels << "view_mean_bgr"
       << "[";
    for (const Eigen::Vector3f& m : c.appearance.mean_bgr) fs << m.x() << m.y() << m.z();
    fs << "]" << "}";
  }
  fs << "]";
  // Issue 22: the start window's origin (a resumed run keeps its window).
  if (discovery_.run_start_frame()) fs << "run_start_frame" << *discovery_.run_start_frame();
  if (discovery_.last_label_frame()) fs << "last_label_frame" << *discovery_.last_label_frame();
  WriteTextFileAtomically(dir / "state.yml", fs.releaseAndGetString());
}

void MultiObjectTracker::LoadState(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "state.yml";
  const std::string where = "multiobject tracker state " + path.string();
  if (!std::filesystem::exists(path)) throw InputError(where + ": file not found");
  cv::FileStorage fs;
  try {
    fs.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(where + ": unreadable (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw InputError(where + ": unreadable");
  auto need = [&](const cv::FileNode& node, const std::string& key) {
    if (node.empty()) throw InputError(where + ": missing key '" + key + "'");
    return node;
  };
  if (static_cast<std::string>(need(fs["format"], "format")) != kStateFormat ||
      static_cast<int>(need(fs["version"], "version")) != kStateVersion)
    throw InputError(where + ": key 'format'/'version': not a version " + std::to_string(kStateVersion) + " " +
                     kStateFormat + " file");
  const cv::FileNode cams = need(fs["cameras"], "cameras");
  const int n = static_cast<int>(cameras_.size());
  if (!cams.isSeq() || static_cast<int>(cams.size()) != n)
    throw InputError(where + ": key 'cameras': " + std::to_string(cams.size()) + " cameras, this tracker has " +
                     std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (static_cast<std::string>(cams[i]) != cameras_[i].name)
      throw InputError(where + ": key 'cameras': camera " + std::to_string(i) + " is '" +
                       static_cast<std::string>(cams[i]) + "', expected '" + cameras_[i].name + "'");
  std::vector<Object> objects;
  const cv::FileNode objs = need(fs["objects"], "objects");
  for (const cv::FileNode& node : objs) {
    Object o;
    o.label = static_cast<int>(need(node["label"], "objects.label"));
    if (o.label <= 0) throw InputError(where + ": key 'objects.label': labels must be >= 1");
    for (const Object& other : objects)
      if (other.label == o.label) throw InputError(where + ": key 'objects.label': label " + std::to_string(o.label) + " twice");
    o.prior.localized = static_cast<int>(need(node["localized"], "objects.localized")) != 0;
    o.prior.xy_m = {static_cast<double>(need(node["x_m"], "objects.x_m")),
                    static_cast<double>(need(node["y_m"], "objects.y_m"))};
    o.last_xyz = {static_cast<double>(need(node["last_x_m"], "objects.last_x_m")),
                  static_cast<double>(need(node["last_y_m"], "objects.last_y_m")),
                  static_cast<double>(need(node["last_z_m"], "objects.last_z_m"))};
    o.present = static_cast<int>(need(node["present"], "objects.present")) != 0;
    const cv::FileNode models = need(node["models"], "objects.models");
    if (!models.isSeq() || static_cast<int>(models.size()) != n)
      throw InputError(where + ": key 'objects.models' of label " + std::to_string(o.label) + ": expected " +
                       std::to_string(n) + " entries");
    for (int i = 0; i < n; ++i) {
      const std::string file = static_cast<std::string>(models[i]);
      o.models.push_back(file.empty() ? ColorGmm() : ColorGmm::Load(dir / file, cameras_[i].name, o.label));
    }
    objects.push_back(std::move(o));
  }
  std::vector<DiscoveryTracker::Candidate> candidates;
  for (const cv::FileNode& node : need(fs["candidates"], "candidates")) {
    DiscoveryTracker::Candidate c;
    c.xy_m = {static_cast<double>(need(node["x_m"], "candidates.x_m")),
              static_cast<double>(need(node["y_m"], "candidates.y_m"))};
    c.first_frame = static_cast<int>(need(node["first_frame"], "candidates.first_frame"));
    c.last_frame = static_cast<int>(need(node["last_frame"], "candidates.last_frame"));
    c.frames = static_cast<int>(need(node["frames"], "candidates.frames"));
    c.entered_at_boundary = static_cast<int>(need(node["entered_at_boundary"], "candidates.entered_at_boundary")) != 0;
    // Added in session 5 (criterion 1 uses the track's largest volume); a state written before has
    // none: the candidate's volume history starts again from its next frame.
    const cv::FileNode max_volume = node["max_volume_m3"];
    c.max_volume_m3 = max_volume.empty() ? 0.0 : static_cast<double>(max_volume);
    // Added with issue 22 (the start window); a state written before has none: ordinary candidates.
    if (!node["present_at_start"].empty()) {
      c.present_at_start = static_cast<int>(node["present_at_start"]) != 0;
      c.consistent_steps = static_cast<int>(need(node["consistent_steps"], "candidates.consistent_steps"));
      need(node["view_pixels"], "candidates.view_pixels") >> c.appearance.pixels;
      std::vector<float> mean;
      need(node["view_mean_bgr"], "candidates.view_mean_bgr") >> mean;
      if (mean.size() != 3 * c.appearance.pixels.size())
        throw InputError(where + ": key 'candidates.view_mean_bgr': expected 3 values per entry of view_pixels");
      for (size_t i = 0; i < c.appearance.pixels.size(); ++i)
        c.appearance.mean_bgr.emplace_back(mean[3 * i], mean[3 * i + 1], mean[3 * i + 2]);
    }
    candidates.push_back(c);
  }
  // Without the key (a state from before issue 22, or from a run that never ran discovery): the
  // window is over, so a resumed run creates labels only at the boundary.
  const cv::FileNode start = fs["run_start_frame"], last_label = fs["last_label_frame"];
  objects_ = std::move(objects);
  discovery_.set_candidates(std::move(candidates));
  discovery_.set_run_start_frame(start.empty() ? std::optional<int>(std::numeric_limits<int>::min() / 2)
                                               : std::optional<int>(static_cast<int>(start)));
  discovery_.set_last_label_frame(last_label.empty() ? std::nullopt : std::optional<int>(static_cast<int>(last_label)));
}

}  // namespace obscura::multiobject
