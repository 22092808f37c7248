// SPDX-License-Identifier: Apache-2.0
/// @file discovery_score.cc
/// @brief Entry episodes, label latency, re-entry and spurious-label lifetimes (see the header).
#include "obscura/eval/discovery_score.h"

#include <algorithm>

#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

ObjectPresence PresenceAt(const PresenceByFrame& presence, int frame, int label) {
  const auto f = presence.find(frame);
  if (f == presence.end()) return {};
  const auto o = f->second.find(label);
  return o == f->second.end() ? ObjectPresence{} : o->second;
}

std::optional<int> MatchedLabel(const std::vector<LabelPair>& pairs, int truth) {
  for (const LabelPair& p : pairs)
    if (p.truth == truth) return p.predicted;
  return std::nullopt;
}

/// Episodes of one true object over the scored frames.
std::vector<EntryEpisode> Episodes(int truth, const std::vector<int>& frames,
                                   const std::vector<std::vector<LabelPair>>& matches, const PresenceByFrame& presence) {
  std::vector<EntryEpisode> episodes;
  bool open = false;
  for (size_t i = 0; i < frames.size(); ++i) {
    const ObjectPresence here = PresenceAt(presence, frames[i], truth);
    if (!here.partly_in_volume) {
      open = false;
      continue;
    }
    if (!open) {
      episodes.push_back({});
      episodes.back().first_frame = frames[i];
      open = true;
    }
    EntryEpisode& e = episodes.back();
    e.last_frame = frames[i];
    if (here.in_volume && !e.entered_frame) e.entered_frame = frames[i];
    if (const std::optional<int> label = MatchedLabel(matches[i], truth)) {
      if (!e.labelled_frame) e.labelled_frame = frames[i];
      if (std::find(e.labels.begin(), e.labels.end(), *label) == e.labels.end()) e.labels.push_back(*label);
    }
  }
  for (EntryEpisode& e : episodes)
    if (e.entered_frame && e.labelled_frame) e.latency_frames = std::max(0, *e.labelled_frame - *e.entered_frame);
  return episodes;
}

}  // namespace

DiscoveryScore ScoreDiscovery(const std::vector<int>& frames, const std::vector<std::vector<LabelPair>>& matches,
                              const std::vector<std::set<int>>& present_labels, const PresenceByFrame& presence) {
  if (matches.size() != frames.size() || present_labels.size() != frames.size())
    throw UsageError("ScoreDiscovery: frames, matches and present_labels differ in length");
  if (!std::is_sorted(frames.begin(), frames.end()))
    throw UsageError("ScoreDiscovery: frames must be ascending");
  DiscoveryScore score;

  std::set<int> truths;
  for (const auto& [frame, objects] : presence)
    for (const auto& [label, p] : objects)
      if (p.partly_in_volume) truths.insert(label);
  for (int t : truths) {
    ObjectDiscovery od;
    od.truth_label = t;
    od.episodes = Episodes(t, frames, matches, presence);
    if (od.episodes.empty()) continue;  // present only outside the scored frames
    std::vector<int> first_labels;
    for (const EntryEpisode& e : od.episodes) {
      if (e.entered_frame) {
        ++score.episodes_entered;
        if (!e.labelled_frame) ++score.episodes_never_labelled;
      }
      if (e.labels.size() > 1) ++score.episodes_with_several_labels;
      if (e.latency_frames)
        score.max_latency_frames = std::max(score.max_latency_frames.value_or(0), *e.latency_frames);
      if (!e.labels.empty()) first_labels.push_back(e.labels.front());
    }
    if (first_labels.size() >= 2) {
      od.keeps_label = std::all_of(first_labels.begin(), first_labels.end(),
                                   [&](int l) { return l == first_labels.front(); });
      if (!*od.keeps_label) ++score.objects_losing_label;
    }
    score.objects.push_back(std::move(od));
  }

  // Spurious labels: present, but left unmatched by the per-frame matching.
  std::map<int, SpuriousLabel> spurious;
  std::map<int, int> run_length, run_start;
  for (size_t i = 0; i < frames.size(); ++i) {
    std::set<int> matched;
    for (const LabelPair& p : matches[i]) matched.insert(p.predicted);
    for (auto it = run_length.begin(); it != run_length.end();) {  // runs end where a label is not spurious
      if (present_labels[i].count(it->first) && !matched.count(it->first)) ++it;
      else it = run_length.erase(it);
    }
    for (int label : present_labels[i]) {
      if (label < 1 || matched.count(label)) continue;
      SpuriousLabel& s = spurious[label];
      s.label = label;
      ++s.frames_spurious;
      int& run = run_length[label];
      if (run == 0) run_start[label] = frames[i];
      ++run;
      if (run > s.longest_run_frames) {
        s.longest_run_frames = run;
        s.longest_run_first_frame = run_start[label];
      }
    }
  }
  for (const auto& [label, s] : spurious) {
    score.spurious.push_back(s);
    score.max_spurious_run_frames = std::max(score.max_spurious_run_frames, s.longest_run_frames);
  }
  return score;
}

}  // namespace obscura::eval
