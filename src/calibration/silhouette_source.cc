// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_source.cc
/// @brief Masks or thresholded background-subtraction evidence of a scene's frames.
#include "obscura/calibration/silhouette_source.h"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"

namespace obscura::calibration {

SilhouetteSource ParseSilhouetteSource(const std::string& text) {
  if (text == "auto") return SilhouetteSource::kAuto;
  if (text == "masks") return SilhouetteSource::kMasks;
  if (text == "background") return SilhouetteSource::kBackground;
  throw UsageError("--silhouettes: expected auto, masks or background, got '" + text + "'");
}

bool SilhouetteLoadOptions::Check(std::string* error) const {
  if (max_frames < 1) return *error = "max_frames must be >= 1", false;
  if (candidate_factor < 1) return *error = "candidate_factor must be >= 1", false;
  if (!(far_px >= 4)) return *error = "far_px must be >= 4", false;
  if (close_px < 0) return *error = "close_px must be >= 0", false;
  return samples.Check(error);
}

void MaskAndLevel(const cv::Mat& probability, cv::Mat* mask, cv::Mat* level) {
  *mask = probability > 127;
  probability.convertTo(*level, CV_32F, 1.0 / 255.0, -127.5 / 255.0);
}

FrameSilhouettes MakeFrameSilhouettes(int frame, const std::vector<cv::Mat>& masks, double far_px) {
  FrameSilhouettes out;
  out.frame = frame;
  for (const cv::Mat& m : masks) {
    cv::Mat mask, level;
    MaskAndLevel(m, &mask, &level);
    out.fields.emplace_back(mask, far_px, level);
  }
  return out;
}

namespace {

/// Blobs smaller than min_area_px (noise specks of background subtraction) are not silhouettes:
/// they would pull the epipolar tangents of eq. C4 (they are not sampled either).
void RemoveSmallBlobs(cv::Mat* probability, double min_area_px) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(*probability > 127, labels, stats, centroids, 8, CV_32S);
  std::vector<unsigned char> small(n, 0);
  bool any = false;
  for (int k = 1; k < n; ++k)
    if (stats.at<int>(k, cv::CC_STAT_AREA) < min_area_px) small[k] = 1, any = true;
  if (!any) return;
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    unsigned char* p = probability->ptr<unsigned char>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (small[l[c]]) p[c] = 0;
  }
}

struct Candidate {
  int frame = 0;
  std::vector<std::vector<unsigned char>> masks_png;  // 0..255 probabilities, kept compressed (80 frames x 9 views)
  std::vector<ContourSample> samples;

  std::vector<cv::Mat> Masks() const {
    std::vector<cv::Mat> out;
    for (const auto& png : masks_png) out.push_back(cv::imdecode(png, cv::IMREAD_GRAYSCALE));
    return out;
  }
};

}  // namespace

LoadedSilhouettes LoadSilhouettes(const Scene& scene, const SilhouetteLoadOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw UsageError("calibrate: " + error);
  const auto start = std::chrono::steady_clock::now();
  const FrameRange range = options.frames.Count() > 0 ? options.frames : scene.frame_range;
  if (range.Count() <= 0) throw InputError(scene.scene_file.string() + ": frame_range: no frames to calibrate on");
  const bool use_masks = options.source == SilhouetteSource::kMasks ||
                         (options.source == SilhouetteSource::kAuto && scene.masks.has_value());
  if (use_masks && !scene.masks) throw InputError(scene.scene_file.string() + ": masks: the scene has no masks");
  const int n_views = static_cast<int>(scene.cameras.size());

  std::vector<BackgroundModel> backgrounds;
  ForegroundEvidenceOptions evidence;  // the pipeline's defaults, independent fusion: log-odds
  if (!use_masks) {
    AppearanceStoreOptions appearance;
    appearance.skip_outside_volume = false;  // whole silhouettes, also of people at the volume's edge
    backgrounds = LearnOrLoadBackgroundModels(scene, options.models_dir, appearance);
  }
  FrameSource source(scene, use_masks ? *scene.masks : scene.frames, use_masks ? "masks" : "frames",
                     use_masks ? FrameSource::Kind::kMask : FrameSource::Kind::kColor);

  const int n_candidates = std::min(range.Count(), options.max_frames * options.candidate_factor);
  std::vector<Candidate> candidates(n_candidates);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * options.close_px + 1, 2 * options.close_px + 1));
  for (int k = 0; k < n_candidates; ++k) {
    Candidate& cand = candidates[k];
    cand.frame = range.first + static_cast<int>((k + 0.5) * range.Count() / n_candidates);
    std::vector<cv::Mat> masks(n_views);
    cand.masks_png.resize(n_views);
    std::vector<cv::Mat> inputs(n_views);
    for (int c = 0; c < n_views; ++c) inputs[c] = source.Read(c, cand.frame);  // readers are not shared across threads
    tbb::parallel_for(0, n_views, [&](int c) {
      const cv::Mat& input = inputs[c];
      // A 0..255 probability: the masks as given, or 255 sigmoid(log-odds) of the evidence.
      cv::Mat probability;
      if (use_masks) probability = input;
      else {
        const cv::Mat e = ComputeForegroundEvidence(input, backgrounds.at(c), evidence).evidence;
        cv::Mat sigmoid;
        cv::exp(-e, sigmoid);
        sigmoid = 255.0 / (1.0 + sigmoid);
        sigmoid.convertTo(probability, CV_8U);
        if (options.close_px > 0) {  // closing fills pin holes; what it adds is just inside
          cv::Mat mask = probability > 127, closed;
          cv::morphologyEx(mask, closed, cv::MORPH_CLOSE, kernel);
          probability.setTo(128, closed & ~mask);
        }
      }
      RemoveSmallBlobs(&probability, options.samples.min_blob_area_px);
      cv::imencode(".png", probability, cand.masks_png[c], {cv::IMWRITE_PNG_COMPRESSION, 1});
      masks[c] = probability;
    });
    // Samples are counted now (frame selection) and made for real on the kept frames.
    for (int c = 0; c < n_views; ++c) {
      cv::Mat mask, level;
      MaskAndLevel(masks[c], &mask, &level);
      const SilhouetteField field(mask, options.far_px, level);
      const auto s = SampleContours(mask, field, 0, c, options.samples);
      cand.samples.insert(cand.samples.end(), s.begin(), s.end());
    }
  }
  // The most informative frames: most contour samples away from the border, over all views.
  std::vector<int> order(n_candidates);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return candidates[a].samples.size() > candidates[b].samples.size(); });
  order.resize(std::min<int>(n_candidates, options.max_frames));
  std::sort(order.begin(), order.end());

  LoadedSilhouettes out;
  out.source = use_masks ? "masks" : "background";
  size_t best_samples = 0;
  for (int k : order) {
    Candidate& cand = candidates[k];
    if (cand.samples.empty()) continue;
    const int slot = static_cast<int>(out.frames.size());
    const std::vector<cv::Mat> masks = cand.Masks();
    out.frames.push_back(MakeFrameSilhouettes(cand.frame, masks, options.far_px));
    for (ContourSample s : cand.samples) {
      s.frame_slot = slot;
      out.samples.push_back(s);
    }
    if (cand.samples.size() > best_samples) {
      best_samples = cand.samples.size();
      out.figure_slot = slot;
      out.figure_masks.clear();
      for (const cv::Mat& m : masks) out.figure_masks.push_back(m > 127);
    }
  }
  out.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("calibrate: {} silhouettes of {} frames ({} candidates in {}:{}), {} contour samples in {:.1f} s",
               out.source, out.frames.size(), n_candidates, range.first, range.last, out.samples.size(), out.load_s);
  return out;
}

}  // namespace obscura::calibration
