// SPDX-License-Identifier: Apache-2.0
/// @file object_discovery.cc
/// @brief U components (union-find over a hash of lattice indices) and the candidate tracker.
#include "obscura/multiobject/object_discovery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <spdlog/spdlog.h>

namespace obscura::multiobject {

bool DiscoveryOptions::Check(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_volume_m3 > 0)) return fail("discovery.min_volume_m3 must be > 0");
  if (!(track_min_volume_m3 >= 0 && track_min_volume_m3 <= min_volume_m3))
    return fail("discovery.track_min_volume_m3 must be in [0, min_volume_m3]");
  if (!(boundary_margin_m >= 0 && inside_margin_m >= 0)) return fail("discovery margins must be >= 0");
  if (min_track_frames < 1) return fail("discovery.min_track_frames must be >= 1");
  if (!(max_step_m > 0)) return fail("discovery.max_step_m must be > 0");
  if (!(p_label > 0 && p_label <= 1)) return fail("discovery.p_label must be in (0, 1]");
  if (start_window_frames < 0) return fail("discovery.start_window_frames must be >= 0");
  if (!(start_min_volume_m3 >= track_min_volume_m3 && start_min_volume_m3 <= min_volume_m3))
    return fail("discovery.start_min_volume_m3 must be in [track_min_volume_m3, min_volume_m3]");
  if (!(start_min_height_m >= 0)) return fail("discovery.start_min_height_m must be >= 0");
  if (!std::isfinite(start_min_top_m)) return fail("discovery.start_min_top_m must be finite");
  if (!(start_max_width_m > 0)) return fail("discovery.start_max_width_m must be > 0");
  if (!(start_max_color_change >= 0)) return fail("discovery.start_max_color_change must be >= 0");
  if (start_min_view_pixels < 1) return fail("discovery.start_min_view_pixels must be >= 1");
  return true;
}

namespace {
int64_t Key(int i, int j, int k) {
  return (static_cast<int64_t>(i + (1 << 20)) << 42) | (static_cast<int64_t>(j + (1 << 20)) << 21) |
         static_cast<int64_t>(k + (1 << 20));
}
int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}
}  // namespace

std::vector<LabelComponent> FindLabelComponents(const ActiveVoxels& active,
                                                const LabelDistributions& p, int label_index,
                                                double p_label) {
  const int L = p.num_labels;
  std::vector<size_t> members;
  for (size_t v = 0; v < active.size(); ++v) {
    const float* r = p.Row(v);
    if (r[label_index] < p_label) continue;
    bool argmax = true;
    for (int l = 0; l < L; ++l) argmax &= !(r[l] > r[label_index]);
    if (argmax) members.push_back(v);
  }
  std::unordered_map<int64_t, int> index;
  index.reserve(members.size() * 2);
  for (size_t m = 0; m < members.size(); ++m) {
    const auto& c = active.ijk[members[m]];
    index.emplace(Key(c.x(), c.y(), c.z()), static_cast<int>(m));
  }
  std::vector<int> parent(members.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t m = 0; m < members.size(); ++m) {
    const auto& c = active.ijk[members[m]];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = index.find(Key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it == index.end()) continue;
          const int a = Find(parent, static_cast<int>(m)), b = Find(parent, it->second);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
  }
  std::unordered_map<int, int> root_to_comp;
  std::vector<LabelComponent> comps;
  const double s = active.voxel_size_m, voxel_m3 = s * s * s;
  for (size_t m = 0; m < members.size(); ++m) {
    const int root = Find(parent, static_cast<int>(m));
    auto [it, inserted] = root_to_comp.emplace(root, static_cast<int>(comps.size()));
    if (inserted) {
      comps.emplace_back();
      comps.back().min_xy_m = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
      comps.back().max_xy_m = Eigen::Vector2d::Constant(std::numeric_limits<double>::lowest());
      comps.back().min_z_m = std::numeric_limits<double>::max();
      comps.back().max_z_m = std::numeric_limits<double>::lowest();
    }
    LabelComponent& c = comps[it->second];
    const Eigen::Vector3d center = active.Center(members[m]);
    const Eigen::Vector2d xy = center.head<2>();
    c.min_z_m = std::min(c.min_z_m, center.z() - s / 2);
    c.max_z_m = std::max(c.max_z_m, center.z() + s / 2);
    c.voxels.push_back(members[m]);
    c.centroid_xy_m += xy;
    c.min_xy_m = c.min_xy_m.cwiseMin(xy - Eigen::Vector2d::Constant(s / 2));
    c.max_xy_m = c.max_xy_m.cwiseMax(xy + Eigen::Vector2d::Constant(s / 2));
  }
  for (LabelComponent& c : comps) {
    c.volume_m3 = c.voxels.size() * voxel_m3;
    c.centroid_xy_m /= static_cast<double>(c.voxels.size());
  }
  std::stable_sort(comps.begin(), comps.end(),
                   [](const LabelComponent& a, const LabelComponent& b) { return a.volume_m3 > b.volume_m3; });
  return comps;
}

double DistanceToSideFaces(const VolumeSpec& volume, const Eigen::Vector2d& min_xy_m,
                           const Eigen::Vector2d& max_xy_m) {
  return std::min({min_xy_m.x() - volume.min_m.x(), min_xy_m.y() - volume.min_m.y(),
                   volume.max_m.x() - max_xy_m.x(), volume.max_m.y() - max_xy_m.y()});
}

double AppearanceChange(const ComponentAppearance& a, const ComponentAppearance& b, int min_pixels) {
  std::vector<double> d;
  const size_t n = std::min({a.mean_bgr.size(), b.mean_bgr.size(), a.pixels.size(), b.pixels.size()});
  for (size_t i = 0; i < n; ++i)
    if (a.pixels[i] >= min_pixels && b.pixels[i] >= min_pixels)
      d.push_back(static_cast<double>((a.mean_bgr[i] - b.mean_bgr[i]).norm()));
  if (d.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

DiscoveryTracker::DiscoveryTracker(const VolumeSpec& volume, const DiscoveryOptions& options)
    : volume_(volume), options_(options) {}

bool DiscoveryTracker::InStartWindow(int frame) const {
  return run_start_frame_ && frame >= *run_start_frame_ &&
         frame - *run_start_frame_ < options_.start_window_frames;
}

bool DiscoveryTracker::MeetsStartCriteria(const Candidate& cand, const LabelComponent& comp) const {
  const double height = comp.max_z_m - comp.min_z_m;
  const Eigen::Vector2d side = comp.max_xy_m - comp.min_xy_m;
  const bool big = cand.max_volume_m3 >= options_.start_min_volume_m3;  // 1'
  const bool shape = height >= options_.start_min_height_m && comp.max_z_m - volume_.min_m.z() >= options_.start_min_top_m &&
                     side.maxCoeff() <= options_.start_max_width_m;  // 2a
  const bool consistent = cand.consistent_steps >= options_.min_track_frames - 1;                              // 2b
  return big && shape && consistent;
}

std::vector<int> DiscoveryTracker::Update(int frame, const std::vector<LabelComponent>& components,
                                          const AppearanceFn& appearance, std::vector<bool>* from_start) {
  if (!run_start_frame_) run_start_frame_ = frame;
  // Greedy nearest matching of candidates and components (components are largest first).
  std::vector<int> comp_of_candidate(candidates_.size(), -1);
  std::vector<int> candidate_of_comp(components.size(), -1);
  for (size_t c = 0; c < components.size(); ++c) {
    if (components[c].volume_m3 < options_.track_min_volume_m3) continue;
    double best = options_.max_step_m;
    int best_k = -1;
    for (size_t k = 0; k < candidates_.size(); ++k) {
      if (comp_of_candidate[k] >= 0) continue;
      const double d = (candidates_[k].xy_m - components[c].centroid_xy_m).norm();
      if (d <= best) {
        best = d;
        best_k = static_cast<int>(k);
      }
    }
    if (best_k >= 0) {
      comp_of_candidate[best_k] = static_cast<int>(c);
      candidate_of_comp[c] = best_k;
    }
  }
  // Criterion 2b: this frame's appearance of a start-window candidate against its last frame's.
  auto update_appearance = [&](Candidate& cand, int c, bool first) {
    if (!cand.present_at_start) return;
    if (!appearance) {
      cand.consistent_steps = cand.frames - 1;  // not applied
      return;
    }
    ComponentAppearance now = appearance(c);
    const double change = first ? std::numeric_limits<double>::infinity()
                                : AppearanceChange(cand.appearance, now, options_.start_min_view_pixels);
    cand.consistent_steps = change <= options_.start_max_color_change ? cand.consistent_steps + 1 : 0;
    cand.appearance = std::move(now);
    spdlog::debug("discovery frame {}: start-window candidate at ({:.2f}, {:.2f}): colour change {:.1f}, "
                  "{} consistent steps", frame, cand.xy_m.x(), cand.xy_m.y(), change, cand.consistent_steps);
  };
  std::vector<Candidate> next;
  std::vector<std::pair<int, bool>> ready;  // component, by the start criteria
  std::vector<Candidate> ready_cands;       // their candidates
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const int c = comp_of_candidate[k];
    if (c < 0) continue;  // not seen this frame: the track is broken (criterion 4)
    Candidate cand = candidates_[k];
    cand.xy_m = components[c].centroid_xy_m;
    cand.last_frame = frame;
    ++cand.frames;
    const LabelComponent& comp = components[c];
    cand.max_volume_m3 = std::max(cand.max_volume_m3, comp.volume_m3);
    const bool big = cand.max_volume_m3 >= options_.min_volume_m3;  // 1 (largest volume on the track)
    const bool inside =
        DistanceToSideFaces(volume_, comp.min_xy_m, comp.max_xy_m) >= options_.inside_margin_m;  // 3
    const bool tracked = cand.frames >= options_.min_track_frames;                                // 4
    if (big && inside && tracked && cand.entered_at_boundary) {
      ready.emplace_back(c, false);
      ready_cands.push_back(cand);
      continue;
    }
    // A start-window candidate that is no label by the end of the second window is an ordinary one.
    if (cand.present_at_start && frame - *run_start_frame_ >= 2 * options_.start_window_frames)
      cand.present_at_start = false;
    update_appearance(cand, c, false);
    if (inside && tracked && cand.present_at_start && MeetsStartCriteria(cand, comp)) {
      ready.emplace_back(c, true);
      ready_cands.push_back(cand);
    } else
      next.push_back(cand);
  }
  // Small start-window candidates (largest volume < min_volume_m3) wait until no label has been
  // created for min_track_frames - 1 frames: a hull ghost between people present at the start is U
  // like them until they have labels, and the labels' inference then carves it (its track breaks).
  {
    auto small = [&](size_t j) { return ready[j].second && ready_cands[j].max_volume_m3 < options_.min_volume_m3; };
    bool created = false;
    for (size_t j = 0; j < ready.size(); ++j) created |= !small(j);
    const bool waited = !created && (!last_label_frame_ || frame - *last_label_frame_ >= options_.min_track_frames - 1);
    std::vector<std::pair<int, bool>> kept;
    for (size_t j = 0; j < ready.size(); ++j) {
      if (small(j) && !waited)
        next.push_back(ready_cands[j]);
      else
        kept.push_back(ready[j]);
    }
    ready = std::move(kept);
    if (!ready.empty()) last_label_frame_ = frame;
  }
  for (size_t c = 0; c < components.size(); ++c) {
    if (candidate_of_comp[c] >= 0 || components[c].volume_m3 < options_.track_min_volume_m3) continue;
    Candidate cand;
    cand.xy_m = components[c].centroid_xy_m;
    cand.first_frame = cand.last_frame = frame;
    cand.frames = 1;
    cand.max_volume_m3 = components[c].volume_m3;
    cand.entered_at_boundary =  // criterion 2
        DistanceToSideFaces(volume_, components[c].min_xy_m, components[c].max_xy_m) <=
        options_.boundary_margin_m;
    // A blob first seen near a side face is treated as entering (criterion 2, with criterion 1's
    // volume), also in the start window: ghosts of people outside the volume hug its faces.
    cand.present_at_start = InStartWindow(frame) && !cand.entered_at_boundary;
    update_appearance(cand, static_cast<int>(c), true);
    next.push_back(cand);
  }
  candidates_ = std::move(next);
  std::sort(ready.begin(), ready.end());
  std::vector<int> out;
  if (from_start) from_start->clear();
  for (const auto& [c, start] : ready) {
    out.push_back(c);
    if (from_start) from_start->push_back(start);
  }
  if (spdlog::should_log(spdlog::level::debug)) {  // -vv: why a candidate does (not) become a label
    for (const LabelComponent& c : components)
      if (c.volume_m3 >= options_.track_min_volume_m3)
        spdlog::debug("discovery frame {}: U component {:.3f} m3 at ({:.2f}, {:.2f}), {:.2f} m from a side face, "
                      "z {:.2f}-{:.2f} m, xy {:.2f} x {:.2f} m",
                      frame, c.volume_m3, c.centroid_xy_m.x(), c.centroid_xy_m.y(),
                      DistanceToSideFaces(volume_, c.min_xy_m, c.max_xy_m), c.min_z_m, c.max_z_m,
                      c.max_xy_m.x() - c.min_xy_m.x(), c.max_xy_m.y() - c.min_xy_m.y());
    for (const Candidate& c : candidates_)
      spdlog::debug("discovery frame {}: candidate at ({:.2f}, {:.2f}), first frame {}, {} frames, "
                    "largest {:.3f} m3, {}", frame, c.xy_m.x(), c.xy_m.y(), c.first_frame, c.frames, c.max_volume_m3,
                    c.entered_at_boundary ? "entered at the boundary"
                                          : (c.present_at_start ? "present at the start" : "not from the boundary"));
  }
  return out;
}

}  // namespace obscura::multiobject
