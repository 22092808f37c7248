// SPDX-License-Identifier: Apache-2.0
/// @file gt_masks.h
/// @brief `obscura gt-masks`: the true silhouettes of a synthetic dataset as given masks, and the
///        "ceiling" scene that reconstructs from them (the visual hull of the true silhouettes,
///        the reference that issue #4 compares background subtraction against).
///
/// Input: `gt/silhouettes/<camera>/NNNNNN.png` (shared/spec/dataset-format.md: 8-bit, front-most
/// object label per pixel, static occluders ignored, 0 = background). Output: for every camera
/// of scene.yaml and every frame of its frame_range, a 0/255 mask (255 where the label is > 0)
/// at `<out_dir>/<camera>/NNNNNN.png` (default out_dir `<dataset>/gt_masks`), and
/// `<dataset>/scene_ceiling.yaml`: scene.yaml verbatim (comments included) with its top-level
/// `masks:` key replaced, or added, to point at the new masks (relative to the dataset when
/// out_dir is inside it, absolute otherwise). The new scene is validated with LoadScene before
/// the call returns. Every file is written atomically; frames are converted in parallel.
#pragma once

#include <filesystem>
#include <string>

namespace obscura {

struct GtMasksOptions {
  /// Where the masks go; empty: `<dataset>/gt_masks`.
  std::filesystem::path out_dir;
  /// Name of the scene file written next to scene.yaml.
  std::string ceiling_scene_name = "scene_ceiling.yaml";
  /// Convert the true *visible* masks (gt/masks, labels of what each camera sees, static occluders
  /// included) instead of the true silhouettes: what a perfect segmentation of the images gives.
  /// Defaults then: out_dir `<dataset>/gt_visible_masks`, scene `scene_visible.yaml` (when
  /// ceiling_scene_name is left at its default).
  bool visible = false;
  /// Draw a progress bar (core/progress.h).
  bool progress = true;
  bool Check(std::string* error) const;
};

struct GtMasksSummary {
  std::string message = "WriteGtMasks was not called.";
  int cameras = 0;
  int frames = 0;
  long masks_written = 0;
  /// Mean fraction of mask pixels that are foreground (a sanity figure: 0 means no person).
  double mean_foreground_fraction = 0;
  std::filesystem::path masks_dir;      ///< absolute
  std::filesystem::path ceiling_scene;  ///< absolute
  double total_s = 0;
};

/// Converts the dataset's true silhouettes. `dataset` is the dataset folder or its scene.yaml.
/// Throws InputError naming the file, camera and frame when scene.yaml is invalid, gt/silhouettes
/// is missing (not a synthetic dataset), or a silhouette is missing, unreadable, not 8-bit
/// single-channel, or not of the camera's image size.
GtMasksSummary WriteGtMasks(const std::filesystem::path& dataset, const GtMasksOptions& options = {});

/// The text of the ceiling scene: `scene_yaml` with its top-level `masks:` line replaced by (or,
/// if it has none, followed by) `masks: "<masks_pattern>"`.
std::string CeilingSceneYaml(const std::string& scene_yaml, const std::string& masks_pattern,
                             const std::string& comment = "true silhouettes (the visual-hull ceiling)");

}  // namespace obscura
