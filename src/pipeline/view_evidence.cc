// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.cc
/// @brief Evidence maps from masks or from background subtraction (see view_evidence.h).
#include "view_evidence.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "obscura/appearance/pixel_likelihoods.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

ViewEvidence::ViewEvidence(const Scene& scene, bool use_masks, const fs::path& models_dir,
                           const ForegroundEvidenceOptions& evidence, const AppearanceStoreOptions& appearance,
                           bool need_background, const std::vector<ViewOcclusion>& known_occlusion)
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
  if (!use_masks_ && options_.estimate_view_miss && options_.sensor.fusion == ViewFusion::kRobust)
    EstimateViewMissFromScene(scene, known_occlusion);
}

void ViewEvidence::EstimateViewMissFromScene(const Scene& scene, const std::vector<ViewOcclusion>& known_occlusion) {
  // Sample frames evenly over the scene's frame_range (not the run's range, so that split runs
  // and --resume use the same ε), independent-form evidence of every view (view_miss_estimation.h).
  const int n_views = static_cast<int>(scene.cameras.size());
  const FrameRange range = scene.frame_range;
  const int k = std::min(options_.view_miss_sample_frames, range.Count());
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  ForegroundEvidenceOptions independent = options_;
  independent.sensor.fusion = ViewFusion::kIndependent;
  std::vector<std::vector<cv::Mat>> evidence(k, std::vector<cv::Mat>(n_views));
  std::vector<int> sample_frames;
  for (int s = 0; s < k; ++s) {
    const int f = range.first + static_cast<int>((s + 0.5) * range.Count() / k);
    sample_frames.push_back(f);
    for (int c = 0; c < n_views; ++c)
      evidence[s][c] = ComputeForegroundEvidence(frames.Read(c, f), backgrounds_.at(c), independent,
                                                 per_view_.at(c)).evidence;
  }
  // Misses that the known occluders explain are not misses of the view (view_miss_estimation.h).
  std::vector<KnownOcclusionMaps> known;
  int known_views = 0;
  for (const ViewOcclusion& o : known_occlusion) {
    known.push_back({o.front_depth_m, o.p_front});
    known_views += o.Empty() ? 0 : 1;
  }
  if (known_views == 0) known.clear();
  view_miss_ = EstimateViewMiss(scene.cameras, scene.volume, evidence, options_.sensor, options_.view_miss, known);
  view_miss_pixels_.resize(n_views);
  std::string per_view;
  for (int c = 0; c < n_views; ++c) {
    view_miss_pixels_[c] = ViewMissPixelMap(view_miss_->p_view_miss_cells[c], view_miss_->cell_size_px,
                                            cv::Size(scene.cameras[c].image_width, scene.cameras[c].image_height));
    per_view += " " + scene.cameras[c].name + "=" + std::to_string(view_miss_->p_view_miss[c]).substr(0, 5);
  }
  std::string scores;
  for (double v : view_miss_->scale_scores) scores += " " + std::to_string(v).substr(0, 5);
  spdlog::info("view miss estimate from {} frames ({} sample voxels, {} EM iterations, known occluders in {} views): "
               "scale {} (reprojection IoU per scale:{}), eps per view:{}",
               k, view_miss_->sample_voxels, view_miss_->iterations, known_views, view_miss_->scale, scores, per_view);
}

cv::Mat ViewEvidence::IndependentEvidence(int camera_index, const cv::Mat& evidence) const {
  if (view_miss_)
    return IndependentEvidenceWithViewMiss(evidence, view_miss_pixels_.at(camera_index), options_.sensor.p_detect);
  if (options_.sensor.fusion == ViewFusion::kIndependent) return evidence;
  cv::Mat out(evidence.size(), CV_32FC1);
  for (int r = 0; r < evidence.rows; ++r) {
    const float* in = evidence.ptr<float>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < evidence.cols; ++c) o[c] = static_cast<float>(options_.sensor.IndependentEvidence(in[c]));
  }
  return out;
}

cv::Mat ViewEvidence::Compute(int camera_index, const cv::Mat& input) {
  if (use_masks_) return EvidenceFromMask(input, options_.sensor);
  // Adaptive fusion: the robust evidence under the estimated per-pixel ε, in one pass.
  ForegroundEvidenceResult r =
      view_miss_ ? ComputeForegroundEvidence(input, backgrounds_.at(camera_index), options_, per_view_.at(camera_index),
                                             view_miss_pixels_.at(camera_index))
                 : ComputeForegroundEvidence(input, backgrounds_.at(camera_index), options_, per_view_.at(camera_index));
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
  if (view_miss_)
    return ForegroundEvidence(l, options_.sensor.p_detect, options_.uniform_weight, view_miss_pixels_.at(camera_index));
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
