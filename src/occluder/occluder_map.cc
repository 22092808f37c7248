// SPDX-License-Identifier: Apache-2.0
/// @file occluder_map.cc
/// @brief OccluderMap: accumulation, queries, persistence (.ot) and merging.
#include "obscura/occluder/occluder_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <atomic>
#include <mutex>
#include <cmath>
#include <fstream>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "occluder_octree.h"

namespace obscura {
namespace {

constexpr int kKeyOffset = 32768;

octomap::OcTreeKey KeyOf(const Eigen::Vector3i& ijk) {
  for (int a = 0; a < 3; ++a)
    if (ijk[a] < -kKeyOffset || ijk[a] >= kKeyOffset)
      throw InputError("occluder voxel index " + std::to_string(ijk[a]) +
                       " is outside the OctoMap key range (+-32768 voxels): the volume is too "
                       "large for the occluder resolution");
  return octomap::OcTreeKey(static_cast<octomap::key_type>(ijk.x() + kKeyOffset),
                            static_cast<octomap::key_type>(ijk.y() + kKeyOffset),
                            static_cast<octomap::key_type>(ijk.z() + kKeyOffset));
}

Eigen::Vector3i IjkOf(const octomap::OcTreeKey& key) {
  return Eigen::Vector3i(int(key[0]) - kKeyOffset, int(key[1]) - kKeyOffset, int(key[2]) - kKeyOffset);
}

OccluderVoxelState StateOf(const OccluderVoxelData& d, double prior_logit, double p_detect) {
  OccluderVoxelState s;
  s.evidence_log_odds = OccluderMap::DequantizeLogOdds(d.log_odds_q);
  s.p_occluder = Sigmoid(prior_logit + s.evidence_log_odds);
  s.views_seen = d.views_seen;
  s.frames_with_evidence = static_cast<int>(d.frames_with_evidence);
  // Eq. (12) over the views that observed X with something behind it, each discounted by how
  // surely it saw a dynamic object through X (ReliabilityFromViewMaxima with see-through maxima).
  s.reliability = ReliabilityFromViewMaxima(d.view_reliability_max, d.view_see_through_max,
                                            OccluderMap::kMaxViews, p_detect);
  for (int i = 0; i < OccluderMap::kMaxViews; ++i)
    if (d.view_reliability_max[i] > 0 && d.view_see_through_max[i] > 0.5 * 255.0 * p_detect)
      ++s.views_seen_through;
  return s;
}

/// The classes of one voxel for the volume counts (shared by CountVolumes and the tracker).
void AddClass(const OccluderVoxelData& d, double prior_logit, double p_detect, double p_free,
              const OccluderThresholds& t, long sign, OccluderVolumeCounts* c) {
  if (d.frames_with_evidence == 0) return;
  // StateOf's p(O) and R with the same arithmetic, but only what the classes need: R (eq. 12, a
  // pass over the views) only for occupied voxels, and no see-through count. Twice per voxel
  // update on the tracked path, so this is the larger part of the tree stage.
  const double p_occluder = Sigmoid(prior_logit + OccluderMap::DequantizeLogOdds(d.log_odds_q));
  c->voxels += sign;
  if (p_occluder > t.p_threshold) {
    c->occupied += sign;
    if (ReliabilityFromViewMaxima(d.view_reliability_max, d.view_see_through_max, OccluderMap::kMaxViews,
                                  p_detect) > t.reliability_min)
      c->reliable += sign;
  }
  if (p_occluder < p_free) c->free += sign;
}

bool SameModel(const OccluderMapOptions& a, const OccluderMapOptions& b) {
  return a.resolution_m == b.resolution_m && a.model.p_occluder_prior == b.model.p_occluder_prior &&
         a.model.p_detect == b.model.p_detect && a.model.p_false_alarm == b.model.p_false_alarm &&
         a.model.p_correlation == b.model.p_correlation &&
         a.model.p_dynamic_given_occluder == b.model.p_dynamic_given_occluder;
}

}  // namespace

std::string OccluderMapProvenance::Differences(const OccluderMapProvenance& o) const {
  if (!known || !o.known) return "";
  std::ostringstream d;
  auto num = [&](const char* what, double a, double b) {
    if (a != b) d << (d.tellp() > 0 ? "; " : "") << what << " " << a << " (map) vs " << b << " (this run)";
  };
  num("occluder.integrator.p_dynamic_min", p_dynamic_min, o.p_dynamic_min);
  num("occluder.integrator.min_views", min_views, o.min_views);
  num("occluder.integrator.corroborate", corroborate, o.corroborate);
  num("occluder.integrator.p_view_miss", p_view_miss, o.p_view_miss);
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    num((std::string("volume.min ") + axes[a]).c_str(), volume_min_m[a], o.volume_min_m[a]);
    num((std::string("volume.max ") + axes[a]).c_str(), volume_max_m[a], o.volume_max_m[a]);
  }
  if (rig_fingerprint != o.rig_fingerprint)
    d << (d.tellp() > 0 ? "; " : "") << "the cameras (names or calibration) differ: another scene or rig";
  return d.str();
}

bool OccluderMapOptions::Check(std::string* error) const {
  std::string model_error;
  std::ostringstream msg;
  if (!(std::isfinite(resolution_m) && resolution_m > 0)) msg << "resolution_m must be > 0; ";
  if (!(std::isfinite(max_map_mb) && max_map_mb >= 0)) msg << "max_map_mb must be >= 0 (0: no budget); ";
  if (!model.Check(&model_error)) msg << model_error;
  if (error) *error = msg.str();
  return msg.str().empty();
}

double BudgetedResolution(const VolumeSpec& volume, double resolution_m, double max_map_mb) {
  if (!(max_map_mb > 0) || !(resolution_m > 0)) return resolution_m;
  const double budget_bytes = max_map_mb * 1024.0 * 1024.0;
  VolumeSpec lattice = volume;
  lattice.voxel_size_m = resolution_m;
  for (int doublings = 0; doublings < 30; ++doublings, lattice.voxel_size_m *= 2)
    if (static_cast<double>(lattice.VoxelCount()) * OccluderMap::kBytesPerVoxel <= budget_bytes) break;
  return lattice.voxel_size_m;
}

OccluderMap::OccluderMap(const OccluderMapOptions& options, int num_views)
    : options_(options), num_views_(num_views) {
  CheckOptions(options, "occluder map options");
  if (num_views < 1 || num_views > kMaxViews)
    throw InputError("occluder map: " + std::to_string(num_views) + " cameras, expected 1 ... " +
                     std::to_string(kMaxViews));
  OccluderOcTree::EnsureRegistered();
  tree_ = std::make_unique<OccluderOcTree>(options.resolution_m);
}

OccluderMap::~OccluderMap() = default;
OccluderMap::OccluderMap(OccluderMap&&) noexcept = default;
OccluderMap& OccluderMap::operator=(OccluderMap&&) noexcept = default;

OccluderMap OccluderMap::Load(const std::filesystem::path& path) {
  OccluderOcTree::EnsureRegistered();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open occluder map");
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
  if (!tree) throw InputError(path.string() + ": not an OctoMap .ot file");
  auto* occ = dynamic_cast<OccluderOcTree*>(tree.get());
  if (!occ)
    throw InputError(path.string() + ": OctoMap tree of type '" + tree->getTreeType() +
                     "', expected '" + OccluderOcTree::kTreeType + "' (an Obscura occluder map)");
  if (!occ->read_error.empty()) throw InputError(path.string() + ": " + occ->read_error);
  std::string error;
  const OccluderTreeMetadata& meta = occ->metadata;
  if (!meta.options.Check(&error)) throw InputError(path.string() + ": bad stored options: " + error);
  if (meta.num_views < 1 || meta.num_views > kMaxViews)
    throw InputError(path.string() + ": bad stored view count " + std::to_string(meta.num_views));
  OccluderMap map;
  map.options_ = meta.options;
  map.num_views_ = meta.num_views;
  map.frames_.assign(meta.frames.begin(), meta.frames.end());
  map.provenance_ = meta.provenance;
  if (!std::is_sorted(map.frames_.begin(), map.frames_.end()))
    throw InputError(path.string() + ": stored frame list is not sorted");
  tree.release();
  map.tree_.reset(occ);
  // The .ot header prints the resolution with 6 digits; the metadata holds the exact value.
  map.tree_->setResolution(map.options_.resolution_m);
  return map;
}

void OccluderMap::Save(const std::filesystem::path& path) const {
  tree_->metadata.options = options_;
  tree_->metadata.num_views = num_views_;
  tree_->metadata.frames.assign(frames_.begin(), frames_.end());
  tree_->metadata.provenance = provenance_;
  tree_->EnsureRoot();
  WriteStreamAtomically(path, [&](std::ostream& out) { tree_->write(out); });
}

bool OccluderMap::HasFrame(int frame) const {
  return std::binary_search(frames_.begin(), frames_.end(), frame);
}

void OccluderMap::BeginFrame(int frame) {
  auto it = std::lower_bound(frames_.begin(), frames_.end(), frame);
  if (it != frames_.end() && *it == frame)
    throw InputError("frame " + std::to_string(frame) +
                     " is already accumulated in the occluder map (evidence would count twice)");
  frames_.insert(it, frame);
}

int64_t OccluderMap::QuantizeLogOdds(double log_odds) {
  return static_cast<int64_t>(std::llround(log_odds / kLogOddsQuantum));
}

namespace {
/// One frame's evidence into one voxel's payload (the single definition of the update), with the
/// class change of the voxel counted into *tracked when thresholds are given.
/// `prior_logit` = Logit(model.p_occluder_prior), computed once by the caller.
void ApplyEvidence(OccluderVoxelData* d, int64_t evidence_q, int views_seen, const uint8_t* view_reliability_q,
                   const uint8_t* view_see_through_q, int num_views, const OccluderModelOptions& model,
                   double prior_logit, const OccluderThresholds* thresholds, OccluderVolumeCounts* tracked) {
  const double p_free = 0.5 * model.p_occluder_prior;
  if (thresholds) AddClass(*d, prior_logit, model.p_detect, p_free, *thresholds, -1, tracked);
  d->log_odds_q += evidence_q;
  d->frames_with_evidence += 1;
  d->views_seen = static_cast<uint8_t>(std::max<int>(d->views_seen, views_seen));
  for (int i = 0; i < num_views; ++i)
    d->view_reliability_max[i] = std::max(d->view_reliability_max[i], view_reliability_q[i]);
  if (view_see_through_q)
    for (int i = 0; i < num_views; ++i)
      d->view_see_through_max[i] = std::max(d->view_see_through_max[i], view_see_through_q[i]);
  if (thresholds) AddClass(*d, prior_logit, model.p_detect, p_free, *thresholds, +1, tracked);
}
}  // namespace

void OccluderMap::AddEvidence(const Eigen::Vector3i& ijk, int64_t evidence_q, int views_seen,
                              const uint8_t* view_reliability_q) {
  AddEvidence(ijk, evidence_q, views_seen, view_reliability_q, nullptr);
}

void OccluderMap::AddEvidence(const Eigen::Vector3i& ijk, int64_t evidence_q, int views_seen,
                              const uint8_t* view_reliability_q, const uint8_t* view_see_through_q) {
  OccluderVoxelData& d = tree_->TouchLeaf(KeyOf(ijk))->data();
  ApplyEvidence(&d, evidence_q, views_seen, view_reliability_q, view_see_through_q, num_views_, options_.model,
                Logit(options_.model.p_occluder_prior), tracked_thresholds_ ? &*tracked_thresholds_ : nullptr,
                &tracked_);
}

long OccluderMap::AddEvidenceChunk(const OccluderEvidenceChunk& c, bool threaded) {
  if (c.num_rows <= 0) return 0;
  const long nx = c.dims.x(), ny = c.dims.y();
  KeyOf(c.index_min);  // the key range check, once for the lattice
  KeyOf(c.index_min + c.dims - Eigen::Vector3i::Ones());
  // Tree blocks: a depth-12 node holds the keys with equal (key >> 4) on every axis (16^3
  // voxels). Rows are grouped by their (y, z) block row; a group's subtrees are its own.
  constexpr unsigned kBlockDepth = 12, kBlockShift = 16 - kBlockDepth;
  std::vector<std::pair<uint32_t, long>> rows;  // (group, local row), ascending
  for (long local_row = 0; local_row < c.num_rows; ++local_row) {
    if (!c.row_any[local_row]) continue;
    const long r = c.first_row + local_row;
    const uint32_t ky = static_cast<uint32_t>(c.index_min.y() + r % ny + kKeyOffset) >> kBlockShift;
    const uint32_t kz = static_cast<uint32_t>(c.index_min.z() + r / ny + kKeyOffset) >> kBlockShift;
    rows.emplace_back((kz << 16) | ky, local_row);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<size_t> group_begin;
  for (size_t a = 0; a < rows.size(); ++a)
    if (a == 0 || rows[a].first != rows[a - 1].first) group_begin.push_back(a);
  group_begin.push_back(rows.size());
  const long num_groups = static_cast<long>(group_begin.size()) - 1;
  const int kx_block0 = (c.index_min.x() + kKeyOffset) >> kBlockShift;
  const size_t x_blocks = static_cast<size_t>(((c.index_min.x() + nx - 1 + kKeyOffset) >> kBlockShift) - kx_block0 + 1);
  const OccluderThresholds* thresholds = tracked_thresholds_ ? &*tracked_thresholds_ : nullptr;
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  std::mutex top_mutex;  // the nodes above the tree blocks are shared between groups
  std::atomic<long> created_total{0}, updated_total{0};
  std::mutex tracked_mutex;
  tree_->EnsureRoot();
  auto fill_groups = [&](long g0, long g1) {
    std::vector<OccluderOcTreeNode*> top(x_blocks, nullptr);
    long created = 0, updated = 0;
    OccluderVolumeCounts delta;
    for (long g = g0; g < g1; ++g) {
      std::fill(top.begin(), top.end(), nullptr);
      for (size_t a = group_begin[g]; a < group_begin[g + 1]; ++a) {
        const long local_row = rows[a].second;
        const long r = c.first_row + local_row;
        const int j = c.index_min.y() + static_cast<int>(r % ny);
        const int k = c.index_min.z() + static_cast<int>(r / ny);
        for (long i_off = 0; i_off < nx; ++i_off) {
          const long local = local_row * nx + i_off;
          if (!c.has_evidence[local]) continue;
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(c.index_min.x() + i_off + kKeyOffset),
                                       static_cast<octomap::key_type>(j + kKeyOffset),
                                       static_cast<octomap::key_type>(k + kKeyOffset));
          OccluderOcTreeNode*& block = top[static_cast<size_t>((key[0] >> kBlockShift) - kx_block0)];
          if (!block) {
            std::lock_guard<std::mutex> lock(top_mutex);
            block = tree_->TouchNode(key, kBlockDepth);
          }
          OccluderOcTreeNode* leaf = tree_->TouchLeafBelow(block, kBlockDepth, key, &created);
          ApplyEvidence(&leaf->data(), c.evidence_q[local], c.views_seen[local],
                        c.reliability_q + static_cast<size_t>(local) * num_views_,
                        c.see_through_q ? c.see_through_q + static_cast<size_t>(local) * num_views_ : nullptr,
                        num_views_,
                        options_.model, prior_logit, thresholds, &delta);
          ++updated;
        }
      }
    }
    created_total += created;
    updated_total += updated;
    if (thresholds) {
      std::lock_guard<std::mutex> lock(tracked_mutex);
      tracked_.voxels += delta.voxels;
      tracked_.occupied += delta.occupied;
      tracked_.reliable += delta.reliable;
      tracked_.free += delta.free;
    }
  };
  if (threaded && num_groups > 1) {
    tbb::parallel_for(tbb::blocked_range<long>(0, num_groups, 1),
                      [&](const tbb::blocked_range<long>& r) { fill_groups(r.begin(), r.end()); });
  } else {
    fill_groups(0, num_groups);
  }
  tree_->AddCreatedNodes(created_total.load());
  return updated_total.load();
}

OccluderVolumeCounts OccluderMap::CountVolumes(const OccluderThresholds& thresholds) const {
  OccluderVolumeCounts c;
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  const double p_free = 0.5 * options_.model.p_occluder_prior;
  tree_->ForEachLeaf([&](const octomap::OcTreeKey&, const OccluderVoxelData& d) {
    AddClass(d, prior_logit, options_.model.p_detect, p_free, thresholds, +1, &c);
  });
  return c;
}

void OccluderMap::TrackVolumes(const OccluderThresholds& thresholds) {
  tracked_ = CountVolumes(thresholds);
  tracked_thresholds_ = thresholds;
}

std::optional<OccluderVolumeCounts> OccluderMap::TrackedVolumes() const {
  if (!tracked_thresholds_) return std::nullopt;
  return tracked_;
}

std::optional<OccluderVoxelState> OccluderMap::Find(const Eigen::Vector3i& ijk) const {
  const OccluderOcTreeNode* node = tree_->search(KeyOf(ijk));
  if (!node || tree_->nodeHasChildren(node) || node->getValue().frames_with_evidence == 0)
    return std::nullopt;
  return StateOf(node->getValue(), Logit(options_.model.p_occluder_prior), options_.model.p_detect);
}

double OccluderMap::Probability(const Eigen::Vector3i& ijk) const {
  const auto s = Find(ijk);
  return s ? s->p_occluder : options_.model.p_occluder_prior;
}

double OccluderMap::Reliability(const Eigen::Vector3i& ijk) const {
  const auto s = Find(ijk);
  return s ? s->reliability : 0.0;
}

void OccluderMap::ForEachVoxel(
    const std::function<void(const Eigen::Vector3i&, const OccluderVoxelState&)>& fn) const {
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  tree_->ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& d) {
    if (d.frames_with_evidence == 0) return;
    fn(IjkOf(key), StateOf(d, prior_logit, options_.model.p_detect));
  });
}

void OccluderMap::ForEachVoxelAbove(
    double p_min, const std::function<void(const Eigen::Vector3i&, const OccluderVoxelState&)>& fn) const {
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  // p(O) >= p_min <=> logit p(O) >= logit p_min: the full state (R over the views) only for those.
  const double logit_min = p_min <= 0 ? -std::numeric_limits<double>::infinity() : Logit(p_min);
  tree_->ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& d) {
    if (d.frames_with_evidence == 0) return;
    if (prior_logit + DequantizeLogOdds(d.log_odds_q) < logit_min - 1e-12) return;
    fn(IjkOf(key), StateOf(d, prior_logit, options_.model.p_detect));
  });
}

void OccluderMap::ForEachVoxelWithViews(
    const std::function<void(const Eigen::Vector3i&, const OccluderVoxelState&, const uint8_t*, const uint8_t*)>& fn)
    const {
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  tree_->ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& d) {
    if (d.frames_with_evidence == 0) return;
    fn(IjkOf(key), StateOf(d, prior_logit, options_.model.p_detect), d.view_reliability_max, d.view_see_through_max);
  });
}

long OccluderMap::NumVoxels() const {
  long n = 0;
  tree_->ForEachLeaf([&](const octomap::OcTreeKey&, const OccluderVoxelData& d) {
    if (d.frames_with_evidence > 0) ++n;
  });
  return n;
}

OccluderMapInfo OccluderMap::Info(const OccluderThresholds& thresholds) const {
  OccluderMapInfo info;
  info.resolution_m = options_.resolution_m;
  info.num_views = num_views_;
  info.p_occluder_prior = options_.model.p_occluder_prior;
  info.thresholds = thresholds;
  info.tree_nodes = static_cast<long>(tree_->size());
  info.memory_bytes = tree_->memoryUsage();
  info.frames_accumulated = static_cast<long>(frames_.size());
  if (!frames_.empty()) {
    info.first_frame = frames_.front();
    info.last_frame = frames_.back();
  }
  const double voxel_m3 = std::pow(options_.resolution_m, 3);
  const OccluderVolumeCounts c = CountVolumes(thresholds);
  info.voxels = c.voxels;
  info.occupied_volume_m3 = static_cast<double>(c.occupied) * voxel_m3;
  info.reliable_volume_m3 = static_cast<double>(c.reliable) * voxel_m3;
  info.free_volume_m3 = static_cast<double>(c.free) * voxel_m3;
  return info;
}

void OccluderMap::Merge(const OccluderMap& other) {
  if (!SameModel(options_, other.options_))
    throw InputError("cannot merge occluder maps with different resolution or model constants");
  if (num_views_ != other.num_views_)
    throw InputError("cannot merge occluder maps of " + std::to_string(num_views_) + " and " +
                     std::to_string(other.num_views_) + " cameras");
  std::vector<int> common;
  std::set_intersection(frames_.begin(), frames_.end(), other.frames_.begin(), other.frames_.end(),
                        std::back_inserter(common));
  if (!common.empty())
    throw InputError("cannot merge occluder maps: frame " + std::to_string(common.front()) +
                     " (and " + std::to_string(common.size() - 1) +
                     " more) accumulated in both; merge needs disjoint frame ranges");
  const std::string differences = provenance_.Differences(other.provenance_);
  if (!differences.empty()) throw InputError("cannot merge occluder maps of different runs: " + differences);
  if (!provenance_.known) provenance_ = other.provenance_;
  const double prior_logit = Logit(options_.model.p_occluder_prior);
  const double p_free = 0.5 * options_.model.p_occluder_prior;
  other.tree_->ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& src) {
    if (src.frames_with_evidence == 0) return;
    OccluderOcTreeNode* node = tree_->TouchLeaf(key);
    OccluderVoxelData d = node->getValue();
    if (tracked_thresholds_) AddClass(d, prior_logit, options_.model.p_detect, p_free, *tracked_thresholds_, -1, &tracked_);
    d.log_odds_q += src.log_odds_q;
    d.frames_with_evidence += src.frames_with_evidence;
    d.views_seen = std::max(d.views_seen, src.views_seen);
    for (int i = 0; i < kMaxViews; ++i) {
      d.view_reliability_max[i] = std::max(d.view_reliability_max[i], src.view_reliability_max[i]);
      d.view_see_through_max[i] = std::max(d.view_see_through_max[i], src.view_see_through_max[i]);
    }
    if (tracked_thresholds_) AddClass(d, prior_logit, options_.model.p_detect, p_free, *tracked_thresholds_, +1, &tracked_);
    node->setValue(d);
  });
  std::vector<int> all;
  std::merge(frames_.begin(), frames_.end(), other.frames_.begin(), other.frames_.end(),
             std::back_inserter(all));
  frames_ = std::move(all);
}

bool OccluderMap::SameState(const OccluderMap& other) const {
  if (!SameModel(options_, other.options_) || num_views_ != other.num_views_ ||
      frames_ != other.frames_)
    return false;
  std::vector<std::pair<Eigen::Vector3i, OccluderVoxelData>> a, b;
  auto collect = [](const OccluderOcTree& t, auto* out) {
    t.ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& d) {
      if (d.frames_with_evidence > 0) out->emplace_back(IjkOf(key), d);
    });
  };
  collect(*tree_, &a);
  collect(*other.tree_, &b);
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].first != b[i].first || !(a[i].second == b[i].second)) return false;
  return true;
}

nlohmann::json ToJson(const OccluderMapInfo& info) {
  return {{"resolution_m", info.resolution_m},
          {"cameras", info.num_views},
          {"p_occluder_prior", info.p_occluder_prior},
          {"voxels_with_evidence", info.voxels},
          {"tree_nodes", info.tree_nodes},
          {"occupied_volume_m3", info.occupied_volume_m3},
          {"reliable_volume_m3", info.reliable_volume_m3},
          {"free_volume_m3", info.free_volume_m3},
          {"frames_accumulated", info.frames_accumulated},
          {"first_frame", info.first_frame},
          {"last_frame", info.last_frame},
          {"memory_bytes", info.memory_bytes},
          {"p_threshold", info.thresholds.p_threshold},
          {"reliability_min", info.thresholds.reliability_min}};
}

std::string ToText(const OccluderMapInfo& info) {
  std::ostringstream s;
  s << "resolution:          " << info.resolution_m << " m\n"
    << "cameras:             " << info.num_views << "\n"
    << "prior P_o:           " << info.p_occluder_prior << "\n"
    << "voxels (evidence):   " << info.voxels << "  (tree nodes " << info.tree_nodes << ", "
    << info.memory_bytes / (1024.0 * 1024.0) << " MiB)\n"
    << "occupied volume:     " << info.occupied_volume_m3 << " m^3  (p > "
    << info.thresholds.p_threshold << ")\n"
    << "reliable volume:     " << info.reliable_volume_m3 << " m^3  (p > "
    << info.thresholds.p_threshold << ", R > " << info.thresholds.reliability_min << ")\n"
    << "inferred free:       " << info.free_volume_m3 << " m^3  (p < P_o / 2)\n"
    << "frames accumulated:  " << info.frames_accumulated;
  if (info.frames_accumulated > 0) s << "  (" << info.first_frame << " ... " << info.last_frame << ")";
  s << "\n";
  return s.str();
}

}  // namespace obscura
