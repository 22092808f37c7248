// SPDX-License-Identifier: Apache-2.0
/// @file object_discovery.h
/// @brief Automatic detection of new objects from the U label (Sect. 4.3).
///
/// Each frame the voxels labelled U (argmax U, p >= p_label) are split into 26-connected
/// components. Components of at least `track_min_volume_m3` are tracked over frames like objects
/// (nearest centroid within `max_step_m`). A candidate becomes a new label when all criteria hold:
///  1. volume: the largest volume its component had on the track so far is >= min_volume_m3
///     (default 0.02 m³: the body volume of a 20 kg child at ~1000 kg/m³, a third of an adult's).
///     The largest and not the current volume, and a third and not half a person, because a
///     person walking behind static occluders or beside other people keeps only part of its U
///     volume in a frame: on plaza-s1 (9 views, pillars, an arch) the U component of an adult
///     measured 0.02–0.05 m³ over the 12 frames after entering, and the former 0.05 (current
///     volume) created the first label 9 frames after the person was fully inside;
///  2. entered at the scene boundary: when first seen, its xy bounding box was within
///     `boundary_margin_m` of a side face of the volume;
///  3. not too close to the boundary: its xy bounding box is now at least `inside_margin_m` inside;
///  4. bounded track: it was matched in every frame since first seen, at least `min_track_frames`
///     frames, each step <= max_step_m.
/// A candidate that is not matched in a frame is dropped (a flickering noise blob never qualifies).
/// Ghosts of the single-label hull appear inside the scene, not at its boundary (criterion 2).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "obscura/core/volume_spec.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct DiscoveryOptions {
  double min_volume_m3 = 0.02;
  double track_min_volume_m3 = 0.005;
  double boundary_margin_m = 0.3;
  double inside_margin_m = 0.1;
  int min_track_frames = 3;
  double max_step_m = 0.4;
  /// A voxel is U when U is its argmax with p >= p_label.
  double p_label = 0.5;
  bool Check(std::string* error) const;
};

struct LabelComponent {
  std::vector<size_t> voxels;  ///< indices into the active voxels
  double volume_m3 = 0;
  Eigen::Vector2d centroid_xy_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d min_xy_m = Eigen::Vector2d::Zero(), max_xy_m = Eigen::Vector2d::Zero();
};

/// 26-connected components of the voxels whose argmax label is `label_index` with p >= p_label,
/// largest first.
std::vector<LabelComponent> FindLabelComponents(const ActiveVoxels& active,
                                                const LabelDistributions& p, int label_index,
                                                double p_label);

/// Distance (m) from an xy box to the nearest side face of the volume (negative if outside).
double DistanceToSideFaces(const VolumeSpec& volume, const Eigen::Vector2d& min_xy_m,
                           const Eigen::Vector2d& max_xy_m);

class DiscoveryTracker {
 public:
  DiscoveryTracker(const VolumeSpec& volume, const DiscoveryOptions& options);
  /// Matches this frame's components to the candidates; returns the indices (into `components`)
  /// of those that satisfy every criterion now (their candidates are removed).
  std::vector<int> Update(int frame, const std::vector<LabelComponent>& components);
  struct Candidate {
    Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
    int first_frame = 0, last_frame = 0, frames = 0;
    bool entered_at_boundary = false;
    double max_volume_m3 = 0;  ///< largest component volume on the track (criterion 1)
  };
  const std::vector<Candidate>& candidates() const { return candidates_; }
  /// Restores saved candidates (MultiObjectTracker::LoadState).
  void set_candidates(std::vector<Candidate> candidates) { candidates_ = std::move(candidates); }

 private:
  VolumeSpec volume_;
  DiscoveryOptions options_;
  std::vector<Candidate> candidates_;
};

}  // namespace obscura::multiobject
