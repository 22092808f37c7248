// SPDX-License-Identifier: Apache-2.0
/// @file appearance_store.h
/// @brief Learn-or-load of a scene's appearance models, so that later runs reuse saved models.
///
/// Layout under `cache_dir` (any folder, e.g. <out>/models):
///   background/<camera>.yml (+ .mean.tiff, .variance.tiff)   BackgroundModel of each camera
///   objects/<label>/<camera>.yml.gz     ColorGmm of each known object (Scene::objects) and view
/// A saved model is reused only if it matches what would be learned now: camera name and image
/// size, and for backgrounds the scene's `background` pattern, background_range, frame stride and
/// variance floor; for object models the appearance folder, its image list and the GMM options.
/// Anything else (missing, unreadable, stale) is relearned and overwritten, with one info line
/// saying why. Learning logs progress (ProgressBar).
#pragma once

#include <filesystem>
#include <vector>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/color_gmm.h"
#include "obscura/core/scene.h"

namespace obscura {

struct AppearanceStoreOptions {
  BackgroundModelOptions background;
  ColorGmmOptions gmm;
  /// false: always learn (and overwrite the cache).
  bool reuse = true;
  /// Evaluate the likelihood maps only on each camera's footprint of the scene volume
  /// (pixel_footprint.h): the hull and every consumer of voxel projections read nothing else.
  /// Outside it the maps say "background" (docs/appearance.md, "Footprint of the volume").
  bool skip_outside_volume = true;
  bool Check(std::string* error) const;
};

/// The path of camera `camera`'s background model in `cache_dir`.
std::filesystem::path BackgroundModelPath(const std::filesystem::path& cache_dir,
                                          const std::string& camera);
/// The path of object `label`'s colour model for `camera` in `cache_dir`.
std::filesystem::path ObjectModelPath(const std::filesystem::path& cache_dir, int label,
                                      const std::string& camera);

/// One background model per scene camera (in scene order), each with its camera's footprint of
/// scene.volume if `skip_outside_volume`. Throws InputError if the scene has no
/// `background` stream, or on unreadable frames. An empty cache_dir learns without saving.
std::vector<BackgroundModel> LearnOrLoadBackgroundModels(const Scene& scene,
                                                         const std::filesystem::path& cache_dir,
                                                         const AppearanceStoreOptions& options);

/// models[o][c]: colour model of Scene::objects[o] in camera c, trained from
/// <appearance_dir>/<camera>/. Empty if the scene lists no objects. A view with too few object
/// pixels (TooFewSamplesError) gets an empty model (a warning; it contributes nothing there);
/// a missing folder, image or mask is an InputError.
std::vector<std::vector<ColorGmm>> LearnOrLoadObjectModels(const Scene& scene,
                                                           const std::filesystem::path& cache_dir,
                                                           const AppearanceStoreOptions& options);

}  // namespace obscura
