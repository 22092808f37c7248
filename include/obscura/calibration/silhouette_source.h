// SPDX-License-Identifier: Apache-2.0
/// @file silhouette_source.h
/// @brief The silhouettes that calibration refinement reads from a scene: the scene's masks, or the
///        pipeline's background-subtraction evidence thresholded at log-odds 0 (docs/calibration.md,
///        "Silhouettes"), on a bounded set of informative frames.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "obscura/calibration/contour_samples.h"
#include "obscura/core/scene.h"

namespace obscura::calibration {

enum class SilhouetteSource { kAuto, kMasks, kBackground };
/// "auto", "masks", "background"; UsageError otherwise.
SilhouetteSource ParseSilhouetteSource(const std::string& text);

struct SilhouetteLoadOptions {
  SilhouetteSource source = SilhouetteSource::kAuto;  // auto: masks if the scene has them
  FrameRange frames;            // empty (Count() == 0): the scene's frame_range
  int max_frames = 40;          // the most informative frames of `frames` that are used
  int candidate_factor = 2;     // up to max_frames * this many evenly spaced candidates are scored
  double far_px = 48.0;         // SilhouetteField clamp
  int close_px = 1;             // morphological closing radius of the thresholded evidence (0: none)
  std::filesystem::path models_dir;  // background models cache (empty: learn, do not save)
  SampleOptions samples;
  bool Check(std::string* error) const;
};

struct LoadedSilhouettes {
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  std::vector<cv::Mat> figure_masks;   // the masks of the most informative frame, per view
  int figure_slot = 0;                 // its slot in `frames`
  std::string source;                  // "masks" or "background"
  double load_s = 0.0;
};

/// Reads or computes the silhouettes of the candidate frames, keeps the max_frames frames with the
/// most contour samples, and samples their contours. InputError on unreadable frames.
LoadedSilhouettes LoadSilhouettes(const Scene& scene, const SilhouetteLoadOptions& options);

/// One frame's silhouettes from masks (8UC1 per view, 0..255 = probability, silhouette > 127; the
/// soft values locate the boundary to a fraction of a pixel), for callers that have them in memory.
FrameSilhouettes MakeFrameSilhouettes(int frame, const std::vector<cv::Mat>& masks, double far_px);
/// Silhouette mask and boundary level (> 0 inside) of a 0..255 probability mask.
void MaskAndLevel(const cv::Mat& probability, cv::Mat* mask, cv::Mat* level);

}  // namespace obscura::calibration
