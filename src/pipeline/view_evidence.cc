// SPDX-License-Identifier: Apache-2.0
/// @file view_evidence.cc
/// @brief Evidence maps from masks or from background subtraction (see view_evidence.h).
#include "view_evidence.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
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
  // Adaptive fusion with given masks: the same fusion rule as background subtraction, with the
  // masks' per-view sensor rates and per-region miss probabilities estimated from the masks.
  const bool adaptive = options_.estimate_view_miss && options_.sensor.fusion == ViewFusion::kRobust;
  mask_p_detect_.assign(n, options_.sensor.p_detect);
  if (use_masks_ && adaptive) EstimateViewMissFromScene(scene, known_occlusion);
  if (use_masks_ && !need_background) return;
  if (!scene.background)
    throw InputError(scene.scene_file.string() +
                     (use_masks_ ? ": no 'background' given: background likelihoods log L_0 need it"
                                 : ": no 'masks' used and no 'background' given: silhouettes need one of them"));
  backgrounds_ = LearnOrLoadBackgroundModels(scene, models_dir, appearance);
  objects_ = LearnOrLoadObjectModels(scene, models_dir, appearance);
  for (size_t c = 0; c < n; ++c)
    for (const auto& object : objects_) per_view_[c].push_back(&object.at(c));
  if (!use_masks_ && adaptive) EstimateViewMissFromScene(scene, known_occlusion);
}

void ViewEvidence::EstimateViewMissFromScene(const Scene& scene, const std::vector<ViewOcclusion>& known_occlusion) {
  // Sample frames evenly over the scene's frame_range (not the run's range, so that split runs
  // and --resume use the same ε), independent-form evidence of every view (view_miss_estimation.h).
  const int n_views = static_cast<int>(scene.cameras.size());
  const FrameRange range = scene.frame_range;
  const int k = std::min(options_.view_miss_sample_frames, range.Count());
  FrameSource frames(scene, use_masks_ ? *scene.masks : scene.frames, use_masks_ ? "masks" : "frames",
                     use_masks_ ? FrameSource::Kind::kMask : FrameSource::Kind::kColor);
  ForegroundEvidenceOptions independent = options_;
  independent.sensor.fusion = ViewFusion::kIndependent;
  std::vector<std::vector<cv::Mat>> evidence(k, std::vector<cv::Mat>(n_views));
  std::vector<int> sample_frames;
  for (int s = 0; s < k; ++s) {
    const int f = range.first + static_cast<int>((s + 0.5) * range.Count() / k);
    sample_frames.push_back(f);
    for (int c = 0; c < n_views; ++c)
      evidence[s][c] = use_masks_ ? EvidenceFromMask(frames.Read(c, f), independent.sensor)
                                  : ComputeForegroundEvidence(frames.Read(c, f), backgrounds_.at(c), independent,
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
  // The masks' per-view sensor (method part A): a mask that often marks pixels the fused hull leaves
  // free (false alarms, P_fa) is a weaker sensor, d(S = k) = 1 - P_fa instead of P_d; never
  // stronger than P_d. Its misses (P_d below 1, occluders) are the per-region ε above.
  std::string rates;
  for (int c = 0; c < n_views; ++c) {
    const ViewPixelAgreement& a = view_miss_->agreement.at(c);
    if (use_masks_ && a.pixels > 0)
      mask_p_detect_[c] = std::clamp(1.0 - a.FalseAlarmRate(), kMinMaskDetect, options_.sensor.p_detect);
    rates += " " + scene.cameras[c].name + "=" + std::to_string(a.DetectionRate()).substr(0, 5) + "/" +
             std::to_string(a.FalseAlarmRate()).substr(0, 6);
  }
  spdlog::info("silhouette sensor per view (P_d / P_fa against the fused hull):{}", rates);
  std::string scores;
  for (double v : view_miss_->scale_scores) scores += " " + std::to_string(v).substr(0, 5);
  spdlog::info("view miss estimate from {} frames ({} sample voxels, {} EM iterations, known occluders in {} views): "
               "scale {} (reprojection IoU per scale:{}), eps per view:{}",
               k, view_miss_->sample_voxels, view_miss_->iterations, known_views, view_miss_->scale, scores, per_view);
}

cv::Mat ViewEvidence::MaskEvidence(int camera_index, const cv::Mat& mask) const {
  if (!view_miss_) return EvidenceFromMask(mask, options_.sensor);
  SilhouetteSensorOptions sensor = options_.sensor;
  sensor.fusion = ViewFusion::kIndependent;
  sensor.p_detect = mask_p_detect_.at(camera_index);
  return RobustEvidenceWithViewMiss(EvidenceFromMask(mask, sensor), view_miss_pixels_.at(camera_index), sensor.p_detect);
}

void ViewEvidence::ExplainKnownOcclusion(int camera_index, const ViewOcclusion& occlusion, cv::Mat* evidence) const {
  if (!view_miss_ || occlusion.Empty()) return;
  const double pd = use_masks_ ? mask_p_detect_.at(camera_index) : options_.sensor.p_detect;
  const double c = std::log(pd / (1.0 - pd));
  const double base = view_miss_->p_view_miss.at(camera_index);  // the view's overall rate
  const cv::Mat& eps = view_miss_pixels_.at(camera_index);
  cv::parallel_for_(cv::Range(0, evidence->rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* p_front = occlusion.p_front.ptr<float>(y);
      const float* e_pix = eps.ptr<float>(y);
      float* r = evidence->ptr<float>(y);
      for (int x = 0; x < evidence->cols; ++x) {
        if (!(p_front[x] >= kHiddenViewMinPFront) || !(e_pix[x] > base)) continue;
        // Undo the region's ε (IndependentEvidenceWithViewMiss), apply the view's overall one.
        const double e = e_pix[x];
        const double v = (std::exp(static_cast<double>(r[x])) - e) / (1.0 - e);  // e^{E - c}
        const double ec = v > 0 ? std::exp(std::clamp(std::log(v) + c, -c, c) - c) : std::exp(-2.0 * c);
        r[x] = static_cast<float>(std::log(base + (1.0 - base) * ec));
      }
    }
  });
}

cv::Mat ViewEvidence::IndependentEvidence(int camera_index, const cv::Mat& evidence) const {
  if (view_miss_)
    return IndependentEvidenceWithViewMiss(evidence, view_miss_pixels_.at(camera_index),
                                           use_masks_ ? mask_p_detect_.at(camera_index) : options_.sensor.p_detect);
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
  if (use_masks_) return MaskEvidence(camera_index, input);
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
  if (use_masks_) return MaskEvidence(camera_index, input);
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
