// SPDX-License-Identifier: Apache-2.0
/// @file scene.h
/// @brief scene.yaml: what to reconstruct and where the inputs are (shared/spec/dataset-format.md).
///
/// LoadScene validates everything it can before any work starts: every key is known, every value
/// has the right type and range, the calibration is valid and names every listed camera, and the
/// first frame of each camera exists and has the calibrated image size. Errors are InputError
/// and name the file and the key. Defaults are documented in config/scene.defaults.yaml and
/// docs/scene.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura {

/// An inclusive range of frame numbers.
struct FrameRange {
  int first = 0;
  int last = -1;
  int Count() const { return last >= first ? last - first + 1 : 0; }
};

/// A known object with offline appearance data (appearance/<label>/<camera>/*.png + *.mask.png).
struct SceneObject {
  int label = 0;
  std::filesystem::path appearance_dir;  // absolute
};

struct Scene {
  std::filesystem::path scene_file;  // absolute path of scene.yaml
  std::filesystem::path root_dir;    // folder of scene.yaml; relative paths resolve against it
  std::string name;
  std::filesystem::path calibration_file;  // absolute
  std::vector<Camera> cameras;             // in the order of the `cameras` key
  std::string frames;                      // pattern with {camera} and {frame[:0Nd]}, or a video per camera
  std::optional<std::string> background;   // same form as frames
  std::optional<std::string> masks;        // 8-bit silhouettes, 0..255 = probability
  FrameRange frame_range;
  std::optional<FrameRange> background_range;
  double fps = 10.0;
  double ground_z = 0.0;
  VolumeSpec volume;
  std::vector<SceneObject> objects;

  int CameraIndex(const std::string& camera_name) const;  // -1 if absent
  double TimeOfFrame(int frame) const { return frame / fps; }
};

/// Options for LoadScene.
struct SceneLoadOptions {
  /// Open the first frame of every camera and check its size against the calibration.
  bool check_images = true;
};

/// Parses and validates scene.yaml. Throws InputError naming the file and key on any problem.
Scene LoadScene(const std::filesystem::path& scene_file, const SceneLoadOptions& options = {});

}  // namespace obscura
