// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.cc
/// @brief Evidence maps from masks or from background subtraction (see view_evidence.h).
#include "view_evidence.h"

#include <stdexcept>

#include "obscura/appearance/pixel_likelihoods.h"
#include "obscura/core/error.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

ViewEvidence::ViewEvidence(const Scene& scene, bool use_masks, const fs::path& models_dir,
                           const ForegroundEvidenceOptions& evidence, const AppearanceStoreOptions& appearance,
                           bool need_background)
    : use_masks_(use_masks), options_(evidence) {
  const size_t n = scene.cameras.size();
  gains_.resize(n);
  per_view_.resize(n);
  if (use_masks_ && !need_background) return;
  if (!scene.background)
    throw InputError(scene.scene_file.string() +
                     (use_masks_ ? ": no 'background' given: background likelihoods log L_0 need it"
                                 : ": no 'masks' used and no 'background' given: silhouettes need one of them"));
  backgrounds_ = LearnOrLoadBackgroundModels(scene, models_dir, appearance);
  objects_ = LearnOrLoadObjectModels(scene, models_dir, appearance);
  for (size_t c = 0; c < n; ++c)
    for (const auto& object : objects_) per_view_[c].push_back(&object.at(c));
}

cv::Mat ViewEvidence::Compute(int camera_index, const cv::Mat& input) {
  if (use_masks_) return EvidenceFromMask(input, options_.sensor);
  ForegroundEvidenceResult r =
      ComputeForegroundEvidence(input, backgrounds_.at(camera_index), options_, per_view_.at(camera_index));
  CountGain(camera_index, r.compensation);
  return r.evidence;
}

cv::Mat ViewEvidence::ComputeWithBackground(int camera_index, const cv::Mat& input, const cv::Mat& bgr,
                                            cv::Mat* log_background) {
  if (backgrounds_.empty())
    throw std::logic_error("ViewEvidence::ComputeWithBackground: no background models loaded");
  // One likelihood pass gives both log L_0 (multi-object stage) and, on the background path, the
  // evidence (the same maps ComputeForegroundEvidence computes).
  PixelLikelihoods l = ComputePixelLikelihoods(bgr, backgrounds_.at(camera_index),
                                               use_masks_ ? std::vector<const ColorGmm*>{}
                                                          : per_view_.at(camera_index),
                                               options_.Likelihood());
  *log_background = l.log_background;
  if (use_masks_) return EvidenceFromMask(input, options_.sensor);
  CountGain(camera_index, l.compensation);
  return ForegroundEvidence(l, options_.sensor, options_.uniform_weight);
}

void ViewEvidence::CountGain(int camera_index, const ColorCompensation& compensation) {
  std::lock_guard<std::mutex> lock(mutex_);
  GainStats& g = gains_.at(camera_index);
  ++g.frames;
  if (compensation.valid) {
    ++g.frames_valid;
    for (int k = 0; k < 3; ++k) {
      g.gain_min[k] = std::min(g.gain_min[k], compensation.gain_bgr[k]);
      g.gain_max[k] = std::max(g.gain_max[k], compensation.gain_bgr[k]);
    }
  }
}

}  // namespace obscura::pipeline_internal
