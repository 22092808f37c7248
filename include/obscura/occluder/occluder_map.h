// SPDX-License-Identifier: Apache-2.0
/// @file occluder_map.h
/// @brief The persistent static-occluder map: accumulated log-odds of eq. (10) and the per-view
///        state of reliability R (eq. 12), in a custom OctoMap tree (occluder/occluder.ot).
///
/// Design. The posterior is a sum over frames in log-odds, logit p(O | all) = logit P_o +
/// Σ_t [log F_t(1) - log F_t(0)] (eq. 10, Sect. 3.1.5), so the map stores only the sum. To make
/// that sum exactly independent of frame order (and exactly mergeable across runs over disjoint
/// frame ranges), each frame's evidence is rounded to a fixed-point quantum of 2^-32 nats and
/// summed in 64-bit integers: integer addition is associative, float addition is not. There is no
/// clamping at all (OctoMap's default -2 ... 3.5 would make the sum order-dependent). Per view the
/// node keeps max_t (1 - P_Ĝ) P_Ǧ and the see-through max_t (1 - P_Ĝ) P_Ǧ m, quantized to 1/255
/// (a max of monotone-quantized values equals the quantized max, so this is exact too); R follows
/// from them (ReliabilityFromViewMaxima).
/// A voxel exists in the tree only once it received evidence; unknown space has the prior P_o.
/// Voxels seen by fewer than `min_views` cameras never receive evidence (not inferable).
///
/// Lattice: occluder voxel (i, j, k) has its centre at (i, j, k) * resolution_m (the convention
/// of shared/spec/outputs.md) and the OctoMap key (i, j, k) + 32768. OctoMap's own keyToCoord puts
/// that key's centre at (i + 0.5) * resolution_m, so generic OctoMap tools (octovis on the .bt)
/// show the map shifted by half a voxel; Obscura readers use the lattice convention.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/volume_spec.h"
#include "obscura/occluder/occluder_model.h"

namespace obscura {

struct OccluderMapOptions {
  /// Edge of an occluder voxel, metres (the map's own lattice, independent of the dynamic grid).
  double resolution_m = 0.04;
  /// The model constants; stored in the map, so a continued run uses the same ones.
  OccluderModelOptions model;
  /// Memory budget of a *new* map, MiB (0: none). When the worst case of the map, every lattice
  /// voxel of the volume holding a leaf (OccluderMap::kBytesPerVoxel each), exceeds it, the
  /// resolution is coarsened by powers of two until it fits (BudgetedResolution; a warning says
  /// so). Not stored in the map: a continued or resumed map keeps its own resolution.
  /// 1536 MiB (session 7; 1024 before the see-through maxima made a voxel 112 B instead of 76 B)
  /// keeps the resolutions of session 6: plaza 4 cm, courtyard 8 cm (1.37 GiB worst case).
  double max_map_mb = 1536;
  bool Check(std::string* error) const;
};

/// Where a map's evidence came from (format version 3): the integrator options that change the
/// evidence, the reconstruction volume and a fingerprint of the rig. A run that continues a map
/// checks them (a map from another scene, another volume or other integrator options would
/// silently mix incompatible evidence). `known` is false for maps of format <= 2 and for maps
/// built outside the pipeline (tests, merges of such maps); nothing is checked then.
struct OccluderMapProvenance {
  bool known = false;
  double p_dynamic_min = 0;     ///< OccluderIntegratorOptions::p_dynamic_min
  int32_t min_views = 0;        ///< OccluderIntegratorOptions::min_views
  bool corroborate = false;     ///< OccluderIntegratorOptions::corroborate
  double p_view_miss = 0;       ///< OccluderIntegratorOptions::p_view_miss
  Eigen::Vector3d volume_min_m = Eigen::Vector3d::Zero();  ///< the scene's volume box, world metres
  Eigen::Vector3d volume_max_m = Eigen::Vector3d::Zero();
  uint64_t rig_fingerprint = 0;  ///< FNV-1a of the camera names, K, R, t (9 significant digits)
  /// Empty if `other` matches; else what differs, e.g. "integrator min_views 3 (map) vs 4 (run)".
  std::string Differences(const OccluderMapProvenance& other) const;
};

/// The occluder resolution for a new map over `volume` (its voxel_size_m is ignored): the
/// requested `resolution_m`, doubled until lattice voxels x OccluderMap::kBytesPerVoxel <=
/// max_map_mb MiB (unchanged when max_map_mb is 0 or it fits already).
double BudgetedResolution(const VolumeSpec& volume, double resolution_m, double max_map_mb);

/// What the map knows about one voxel.
struct OccluderVoxelState {
  double evidence_log_odds = 0;  ///< Σ_t [log F_t(1) - log F_t(0)]
  double p_occluder = 0;         ///< sigmoid(logit P_o + evidence_log_odds)
  double reliability = 0;        ///< R of eq. (12), in [0, 1] (ReliabilityFromViewMaxima)
  int views_seen = 0;            ///< cameras that see the voxel
  int frames_with_evidence = 0;
  int views_seen_through = 0;    ///< observing views whose see-through maximum is > P_d / 2
};

/// Thresholds that define the conservative occluder: p(O) > p_threshold and R > reliability_min.
struct OccluderThresholds {
  double p_threshold = 0.5;
  double reliability_min = 0.8;  ///< Sect. 5.1.1 of the paper
};

struct OccluderMapInfo {
  double resolution_m = 0;
  int num_views = 0;
  double p_occluder_prior = 0;
  long voxels = 0;       ///< voxels with evidence (leaves of the tree)
  long tree_nodes = 0;   ///< all OctoMap nodes, inner ones included
  double occupied_volume_m3 = 0;  ///< p > p_threshold
  double reliable_volume_m3 = 0;  ///< p > p_threshold and R > reliability_min
  double free_volume_m3 = 0;      ///< p < P_o / 2 (inferred empty)
  long frames_accumulated = 0;
  int first_frame = -1, last_frame = -1;
  size_t memory_bytes = 0;
  OccluderThresholds thresholds;
};

/// Voxel counts by class (the volumes of OccluderMapInfo are these counts times resolution^3).
struct OccluderVolumeCounts {
  long voxels = 0;    ///< voxels with evidence
  long occupied = 0;  ///< p > p_threshold
  long reliable = 0;  ///< p > p_threshold and R > reliability_min
  long free = 0;      ///< p < P_o / 2
  bool operator==(const OccluderVolumeCounts& o) const {
    return voxels == o.voxels && occupied == o.occupied && reliable == o.reliable && free == o.free;
  }
};

/// One chunk of per-voxel evidence on a lattice, as the integrator computes it: whole lattice rows
/// r = k_off * dims.y + j_off (voxel index r * dims.x + i_off), rows first_row ... first_row +
/// num_rows - 1; arrays indexed from the chunk's first voxel.
struct OccluderEvidenceChunk {
  Eigen::Vector3i index_min = Eigen::Vector3i::Zero();  ///< ijk of lattice index 0
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();       ///< lattice voxels per axis
  long first_row = 0, num_rows = 0;
  const int64_t* evidence_q = nullptr;     ///< per voxel: quantized eq. (10) increment
  const uint8_t* has_evidence = nullptr;   ///< per voxel: 1 = add it (read only in row_any rows)
  const uint8_t* views_seen = nullptr;     ///< per voxel
  const uint8_t* reliability_q = nullptr;  ///< per voxel x num_views(): round(255 (1 - P_Ĝ) P_Ǧ)
  const uint8_t* row_any = nullptr;        ///< per row: some voxel of the row has evidence
  /// per voxel x num_views(): round(255 (1 - P_Ĝ) P_Ǧ m) (SeeThroughTerm); nullptr: all 0
  const uint8_t* see_through_q = nullptr;
};

nlohmann::json ToJson(const OccluderMapInfo& info);
std::string ToText(const OccluderMapInfo& info);

class OccluderOcTree;  // private: src/occluder/occluder_octree.h

class OccluderMap {
 public:
  /// Views the per-node reliability state can hold.
  static constexpr int kMaxViews = 32;
  /// Fixed-point quantum of the accumulated log-odds (nats).
  static constexpr double kLogOddsQuantum = 1.0 / 4294967296.0;  // 2^-32
  /// Bytes of one voxel of a dense map (what the budget max_map_mb counts): the leaf node
  /// (8-byte child pointer + 80-byte payload since format version 2, which added the 32 per-view
  /// see-through maxima), an eighth of its parent's child array (8 pointers) and the inner nodes
  /// above (~1/7 of a leaf's share again). Format version 1 (48-byte payload) was 76 B, measured
  /// 73.6 B on plaza; version 2 measures 109.8 B on a dense block (tests check <= this).
  static constexpr double kBytesPerVoxel = 112.0;

  /// A new, empty map for a rig of `num_views` cameras (1 ... kMaxViews). Throws InputError on
  /// invalid options.
  OccluderMap(const OccluderMapOptions& options, int num_views);
  ~OccluderMap();
  OccluderMap(OccluderMap&&) noexcept;
  OccluderMap& operator=(OccluderMap&&) noexcept;
  OccluderMap(const OccluderMap&) = delete;
  OccluderMap& operator=(const OccluderMap&) = delete;

  /// Reads an occluder.ot written by Save. Throws InputError naming the file if it is missing,
  /// not an Obscura occluder tree, or corrupt.
  static OccluderMap Load(const std::filesystem::path& path);
  /// Writes occluder.ot atomically (AbstractOcTree::write of the custom tree).
  void Save(const std::filesystem::path& path) const;

  const OccluderMapOptions& options() const { return options_; }
  double resolution_m() const { return options_.resolution_m; }
  int num_views() const { return num_views_; }
  /// Frames accumulated so far, ascending.
  const std::vector<int>& frames() const { return frames_; }
  bool HasFrame(int frame) const;
  const OccluderMapProvenance& provenance() const { return provenance_; }
  /// Stored with the map by Save (format version 3).
  void SetProvenance(const OccluderMapProvenance& p) { provenance_ = p; }

  // --- accumulation (used by OccluderIntegrator) ------------------------------------------
  /// Records that `frame` is being accumulated. Throws InputError if it already is.
  void BeginFrame(int frame);
  /// Adds one frame's evidence to voxel ijk. view_reliability_q: num_views() values
  /// round(255 (1 - P_Ĝ) P_Ǧ). Consecutive calls on nearby voxels share the tree path.
  void AddEvidence(const Eigen::Vector3i& ijk, int64_t evidence_q, int views_seen,
                   const uint8_t* view_reliability_q);
  /// The same with the per-view see-through terms view_see_through_q: num_views() values
  /// round(255 (1 - P_Ĝ) P_Ǧ m) (SeeThroughTerm; nullptr: all 0), kept as per-view maxima.
  void AddEvidence(const Eigen::Vector3i& ijk, int64_t evidence_q, int views_seen,
                   const uint8_t* view_reliability_q, const uint8_t* view_see_through_q);
  /// The same for every voxel of `chunk` with has_evidence (at most once each): the map ends up
  /// exactly as with AddEvidence voxel by voxel (tested). The tree is descended once per 16^3-voxel
  /// tree block (a depth-12 node), and the blocks of different (y, z) block rows are filled in
  /// parallel (`threaded`): their subtrees are disjoint, the shared nodes above are created under
  /// a lock. Returns the voxels updated. Throws InputError if the lattice exceeds the key range.
  long AddEvidenceChunk(const OccluderEvidenceChunk& chunk, bool threaded);
  static int64_t QuantizeLogOdds(double log_odds);
  static double DequantizeLogOdds(int64_t q) { return static_cast<double>(q) * kLogOddsQuantum; }

  // --- queries --------------------------------------------------------------------------
  std::optional<OccluderVoxelState> Find(const Eigen::Vector3i& ijk) const;
  /// p(O = 1 | all frames) at ijk (the prior where unknown).
  double Probability(const Eigen::Vector3i& ijk) const;
  double Reliability(const Eigen::Vector3i& ijk) const;
  /// Calls fn for every voxel with evidence, in tree order.
  void ForEachVoxel(const std::function<void(const Eigen::Vector3i& ijk,
                                             const OccluderVoxelState& state)>& fn) const;
  /// The same for the voxels with p(O) >= p_min only (a cheap log-odds test first; the full
  /// state with R only for those): what the occlusion prior's per-frame walk needs.
  void ForEachVoxelAbove(double p_min,
                         const std::function<void(const Eigen::Vector3i& ijk, const OccluderVoxelState& state)>& fn) const;
  /// The same with the per-view maxima of the voxel (kMaxViews values each, first num_views()
  /// used): round(255 ρ_i), ρ_i = max_t (1 - P_Ĝ) P_Ǧ, and round(255 σ_i), the see-through maxima.
  void ForEachVoxelWithViews(const std::function<void(const Eigen::Vector3i& ijk, const OccluderVoxelState& state,
                                                      const uint8_t* rho_q, const uint8_t* sigma_q)>& fn) const;
  long NumVoxels() const;
  OccluderMapInfo Info(const OccluderThresholds& thresholds = {}) const;
  /// Voxel counts by class: one walk over the tree (what Info uses).
  OccluderVolumeCounts CountVolumes(const OccluderThresholds& thresholds) const;
  /// Keeps voxel counts for `thresholds` up to date from now on: one walk now, then AddEvidence
  /// and Merge update them per touched voxel, so a per-frame volume series costs no tree walk.
  /// TrackedVolumes() == CountVolumes(thresholds) at all times (tested).
  void TrackVolumes(const OccluderThresholds& thresholds);
  /// The tracked counts; nullopt unless TrackVolumes was called.
  std::optional<OccluderVolumeCounts> TrackedVolumes() const;

  /// Adds the evidence of `other` (a run over a disjoint frame range of the same rig): sums the
  /// log-odds, takes the max of the per-view reliability maxima. Throws InputError if the
  /// resolution, view count or model differ, or if a frame was accumulated in both.
  void Merge(const OccluderMap& other);

  /// Exact equality of all state (tests): frames, options and every node's payload.
  bool SameState(const OccluderMap& other) const;

  OccluderOcTree& tree() { return *tree_; }
  const OccluderOcTree& tree() const { return *tree_; }

 private:
  OccluderMap() = default;
  OccluderMapOptions options_;
  int num_views_ = 0;
  std::vector<int> frames_;
  OccluderMapProvenance provenance_;
  std::unique_ptr<OccluderOcTree> tree_;
  std::optional<OccluderThresholds> tracked_thresholds_;
  OccluderVolumeCounts tracked_;
};

}  // namespace obscura
