// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.cc
/// @brief Evidence maps from masks or from background subtraction (see view_evidence.h).
#include "view_evidence.h"

#include "obscura/core/error.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

ViewEvidence::ViewEvidence(const Scene& scene, bool use_masks, const fs::path& models_dir,
                           const ForegroundEvidenceOptions& evidence, const AppearanceStoreOptions& appearance)
    : use_masks_(use_masks), options_(evidence) {
  const size_t n = scene.cameras.size();
  gains_.resize(n);
  per_view_.resize(n);
  if (use_masks_) return;
  if (!scene.background)
    throw InputError(scene.scene_file.string() +
                     ": no 'masks' used and no 'background' given: silhouettes need one of them");
  backgrounds_ = LearnOrLoadBackgroundModels(scene, models_dir, appearance);
  objects_ = LearnOrLoadObjectModels(scene, models_dir, appearance);
  for (size_t c = 0; c < n; ++c)
    for (const auto& object : objects_) per_view_[c].push_back(&object.at(c));
}

cv::Mat ViewEvidence::Compute(int camera_index, const cv::Mat& input) {
  if (use_masks_) return EvidenceFromMask(input, options_.sensor);
  ForegroundEvidenceResult r =
      ComputeForegroundEvidence(input, backgrounds_.at(camera_index), options_, per_view_.at(camera_index));
  std::lock_guard<std::mutex> lock(mutex_);
  GainStats& g = gains_.at(camera_index);
  ++g.frames;
  if (r.compensation.valid) {
    ++g.frames_valid;
    for (int k = 0; k < 3; ++k) {
      g.gain_min[k] = std::min(g.gain_min[k], r.compensation.gain_bgr[k]);
      g.gain_max[k] = std::max(g.gain_max[k], r.compensation.gain_bgr[k]);
    }
  }
  return r.evidence;
}

}  // namespace obscura::pipeline_internal
