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
///
/// People already present when the run starts (issue 22: a batch or a chunk starts at any frame,
/// e.g. `--frames 50:`) never cross the boundary. A candidate first seen within the **start
/// window** and farther than boundary_margin_m from every side face (nearer, it is an entering
/// one: ghosts of people outside the volume hug its faces), the first `start_window_frames` frames of the run (frames run_start ..
/// run_start + start_window_frames - 1, run_start = the first frame given to Update, kept by the
/// tracker state), replaces criteria 1 and 2 by three that a person meets and floor shadows, low
/// objects, noise and merged groups do not (criteria 3 and 4 still apply). A hull ghost with a
/// person's shape and steady colours in the start window is not rejected: it is U like everyone
/// else then (docs/multiobject.md, "Start window"):
///  1'. volume: criterion 1 with `start_min_volume_m3` (people present at the start may be far from
///      every camera, their U components only torsos);
///  2a. shape: in the current frame its component spans at least `start_min_height_m` in z, its
///      top is at least `start_min_top_m` above the floor (a standing or walking person; shadows
///      lie on the floor) and the larger side of its xy bounding box is at most
///      `start_max_width_m` (one person, not a group whose U components touch);
///  2b. appearance consistency: the per-view mean colour of its unoccluded pixels
///      (ComponentAppearance) changed by at most `start_max_color_change` (median over the views
///      seen in both frames, 8-bit BGR distance) in each of its last min_track_frames - 1 steps:
///      the same surface seen again, not a blob whose pixels come from different things in
///      different frames.
/// A start-window candidate below min_volume_m3 becomes a label only after min_track_frames - 1
/// frames without a new label: a hull ghost between the people present at the start is U like them
/// until they have labels, and then the labels' inference carves it.
/// A start-window candidate keeps these criteria until frame run_start + 2 start_window_frames - 1
/// (a person hidden at first); then it is an ordinary candidate. Candidates first seen after the
/// start window need criterion 2 (the boundary), as in the paper.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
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
  /// Start window (issue 22): candidates first seen within this many frames of the run's first
  /// frame may become labels without having crossed the boundary (criteria 2a and 2b instead of
  /// 2). 5: a person present at the start gets its label by frame run_start + 4 at the latest when
  /// its component meets the criteria from the start (min_track_frames 3: at run_start + 2).
  /// 0 = off (the paper: only the boundary).
  int start_window_frames = 5;
  /// Criterion 1 in the start window: largest volume on the track (m³). 0.01 (=
  /// localization.min_volume_m3: a smaller label would be absent, "lost", from its first frame).
  /// Below min_volume_m3 because on courtyard-s1 (12 cameras at 30 m, 0.56 px per 2 cm voxel) the
  /// U components of the people present at the start are 0.006-0.03 m³ (their torsos; legs and
  /// heads are thinner than the silhouettes resolve), below the 0.02 of an entering person, so
  /// the shape, appearance and track criteria decide.
  double start_min_volume_m3 = 0.01;
  /// 2a: smallest z extent of the component (m). 0.3: those torsos span 0.42-1.5 m; floor shadows
  /// (z < 0.2 m) and flat blobs do not.
  double start_min_height_m = 0.3;
  /// 2a: lowest top of the component (m above the volume's floor). 1.0: a person's shoulders
  /// (courtyard-s1: tops 1.33-1.67 m); shadows, bags and benches stay below.
  double start_min_top_m = 1.0;
  /// 2a: largest side of the component's xy bounding box (m). 1.2: an adult with swinging arms
  /// spans 0.6-0.8 m, plus a few voxels of hull fattening on each side; two people side by side
  /// span more.
  double start_max_width_m = 1.2;
  /// 2b: largest per-step change of the per-view mean colour (median over views, BGR levels).
  double start_max_color_change = 30.0;
  /// 2b: views with fewer unoccluded pixels in either frame are not compared.
  int start_min_view_pixels = 20;
  bool Check(std::string* error) const;
};

struct LabelComponent {
  std::vector<size_t> voxels;  ///< indices into the active voxels
  double volume_m3 = 0;
  Eigen::Vector2d centroid_xy_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d min_xy_m = Eigen::Vector2d::Zero(), max_xy_m = Eigen::Vector2d::Zero();
  double min_z_m = 0, max_z_m = 0;  ///< z extent of its voxels (faces, not centres)
};

/// Per-view mean colour of a component's unoccluded pixels (criterion 2b); a view with no pixel
/// has pixels[i] = 0.
struct ComponentAppearance {
  std::vector<Eigen::Vector3f> mean_bgr;
  std::vector<int> pixels;
};

/// Median over the views with >= min_pixels pixels in both of |a.mean_bgr[i] - b.mean_bgr[i]|;
/// +infinity when no view has enough pixels in both.
double AppearanceChange(const ComponentAppearance& a, const ComponentAppearance& b, int min_pixels);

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
  /// The appearance of component c of this frame (criterion 2b), computed on demand.
  using AppearanceFn = std::function<ComponentAppearance(int component)>;
  /// Matches this frame's components to the candidates; returns the indices (into `components`)
  /// of those that satisfy every criterion now (their candidates are removed). The first call
  /// sets run_start_frame() unless a state set it. `appearance` is called only for components of
  /// candidates in the start window that are not yet labels; without it (empty), criterion 2b is
  /// not applied.
  /// `from_start` (optional) receives, per returned index, whether it qualified by the start
  /// criteria (2a, 2b) rather than the boundary.
  std::vector<int> Update(int frame, const std::vector<LabelComponent>& components,
                          const AppearanceFn& appearance = {}, std::vector<bool>* from_start = nullptr);
  struct Candidate {
    Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
    int first_frame = 0, last_frame = 0, frames = 0;
    bool entered_at_boundary = false;
    double max_volume_m3 = 0;  ///< largest component volume on the track (criterion 1)
    /// First seen within the start window (criteria 2a, 2b instead of 2).
    bool present_at_start = false;
    /// Consecutive steps with an appearance change <= start_max_color_change (criterion 2b).
    int consistent_steps = 0;
    ComponentAppearance appearance;  ///< of its last frame (start-window candidates only)
  };
  const std::vector<Candidate>& candidates() const { return candidates_; }
  /// Restores saved candidates (MultiObjectTracker::LoadState).
  void set_candidates(std::vector<Candidate> candidates) { candidates_ = std::move(candidates); }
  /// The run's first frame (the start window's origin); nullopt before the first Update.
  std::optional<int> run_start_frame() const { return run_start_frame_; }
  void set_run_start_frame(std::optional<int> frame) { run_start_frame_ = frame; }
  /// The last frame in which Update returned a label (small start-window candidates wait on it).
  std::optional<int> last_label_frame() const { return last_label_frame_; }
  void set_last_label_frame(std::optional<int> frame) { last_label_frame_ = frame; }
  /// True when `frame` lies in the start window.
  bool InStartWindow(int frame) const;

 private:
  bool MeetsStartCriteria(const Candidate& cand, const LabelComponent& comp) const;  // 2a, 2b
  VolumeSpec volume_;
  DiscoveryOptions options_;
  std::vector<Candidate> candidates_;
  std::optional<int> run_start_frame_;
  std::optional<int> last_label_frame_;  ///< last frame that returned a label (small start candidates wait)
};

}  // namespace obscura::multiobject
