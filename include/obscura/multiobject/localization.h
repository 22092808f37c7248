// SPDX-License-Identifier: Apache-2.0
/// @file localization.h
/// @brief Object localization on the ground plane (Sect. 4.2): per label, the maximum posterior
///        over each vertical voxel column, a fixed-size sliding window, and its best centre.
///
/// The ground-plane map of label k is M_k(i, j) = max_z p(G = k | I) over the active voxels of
/// column (i, j). A square window of side `window_m` slides over M_k (box sums by an integral
/// image); the window with the largest sum wins and the location is the M_k-weighted centroid of
/// the columns inside it (sub-voxel). The label is "present" when the volume of its voxels
/// (argmax = k with p >= p_label) reaches `min_volume_m3`. z is the mean height of those voxels
/// inside the window.
///
/// `column_sum` (default true) replaces the column maximum by the column sum Σ_z p(G = k | I),
/// the label's expected volume over the column (departure from the paper, docs/multiobject.md):
/// with the maximum, a column holding one stray voxel of label k weighs as much as a column
/// through the person, so scattered stray voxels next to a neighbour (similar clothes, a shared
/// occlusion cone) outweigh a partly labelled person and the window jumps to the neighbour.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct LocalizationOptions {
  /// Side of the square sliding window, metres (about one person's footprint).
  double window_m = 0.5;
  /// A voxel belongs to a label when that label is its argmax with p >= p_label (outputs.md: 0.5).
  double p_label = 0.5;
  /// Smallest volume (m³) of a label's voxels for it to count as present (tracked) this frame.
  double min_volume_m3 = 0.01;
  /// Ground map from column sums (expected label volume per column) instead of column maxima.
  bool column_sum = true;
  bool Check(std::string* error) const;
};

/// Column maxima of one label over the xy bounding box of the active voxels.
struct GroundPlaneMap {
  Eigen::Vector2i index_min = Eigen::Vector2i::Zero();  ///< (i, j) of cell (0, 0)
  int width = 0, height = 0;
  double voxel_size_m = 0.02;
  std::vector<float> value;  ///< row-major, value[(j - jmin) * width + (i - imin)]
  float At(int i, int j) const { return value[(j - index_min.y()) * width + (i - index_min.x())]; }
};

GroundPlaneMap ComputeGroundPlaneMap(const ActiveVoxels& active, const LabelDistributions& p,
                                     int label_index);

/// Column sums Σ_z p of one label (the label's expected voxel count per column), same layout.
GroundPlaneMap ComputeGroundPlaneVolumeMap(const ActiveVoxels& active, const LabelDistributions& p,
                                           int label_index);

struct Localization {
  bool present = false;           ///< volume >= min_volume_m3
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< window centroid, world metres
  double z_m = 0;                 ///< mean height of the label's voxels in the window
  double volume_m3 = 0;           ///< volume of all of the label's voxels
  double window_sum = 0;          ///< Σ M_k over the best window
};

/// Localizes label `label_index` (1..|L|-1) from posteriors p.
Localization LocalizeLabel(const ActiveVoxels& active, const LabelDistributions& p, int label_index,
                           const LocalizationOptions& options);

/// Volume (m³) of the voxels whose argmax label is `label_index` with p >= p_label.
double LabelVolumeM3(const ActiveVoxels& active, const LabelDistributions& p, int label_index,
                     double p_label);

}  // namespace obscura::multiobject
