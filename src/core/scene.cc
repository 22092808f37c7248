// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

// The keys of scene.yaml; anything else is an error (a typo must not be ignored).
const std::set<std::string> kSceneKeys = {"name",        "calibration",      "cameras",  "frames",
                                          "background",  "masks",            "frame_range",
                                          "background_range", "fps",          "ground_z", "volume",
                                          "voxel_size",  "objects"};

class Parser {
 public:
  explicit Parser(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file_.string() + ": key '" + key + "': " + what);
  }

  template <typename T>
  T As(const YAML::Node& node, const std::string& key, const char* expected) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, std::string("expected ") + expected);
    }
  }

  double Finite(const YAML::Node& node, const std::string& key) const {
    const double v = As<double>(node, key, "a number");
    if (!std::isfinite(v)) Fail(key, "expected a finite number");
    return v;
  }

  Eigen::Vector3d Vec3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) Fail(key, "expected a list of 3 numbers [x, y, z]");
    return {Finite(node[0], key), Finite(node[1], key), Finite(node[2], key)};
  }

  FrameRange Range(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 2) Fail(key, "expected [first, last] (inclusive integers)");
    FrameRange r{As<int>(node[0], key, "an integer"), As<int>(node[1], key, "an integer")};
    if (r.first < 0 || r.last < r.first) Fail(key, "expected 0 <= first <= last");
    return r;
  }

  std::string String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(key, "expected a string");
    return node.as<std::string>();
  }

 private:
  fs::path file_;
};

}  // namespace

int Scene::CameraIndex(const std::string& camera_name) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].name == camera_name) return static_cast<int>(i);
  return -1;
}

Scene LoadScene(const fs::path& scene_file_in, const SceneLoadOptions& options) {
  if (!fs::exists(scene_file_in)) throw InputError(scene_file_in.string() + ": scene file not found");
  const fs::path scene_file = fs::absolute(scene_file_in).lexically_normal();
  YAML::Node root;
  try {
    root = YAML::LoadFile(scene_file.string());
  } catch (const YAML::Exception& e) {
    throw InputError(scene_file.string() + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(scene_file.string() + ": expected a YAML map at the top level");
  Parser p(scene_file);
  std::set<std::string> given;  // yaml-cpp keeps the first of two equal keys silently
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) p.Fail("?", "expected a plain key");
    const std::string key = kv.first.as<std::string>();
    if (!kSceneKeys.count(key)) p.Fail(key, "unknown key (see docs/scene.md for the keys)");
    if (!given.insert(key).second) p.Fail(key, "given twice");
  }

  Scene s;
  s.scene_file = scene_file;
  s.root_dir = scene_file.parent_path();
  s.name = root["name"] ? p.String(root["name"], "name") : s.root_dir.filename().string();
  s.calibration_file = (s.root_dir / (root["calibration"] ? p.String(root["calibration"], "calibration")
                                                           : std::string("calib/cameras.yaml")))
                           .lexically_normal();
  const std::vector<Camera> calib = ReadCamerasOpenCv(s.calibration_file);
  if (root["cameras"]) {
    const YAML::Node list = root["cameras"];
    if (!list.IsSequence() || list.size() == 0) p.Fail("cameras", "expected a non-empty list of camera names");
    std::set<std::string> seen;
    for (const auto& n : list) {
      const std::string name = p.String(n, "cameras");
      if (!seen.insert(name).second) p.Fail("cameras", "camera '" + name + "' is listed twice");
      auto it = std::find_if(calib.begin(), calib.end(), [&](const Camera& c) { return c.name == name; });
      if (it == calib.end())
        p.Fail("cameras", "camera '" + name + "' is not in " + s.calibration_file.string());
      s.cameras.push_back(*it);
    }
  } else {
    s.cameras = calib;
  }

  s.frames = root["frames"] ? p.String(root["frames"], "frames") : "frames/{camera}/{frame:06d}.png";
  if (root["masks"]) s.masks = p.String(root["masks"], "masks");
  if (root["background"]) {
    s.background = p.String(root["background"], "background");
  } else if (fs::exists(s.root_dir / "background")) {
    s.background = "background/{camera}/{frame:06d}.png";
  }
  if (!s.background && !s.masks)
    p.Fail("background", "missing: a scene needs background frames unless 'masks' are given");
  if (root["fps"]) {
    s.fps = p.Finite(root["fps"], "fps");
    if (s.fps <= 0) p.Fail("fps", "expected a positive number");
  }
  if (root["ground_z"]) s.ground_z = p.Finite(root["ground_z"], "ground_z");

  if (!root["volume"]) p.Fail("volume", "missing: expected volume: {min: [x, y, z], max: [x, y, z]} in metres");
  const YAML::Node vol = root["volume"];
  if (!vol.IsMap()) p.Fail("volume", "expected a map with keys min and max");
  std::set<std::string> given_in_volume;
  for (const auto& kv : vol) {
    if (!kv.first.IsScalar()) p.Fail("volume", "expected plain keys min and max");
    const std::string key = kv.first.as<std::string>();
    if (key != "min" && key != "max") p.Fail("volume." + key, "unknown key (expected min, max)");
    if (!given_in_volume.insert(key).second) p.Fail("volume." + key, "given twice");
  }
  if (!vol["min"] || !vol["max"]) p.Fail("volume", "expected both min and max");
  s.volume.min_m = p.Vec3(vol["min"], "volume.min");
  s.volume.max_m = p.Vec3(vol["max"], "volume.max");
  if ((s.volume.max_m - s.volume.min_m).minCoeff() <= 0) p.Fail("volume", "expected max > min on every axis");
  if (root["voxel_size"]) {
    s.volume.voxel_size_m = p.Finite(root["voxel_size"], "voxel_size");
    if (s.volume.voxel_size_m <= 0) p.Fail("voxel_size", "expected a positive size in metres");
  }
  // The lattice indices are int (VolumeSpec::Dims): check each axis in double precision first.
  for (int a = 0; a < 3; ++a) {
    const double cells = (s.volume.max_m[a] - s.volume.min_m[a]) / s.volume.voxel_size_m;
    const double index = std::max(std::abs(s.volume.min_m[a]), std::abs(s.volume.max_m[a])) / s.volume.voxel_size_m;
    if (!(cells < (1 << 30) && index < (1 << 30)))
      p.Fail("voxel_size", std::to_string(s.volume.voxel_size_m) + " m gives " + std::to_string(cells) +
                               " voxels along axis " + std::string(1, "xyz"[a]) + " (at most 2^30 per axis): use a larger voxel_size");
  }
  if (s.volume.VoxelCount() <= 0) p.Fail("voxel_size", "the volume contains no voxel centre at this size");

  if (root["objects"]) {
    const YAML::Node list = root["objects"];
    if (!list.IsSequence()) p.Fail("objects", "expected a list of {label, appearance}");
    std::set<int> labels;
    for (const auto& n : list) {
      if (!n.IsMap()) p.Fail("objects", "expected a list of {label, appearance}");
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        if (key != "label" && key != "appearance") p.Fail("objects." + key, "unknown key (expected label, appearance)");
      }
      SceneObject o;
      if (!n["label"]) p.Fail("objects.label", "missing");
      o.label = p.As<int>(n["label"], "objects.label", "an integer label >= 1");
      if (o.label < 1) p.Fail("objects.label", "expected an integer label >= 1");
      if (!labels.insert(o.label).second) p.Fail("objects.label", "label " + std::to_string(o.label) + " is listed twice");
      const std::string dir = n["appearance"] ? p.String(n["appearance"], "objects.appearance")
                                              : "appearance/" + std::to_string(o.label);
      o.appearance_dir = (s.root_dir / dir).lexically_normal();
      if (!fs::is_directory(o.appearance_dir))
        p.Fail("objects.appearance", "folder " + o.appearance_dir.string() + " not found");
      s.objects.push_back(o);
    }
  }

  // Frame ranges: given, or every consecutive frame from 0 that the first camera has.
  FrameSource frames(s, s.frames, "frames", FrameSource::Kind::kColor);
  if (root["frame_range"]) {
    s.frame_range = p.Range(root["frame_range"], "frame_range");
  } else {
    const int n = frames.CountAvailable(0);
    if (n <= 0) p.Fail("frames", "no frame found at " + frames.PathOf(0, 0).string());
    s.frame_range = {0, n - 1};
  }
  if (s.background) {
    FrameSource bg(s, *s.background, "background", FrameSource::Kind::kColor);
    if (root["background_range"]) {
      s.background_range = p.Range(root["background_range"], "background_range");
    } else {
      const int n = bg.CountAvailable(0);
      if (n <= 0) p.Fail("background", "no background frame found at " + bg.PathOf(0, 0).string());
      s.background_range = FrameRange{0, n - 1};
    }
  } else if (root["background_range"]) {
    p.Fail("background_range", "given without 'background'");
  }

  if (options.check_images) {
    // Read() checks existence and image size against the calibration for us.
    for (size_t c = 0; c < s.cameras.size(); ++c) {
      frames.Read(static_cast<int>(c), s.frame_range.first);
      if (s.masks) FrameSource(s, *s.masks, "masks", FrameSource::Kind::kMask).Read(static_cast<int>(c), s.frame_range.first);
      if (s.background)
        FrameSource(s, *s.background, "background", FrameSource::Kind::kColor)
            .Read(static_cast<int>(c), s.background_range->first);
    }
  }
  return s;
}

}  // namespace obscura
