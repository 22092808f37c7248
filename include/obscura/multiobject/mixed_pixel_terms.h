// SPDX-License-Identifier: Apache-2.0
/// @file mixed_pixel_terms.h
/// @brief The mixed pixel terms 𝒫_l(I) = Σ_S L_S(I) d_l(S) of method part A for every label
///        l ∈ {∅, 1..m, U}, per pixel of one view (silhouette sensor of eq. 17/18).
///
/// Sensor: d_l(S = l) = P_d, d_l(S ≠ l) = (1 − P_d)/(|L| − 1). Hence
///   𝒫_l(I) = a · Σ_S L_S(I) + (P_d − a) · L_l(I),  a = (1 − P_d)/(|L| − 1),
/// O(|L|) per pixel. Values are stored linearly and relative to the pixel's largest colour
/// likelihood max_S L_S(I): every quantity the inference forms from them (the products of eq.
/// 24, the walks f_i(l) of eqs. 21–23) is linear in the terms of one pixel, so that common
/// factor cancels when a voxel's distribution is normalized, and no underflow occurs.
/// Only the region of interest (the bounding box of the active voxels' footprints) is computed.
/// Both the terms and their natural logs are stored (the coarse inference, eq. 24, sums logs; the
/// refined walks of eqs. 21–23 need the linear values), in float: one exp per label per pixel,
/// one log per label per pixel, computed once per view and frame and shared by every voxel that
/// projects to the pixel.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace obscura::multiobject {

struct SensorOptions {
  /// P_d of the silhouette sensor (method: ≈ 0.9). In (1/|L|, 1).
  double p_detect = 0.9;
  bool Check(std::string* error) const;
};

/// Terms of one view inside `roi`: terms[(y - roi.y) * roi.width + (x - roi.x)) * L + l].
struct MixedPixelTerms {
  cv::Rect roi;
  int image_width = 0;
  int num_labels = 0;
  std::vector<float> terms;
  std::vector<float> log_terms;  ///< log of `terms`, same layout
  /// Offset of the row of global pixel index (y * image_width + x); the pixel must be in roi.
  size_t Offset(int pixel_index) const {
    const int x = pixel_index % image_width, y = pixel_index / image_width;
    return (static_cast<size_t>(y - roi.y) * roi.width + (x - roi.x)) * num_labels;
  }
  /// Row of L terms of global pixel index (y * image_width + x); the pixel must be in roi.
  const float* AtPixel(int pixel_index) const { return terms.data() + Offset(pixel_index); }
  /// Row of the L log terms of that pixel.
  const float* LogAtPixel(int pixel_index) const { return log_terms.data() + Offset(pixel_index); }
};

/// log_background: log L_∅ (CV_32FC1); log_objects: log L_k of objects 1..m (CV_32FC1, same
/// size); log_uniform: log L_U. Computes the |L| = m + 2 terms in label-index order inside roi.
MixedPixelTerms ComputeMixedPixelTerms(const cv::Mat& log_background,
                                       const std::vector<cv::Mat>& log_objects, double log_uniform,
                                       const cv::Rect& roi, const SensorOptions& options);

}  // namespace obscura::multiobject
