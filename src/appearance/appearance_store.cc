// SPDX-License-Identifier: Apache-2.0
/// @file appearance_store.cc
/// @brief Learn-or-load of background and object colour models with staleness checks.
#include "obscura/appearance/appearance_store.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <optional>

#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/options_error.h"
#include "obscura/core/progress.h"

namespace obscura {
namespace fs = std::filesystem;

bool AppearanceStoreOptions::Check(std::string* error) const {
  return background.Check(error) && gmm.Check(error);
}

fs::path BackgroundModelPath(const fs::path& cache_dir, const std::string& camera) {
  return cache_dir / "background" / (camera + ".yml");
}

fs::path ObjectModelPath(const fs::path& cache_dir, int label, const std::string& camera) {
  return cache_dir / "objects" / std::to_string(label) / (camera + ".yml.gz");
}

namespace {

// Why a saved background model cannot be reused, or nullopt if it can.
std::optional<std::string> BackgroundMismatch(const BackgroundModel& saved,
                                              const BackgroundModelSource& wanted,
                                              const BackgroundModelOptions& options) {
  const BackgroundModelSource& s = saved.Source();
  if (s.background_pattern != wanted.background_pattern)
    return "background pattern '" + s.background_pattern + "' != '" + wanted.background_pattern + "'";
  if (s.first_frame != wanted.first_frame || s.last_frame != wanted.last_frame)
    return "background range [" + std::to_string(s.first_frame) + ", " + std::to_string(s.last_frame) +
           "] != [" + std::to_string(wanted.first_frame) + ", " + std::to_string(wanted.last_frame) + "]";
  if (s.frame_stride != wanted.frame_stride)
    return "frame stride " + std::to_string(s.frame_stride) + " != " + std::to_string(wanted.frame_stride);
  if (std::abs(saved.VarianceFloor() - options.variance_floor) > 1e-9 * options.variance_floor)
    return "variance floor " + std::to_string(saved.VarianceFloor()) + " != " +
           std::to_string(options.variance_floor);
  return std::nullopt;
}

// Each model gets its camera's footprint of the scene volume (pixel_footprint.h), if enabled.
std::vector<BackgroundModel> WithVolumeFootprints(const Scene& scene, const AppearanceStoreOptions& options,
                                                  std::vector<BackgroundModel> models) {
  if (!options.skip_outside_volume) return models;
  std::string shares;
  for (size_t c = 0; c < models.size(); ++c) {
    const Camera& cam = scene.cameras[c];
    PixelFootprint footprint = VolumeFootprint(cam, scene.volume);
    const double share = static_cast<double>(footprint.PixelCount(models[c].Size())) / models[c].Size().area();
    char buf[32];
    std::snprintf(buf, sizeof(buf), "=%.2f", share);
    shares += " " + cam.name + buf;
    models[c].SetFootprint(std::move(footprint));
  }
  spdlog::info("likelihoods evaluated on the volume's footprint, image share per camera:{}", shares);
  return models;
}

}  // namespace

std::vector<BackgroundModel> LearnOrLoadBackgroundModels(const Scene& scene, const fs::path& cache_dir,
                                                         const AppearanceStoreOptions& options) {
  CheckOptions(options, "appearance store options");
  if (!scene.background || !scene.background_range)
    throw InputError(scene.scene_file.string() +
                     ": background: needed to learn background models (the scene has none)");
  const FrameRange range = *scene.background_range;
  const int n_cams = static_cast<int>(scene.cameras.size());
  std::vector<BackgroundModel> models(n_cams);
  std::vector<BackgroundModelSource> wanted(n_cams);
  std::vector<int> to_learn;
  for (int c = 0; c < n_cams; ++c) {
    const Camera& cam = scene.cameras[c];
    wanted[c] = {cam.name, *scene.background, range.first, range.last,
                 options.background.frame_stride};
    const fs::path path = cache_dir.empty() ? fs::path() : BackgroundModelPath(cache_dir, cam.name);
    if (options.reuse && !path.empty() && fs::exists(path)) {
      try {
        BackgroundModel saved =
            BackgroundModel::Load(path, cam.name, cv::Size(cam.image_width, cam.image_height));
        if (auto why = BackgroundMismatch(saved, wanted[c], options.background)) {
          spdlog::info("background model {}: stale ({}), relearning", path.string(), *why);
        } else {
          spdlog::info("background model of camera '{}': reusing {}", cam.name, path.string());
          models[c] = std::move(saved);
          continue;
        }
      } catch (const InputError& e) {
        spdlog::info("background model {}: cannot reuse ({}), relearning", path.string(), e.what());
      }
    }
    to_learn.push_back(c);
  }
  if (to_learn.empty()) return WithVolumeFootprints(scene, options, std::move(models));

  const int stride = options.background.frame_stride;
  const long frames_per_camera = range.Count() > 0 ? (range.Count() + stride - 1) / stride : 0;
  FrameSource source(scene, *scene.background, "background", FrameSource::Kind::kColor);
  ProgressBar progress("learning background models",
                       frames_per_camera * static_cast<long>(to_learn.size()));
  for (int c : to_learn) {
    models[c] = LearnBackgroundModel(
        [&](int frame) {
          cv::Mat img = source.Read(c, frame);
          progress.Tick();
          return img;
        },
        wanted[c], options.background);
    if (!cache_dir.empty()) models[c].Save(BackgroundModelPath(cache_dir, scene.cameras[c].name));
  }
  progress.Finish();
  spdlog::info("learned {} background model(s) from {} frame(s) each{}", to_learn.size(),
               frames_per_camera, cache_dir.empty() ? "" : ", saved under " + cache_dir.string());
  return WithVolumeFootprints(scene, options, std::move(models));
}

std::vector<std::vector<ColorGmm>> LearnOrLoadObjectModels(const Scene& scene, const fs::path& cache_dir,
                                                           const AppearanceStoreOptions& options) {
  CheckOptions(options, "appearance store options");
  std::vector<std::vector<ColorGmm>> models(scene.objects.size());
  if (scene.objects.empty()) return models;
  const std::string options_summary = SummarizeColorGmmOptions(options.gmm);
  ProgressBar progress("learning object colour models",
                       static_cast<long>(scene.objects.size() * scene.cameras.size()));
  int learned = 0, reused = 0, missing = 0;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    models[o].resize(scene.cameras.size());
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      const std::string& cam = scene.cameras[c].name;
      const fs::path dir = object.appearance_dir / cam;
      const fs::path path = cache_dir.empty() ? fs::path() : ObjectModelPath(cache_dir, object.label, cam);
      const std::string training_source = DescribeAppearanceDir(dir);
      bool done = false;
      if (options.reuse && !path.empty() && fs::exists(path)) {
        try {
          ColorGmm saved = ColorGmm::Load(path, cam, object.label);
          if (saved.Source().training_source != training_source) {
            spdlog::info("colour model {}: stale (appearance images changed), relearning", path.string());
          } else if (saved.Source().options_summary != options_summary) {
            spdlog::info("colour model {}: stale (options changed), relearning", path.string());
          } else {
            models[o][c] = std::move(saved);
            done = true;
            ++reused;
          }
        } catch (const InputError& e) {
          spdlog::info("colour model {}: cannot reuse ({}), relearning", path.string(), e.what());
        }
      }
      if (!done) {
        try {
          models[o][c] = ColorGmm::TrainFromAppearanceDir(dir, {cam, object.label, "", ""}, options.gmm);
          if (!path.empty()) models[o][c].Save(path);
          ++learned;
        } catch (const TooFewSamplesError& e) {
          // The object is (nearly) invisible in this view: no model, it contributes nothing here.
          spdlog::warn("{}; no colour model for this view", e.what());
          models[o][c] = ColorGmm();
          ++missing;
        }
      }
      progress.Tick();
    }
  }
  progress.Finish();
  spdlog::info("object colour models: {} learned, {} reused, {} views without enough pixels", learned,
               reused, missing);
  return models;
}

}  // namespace obscura
