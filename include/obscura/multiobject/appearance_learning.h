// SPDX-License-Identifier: Apache-2.0
/// @file appearance_learning.h
/// @brief Per-view colour models of a newly detected object (Sect. 4.3), and re-identification.
///
/// Training pixels of view i: those covered by the footprints of the U component's voxels
/// (VoxelFootprint) where (a) no other object's dominant voxel with p >= p_occluder lies in front
/// of the component (the dominant buffers of the frame; nearer than the component's nearest voxel
/// at that pixel by more than one voxel), and (b) the pixel is foreground-like: log L_∅ < log L_U.
/// Re-identification: the mean per-pixel log ratio log C_i^k(I) − log L_U over the training pixels
/// of all views measures how well a known object's models explain the blob; a lost object whose
/// ratio is >= reid_min_log_ratio (nats) takes the blob instead of a new label.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/color_gmm.h"
#include "obscura/multiobject/dominant_voxels.h"
#include "obscura/multiobject/object_discovery.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct AppearanceLearningOptions {
  /// An object's dominant voxel with p >= this occludes the blob.
  double p_occluder = 0.5;
  /// Fewest training pixels per view; views with fewer get a broad model (see TrainViewModels).
  int min_pixels_per_view = 50;
  /// Re-identification threshold on the mean log ratio to U, nats per pixel.
  double reid_min_log_ratio = 2.0;
  ColorGmmOptions gmm;
  bool Check(std::string* error) const;
};

/// Per view: N x 3 CV_32FC1 BGR samples (possibly empty). `object_labels` are the label indices
/// whose dominant voxels can occlude (all objects, not U). `occluder_voxels` (optional; indices
/// into `active`, e.g. the voxels of the other U components when people present at the run's
/// start are labelled, issue 22) also occlude: a pixel where one of them is nearer than the
/// component's nearest voxel by more than one voxel is not a training pixel.
std::vector<cv::Mat> CollectUnoccludedSamples(const std::vector<Camera>& cameras,
                                              const ActiveVoxels& active,
                                              const VoxelProjections& projections,
                                              const LabelComponent& component,
                                              const std::vector<DominantBuffer>& buffers,
                                              const std::vector<int>& object_labels,
                                              const std::vector<cv::Mat>& bgr,
                                              const std::vector<cv::Mat>& log_background,
                                              double log_uniform,
                                              const AppearanceLearningOptions& options,
                                              const std::vector<size_t>* occluder_voxels = nullptr);

/// Per-view mean colour and count of the samples (discovery criterion 2b, object_discovery.h).
ComponentAppearance MeanColours(const std::vector<cv::Mat>& samples);

/// One ColorGmm per view. A view with fewer than max(min_pixels_per_view, components ·
/// min_samples_per_component) samples is trained with proportionally fewer components; one with
/// fewer than min_pixels_per_view gets a single broad Gaussian (σ = 64 around the mean of all
/// views' samples, i.e. nearly uninformative).
std::vector<ColorGmm> TrainViewModels(const std::vector<cv::Mat>& samples,
                                      const std::vector<Camera>& cameras, int label,
                                      const AppearanceLearningOptions& options);

/// Mean over samples of all views of log C_i(I) − log_uniform; -inf if there are no samples.
double MeanLogRatioToUniform(const std::vector<ColorGmm>& models,
                             const std::vector<cv::Mat>& samples, double log_uniform);

}  // namespace obscura::multiobject
