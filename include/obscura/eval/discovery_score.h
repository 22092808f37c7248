// SPDX-License-Identifier: Apache-2.0
/// @file discovery_score.h
/// @brief Discovery metrics of a multi-object run (issue #6, paper Sect. 4.3): how fast each
///        person who enters the volume gets a label, whether the label is kept on re-entry, and
///        how long spurious labels live.
///
/// Definitions (docs/eval.md, "Discovery metrics"):
/// - An **episode** of true object t is a maximal run of consecutive scored frames in which t is
///   partly in the volume (it has gt voxels there). It **entered** at the first frame of the
///   episode at which it is wholly inside the volume (objects.json `in_volume`; without that
///   flag, the first frame of the episode). A person whose bounding box flickers across the volume
///   boundary (swinging arms) stays in one episode; one who leaves the volume entirely starts a new
///   one on return.
/// - It is **labelled** at the first frame of the episode at which the per-frame matching
///   (label_matching.h, the one the id switches use) pairs it with a predicted label.
///   **latency** = max(0, labelled - entered) in frames; unset if never labelled, and the episode
///   is not scored for latency if t never wholly entered.
/// - **labels** of the episode: the distinct predicted labels matched to t during it, in order of
///   first appearance. "Exactly one label" means labels.size() == 1.
/// - **keeps_label** (per object, with >= 2 labelled episodes): every episode's first label is the
///   first episode's.
/// - A predicted label p >= 1 is **spurious** at frame f if it has voxels in the volume at f and
///   the per-frame matching leaves it unmatched (it covers no true object, or a second label on an
///   object that already has one). Its lifetime is the longest run of consecutive scored frames
///   in which it is spurious.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <vector>

#include "obscura/eval/label_matching.h"

namespace obscura::eval {

/// Where a true object is at one frame.
struct ObjectPresence {
  bool partly_in_volume = false;  ///< some of it is inside the volume
  bool in_volume = false;         ///< all of it is inside the volume
};
/// frame -> true label -> presence.
using PresenceByFrame = std::map<int, std::map<int, ObjectPresence>>;

struct EntryEpisode {
  int first_frame = 0;  ///< first frame partly in the volume (or the first scored frame)
  int last_frame = 0;
  std::optional<int> entered_frame;   ///< first frame wholly inside
  std::optional<int> labelled_frame;  ///< first frame matched to a label
  std::optional<int> latency_frames;  ///< max(0, labelled - entered); needs both
  std::vector<int> labels;            ///< distinct matched labels, in order
};

struct ObjectDiscovery {
  int truth_label = 0;
  std::vector<EntryEpisode> episodes;
  std::optional<bool> keeps_label;  ///< set when >= 2 episodes were labelled
};

struct SpuriousLabel {
  int label = 0;
  int frames_spurious = 0;      ///< all scored frames in which it is spurious
  int longest_run_frames = 0;   ///< its lifetime: longest run of consecutive scored frames
  int longest_run_first_frame = 0;
};

struct DiscoveryScore {
  std::vector<ObjectDiscovery> objects;  ///< true objects with at least one episode, by label
  std::vector<SpuriousLabel> spurious;   ///< labels spurious in at least one frame, by label
  std::optional<int> max_latency_frames;  ///< over episodes with a latency
  int episodes_entered = 0;               ///< episodes in which the object wholly entered
  int episodes_never_labelled = 0;        ///< of those, the ones never matched to a label
  int episodes_with_several_labels = 0;   ///< episodes with labels.size() > 1
  int objects_losing_label = 0;           ///< keeps_label == false
  int max_spurious_run_frames = 0;
};

/// Scores discovery. `frames` are the scored frames, ascending; `matches[i]` the per-frame
/// matching of frames[i]; `present_labels[i]` the predicted labels >= 1 with voxels in the volume
/// at frames[i]; `presence` the truth (frames missing from it: no object present). Consecutive
/// means adjacent in `frames`.
DiscoveryScore ScoreDiscovery(const std::vector<int>& frames, const std::vector<std::vector<LabelPair>>& matches,
                              const std::vector<std::set<int>>& present_labels, const PresenceByFrame& presence);

}  // namespace obscura::eval
