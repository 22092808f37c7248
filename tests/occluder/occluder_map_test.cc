// SPDX-License-Identifier: Apache-2.0
/// @file occluder_map_test.cc
/// @brief Persistence and accumulation algebra of the occluder map on the analytic pillar walk:
///        save/load, continuing a run, frame-order independence, split/merge, exports, bad input.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <openvdb/openvdb.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include "obscura/core/error.h"
#include "obscura/occluder/occluder_export.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occluder_model.h"
#include "occluder/occluder_octree.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;
using testing::SharedPillarWalk;

fs::path TestDirPath() {
  return fs::temp_directory_path() / ("obscura_occluder_test_" + std::to_string(::getpid()));
}

fs::path TestDir() {
  const fs::path dir = TestDirPath();
  fs::create_directories(dir);
  return dir;
}

/// Removes this process's temporary folder after the last test (ctest runs one process per
/// case or per suite; each has its own folder).
class RemoveTestDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(TestDirPath(), ec);
  }
};
const auto* const kRemoveTestDir = ::testing::AddGlobalTestEnvironment(new RemoveTestDir);

OccluderMap NewMap() {
  OccluderMapOptions options;
  options.resolution_m = SharedPillarWalk().scene.volume.voxel_size_m;
  return OccluderMap(options, SharedPillarWalk().scene.num_cameras);
}

OccluderIntegrator& Integrator() {
  static OccluderIntegrator integrator(SharedPillarWalk().scene.cameras, SharedPillarWalk().scene.volume,
                                       SharedPillarWalk().scene.volume.voxel_size_m);
  return integrator;
}

void RunFrames(const std::vector<int>& frames, OccluderMap* map) {
  const auto& walk = SharedPillarWalk();
  for (int f : frames) Integrator().IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, map);
}

std::vector<int> Range(int first, int last) {
  std::vector<int> v;
  for (int f = first; f <= last; ++f) v.push_back(f);
  return v;
}

const int kLast = 5;  // frames 0 ... 5: a quarter orbit keeps the tests fast

/// One run over frames 0 ... kLast (computed once).
const OccluderMap& OneRun() {
  static const OccluderMap map = [] {
    OccluderMap m = NewMap();
    RunFrames(Range(0, kLast), &m);
    return m;
  }();
  return map;
}

TEST(OccluderMap, ContinuingFromASavedMapEqualsOneRun) {
  const OccluderMap& one = OneRun();
  ASSERT_GT(one.NumVoxels(), 1000);
  OccluderMap first = NewMap();
  RunFrames(Range(0, 2), &first);
  const fs::path path = TestDir() / "first.ot";
  first.Save(path);
  OccluderMap continued = OccluderMap::Load(path);
  EXPECT_TRUE(continued.SameState(first));
  RunFrames(Range(3, kLast), &continued);
  EXPECT_TRUE(continued.SameState(one));
  // And the saved result round-trips exactly too.
  continued.Save(TestDir() / "all.ot");
  EXPECT_TRUE(OccluderMap::Load(TestDir() / "all.ot").SameState(one));
}

TEST(OccluderMap, FrameOrderDoesNotChangeTheMap) {
  const OccluderMap& forward = OneRun();
  std::vector<int> shuffled = Range(0, kLast);
  std::mt19937 rng(0);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  OccluderMap other = NewMap();
  RunFrames(shuffled, &other);
  EXPECT_TRUE(other.SameState(forward));
}

TEST(OccluderMap, MergeOfDisjointFrameSetsEqualsOneRun) {
  const OccluderMap& one = OneRun();
  OccluderMap even = NewMap(), odd = NewMap();
  for (int f = 0; f <= kLast; ++f) RunFrames({f}, f % 2 ? &odd : &even);
  even.Merge(odd);
  EXPECT_TRUE(even.SameState(one));
  EXPECT_EQ(even.frames(), Range(0, kLast));
}

/// The volume classes straight from the public per-voxel state (ForEachVoxel / StateOf), not
/// from the counting code that the tracker shares with CountVolumes.
OccluderVolumeCounts CountFromVoxelStates(const OccluderMap& map, const OccluderThresholds& t) {
  OccluderVolumeCounts c;
  const double p_free = 0.5 * map.options().model.p_occluder_prior;
  map.ForEachVoxel([&](const Eigen::Vector3i&, const OccluderVoxelState& s) {
    ++c.voxels;
    if (s.p_occluder > t.p_threshold) {
      ++c.occupied;
      if (s.reliability > t.reliability_min) ++c.reliable;
    }
    if (s.p_occluder < p_free) ++c.free;
  });
  return c;
}

TEST(OccluderMap, TrackedVolumesEqualAFullCountAfterEveryUpdateAndMerge) {
  // The per-frame volume series of reconstruct reads the tracked counts instead of walking the
  // tree; they must equal a walk at every step, also across a merge and with a stricter
  // threshold pair than the default.
  for (const OccluderThresholds t : {OccluderThresholds{}, OccluderThresholds{0.3, 0.5}}) {
    OccluderMap map = NewMap(), odd = NewMap();
    map.TrackVolumes(t);
    EXPECT_EQ(*map.TrackedVolumes(), map.CountVolumes(t));
    for (int f = 0; f <= kLast; f += 2) {
      RunFrames({f}, &map);
      EXPECT_EQ(*map.TrackedVolumes(), map.CountVolumes(t)) << "frame " << f;
      EXPECT_EQ(*map.TrackedVolumes(), CountFromVoxelStates(map, t)) << "frame " << f;
    }
    for (int f = 1; f <= kLast; f += 2) RunFrames({f}, &odd);
    map.Merge(odd);
    const OccluderVolumeCounts c = map.CountVolumes(t);
    EXPECT_EQ(*map.TrackedVolumes(), c);
    EXPECT_EQ(c, CountFromVoxelStates(map, t));
    EXPECT_GT(c.occupied, 0);
    EXPECT_GT(c.reliable, 0);  // the reliability branch of the classes is exercised
    EXPECT_GT(c.free, 0);
    EXPECT_EQ(c.voxels, map.NumVoxels());
  }
  EXPECT_FALSE(NewMap().TrackedVolumes().has_value());
}

/// R (eq. 12, ReliabilityFromViewMaxima) straight from its definition, over per-frame lists of
/// (P_Ĝ, P_Ǧ, m) per view: each view's best (1 - P_Ĝ) P_Ǧ (at the map's 1/255 quantum) scaled by
/// P_d and capped at 1, times 1 - its best see-through (1 - P_Ĝ) P_Ǧ m scaled and capped the same
/// way, averaged over the views that ever observed X with something behind it, with at least
/// kReliabilityMinViews in the denominator.
double BruteForceReliability(const std::vector<std::vector<ViewObservation>>& frames, int views,
                             double p_detect) {
  double sum = 0;
  int observing = 0;
  for (int i = 0; i < views; ++i) {
    double best = 0, best_see = 0;
    for (const auto& f : frames) {
      best = std::max(best, std::round(255.0 * (1.0 - f[i].p_front) * f[i].p_back) / 255.0);
      best_see = std::max(best_see, std::round(255.0 * (1.0 - f[i].p_front) * f[i].p_back *
                                               f[i].foreground_share) / 255.0);
    }
    if (best == 0) continue;
    ++observing;
    sum += std::min(1.0, best / p_detect) * (1.0 - std::min(1.0, best_see / p_detect));
  }
  return sum / std::max(observing, kReliabilityMinViews);
}

TEST(OccluderMap, ReliabilityEqualsABruteForceOverRandomObservationsAcrossMergeAndReload) {
  // Random viewing lines for 40 voxels over 12 frames of a 9-camera rig; views that never have a
  // dynamic object behind X (P_Ǧ = 0) are common, as on plaza, and a view sees through X
  // (foreground share m > 0) in a few frames. The map built in two halves, saved, reloaded and
  // merged must give the brute-force R (with the see-through discount) for every voxel.
  const int kViews = 9, kVoxels = 40, kFrames = 12;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OccluderMapOptions options;
  std::vector<std::vector<std::vector<ViewObservation>>> obs(kVoxels);  // [voxel][frame][view]
  std::vector<double> observe_p(kVoxels);
  for (int x = 0; x < kVoxels; ++x) observe_p[x] = u01(rng);
  OccluderMap first(options, kViews), second(options, kViews);
  for (int f = 0; f < kFrames; ++f) {
    OccluderMap& map = f < kFrames / 2 ? first : second;
    map.BeginFrame(f);
    for (int x = 0; x < kVoxels; ++x) {
      std::vector<ViewObservation> views(kViews);
      std::vector<uint8_t> q(kViews), see(kViews);
      for (int i = 0; i < kViews; ++i) {
        const double m = u01(rng) < 0.05 ? u01(rng) : 0.0;  // rarely seen through
        if (u01(rng) < observe_p[x]) views[i] = {u01(rng) < 0.5 ? 0.0 : u01(rng), options.model.p_detect * u01(rng), m};
        q[i] = static_cast<uint8_t>(255.0 * ReliabilityTerm(views[i]) + 0.5);
        see[i] = static_cast<uint8_t>(255.0 * SeeThroughTerm(views[i]) + 0.5);
      }
      obs[x].push_back(views);
      map.AddEvidence(Eigen::Vector3i(x, 0, 0), 0, kViews, q.data(), see.data());
    }
  }
  first.Save(TestDir() / "reliability_first.ot");
  OccluderMap map = OccluderMap::Load(TestDir() / "reliability_first.ot");
  map.Merge(second);
  int reliable = 0, floor_limited = 0, seen_through = 0;
  for (int x = 0; x < kVoxels; ++x) {
    const double expected = BruteForceReliability(obs[x], kViews, options.model.p_detect);
    EXPECT_NEAR(map.Reliability(Eigen::Vector3i(x, 0, 0)), expected, 1e-12) << "voxel " << x;
    reliable += expected > 0.8;
    floor_limited += expected > 0 && expected <= 2.0 / 3.0 + 1e-12;
    std::vector<std::vector<ViewObservation>> opaque = obs[x];  // the same without see-through
    for (auto& f : opaque)
      for (auto& v : f) v.foreground_share = 0;
    seen_through += expected < BruteForceReliability(opaque, kViews, options.model.p_detect) - 1e-3;
  }
  EXPECT_GT(reliable, 0);        // the random set covers both sides of the 0.8 threshold
  EXPECT_GT(floor_limited, 0);
  EXPECT_GT(seen_through, 0);    // and voxels whose R the see-through maxima lower
}

TEST(OccluderMap, ReliabilityNeedsFourFullyCorroboratedViewsAndIgnoresViewsThatNeverObserved) {
  // A corroborated line carries at most P_Ǧ = P_d: four such views, unobstructed, give R = 1
  // whatever the other five cameras (which never had anyone behind X) did; three give 3/4 < 0.8
  // (the inferable minimum needs one confirming view, occluder_model.h kReliabilityMinViews).
  OccluderMapOptions options;
  const double pd = options.model.p_detect;
  const uint8_t full = static_cast<uint8_t>(255.0 * pd + 0.5);
  OccluderMap map(options, 9);
  map.BeginFrame(0);
  const uint8_t four[9] = {full, full, full, 0, full, 0, 0, 0, 0};
  const uint8_t three[9] = {full, 0, full, 0, 0, full, 0, 0, 0};
  const uint8_t half[9] = {full, full, full, static_cast<uint8_t>(full / 2), full, 0, 0, 0, 0};
  map.AddEvidence({0, 0, 0}, 0, 9, four);
  map.AddEvidence({1, 0, 0}, 0, 9, three);
  map.AddEvidence({2, 0, 0}, 0, 9, half);
  EXPECT_DOUBLE_EQ(map.Reliability({0, 0, 0}), 1.0);
  EXPECT_NEAR(map.Reliability({1, 0, 0}), 3.0 / 4.0, 1e-12);
  EXPECT_LT(map.Reliability({1, 0, 0}), 0.8);
  EXPECT_NEAR(map.Reliability({2, 0, 0}), (4.0 + (full / 2) / (255.0 * pd)) / 5.0, 1e-12);
  EXPECT_GT(map.Reliability({2, 0, 0}), 0.8);
  EXPECT_EQ(map.Reliability({3, 0, 0}), 0.0);  // no evidence at all
  // One of the four views of voxel 0 sees the person through it in a later frame (m = 1): its
  // contribution goes, n_obs stays 4, R = 3/4 (not reliable); the state counts that view.
  map.BeginFrame(1);
  const uint8_t see_one[9] = {0, full, 0, 0, 0, 0, 0, 0, 0};
  map.AddEvidence({0, 0, 0}, 0, 9, four, see_one);
  EXPECT_NEAR(map.Reliability({0, 0, 0}), 3.0 / 4.0, 1e-12);
  EXPECT_EQ(map.Find({0, 0, 0})->views_seen_through, 1);
  EXPECT_EQ(map.Find({1, 0, 0})->views_seen_through, 0);
}

TEST(OccluderMap, ChunkInsertionEqualsVoxelByVoxelOnAnUnalignedLattice) {
  // AddEvidenceChunk (per 16^3 tree block, block rows in parallel) against AddEvidence voxel by
  // voxel: random evidence on a lattice whose origin is not a multiple of 16 and straddles 0, in
  // chunks that cut block rows, over three frames, with volume tracking on.
  const Eigen::Vector3i index_min(-37, -21, -5), dims(70, 41, 35);
  const int views = 7;
  OccluderMapOptions options;
  options.resolution_m = 0.05;
  OccluderMap batched(options, views), reference(options, views);
  const OccluderThresholds t{0.3, 0.2};
  batched.TrackVolumes(t);
  reference.TrackVolumes(t);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0, 1);
  const long nx = dims.x(), rows = static_cast<long>(dims.y()) * dims.z();
  for (int frame = 0; frame < 3; ++frame) {
    batched.BeginFrame(frame);
    reference.BeginFrame(frame);
    const long rows_per_chunk = 97 + 211 * frame;  // cuts block rows at different places
    for (long r0 = 0; r0 < rows; r0 += rows_per_chunk) {
      const long r1 = std::min(rows, r0 + rows_per_chunk), n = (r1 - r0) * nx;
      std::vector<int64_t> e(n);
      std::vector<uint8_t> has(n, 0), seen(n), rel(static_cast<size_t>(n) * views), row_any(r1 - r0, 0);
      for (long q = 0; q < n; ++q) {
        if (uni(rng) > 0.3) continue;
        has[q] = 1;
        row_any[q / nx] = 1;
        e[q] = OccluderMap::QuantizeLogOdds(4.0 * (uni(rng) - 0.6));
        seen[q] = static_cast<uint8_t>(3 + rng() % (views - 2));
        for (int v = 0; v < views; ++v) rel[q * views + v] = static_cast<uint8_t>(uni(rng) < 0.5 ? 0 : rng() % 256);
        const long idx = r0 * nx + q;
        const Eigen::Vector3i ijk = index_min + Eigen::Vector3i(static_cast<int>(idx % nx),
                                                                static_cast<int>((idx / nx) % dims.y()),
                                                                static_cast<int>(idx / nx / dims.y()));
        reference.AddEvidence(ijk, e[q], seen[q], rel.data() + q * views);
      }
      OccluderEvidenceChunk c;
      c.index_min = index_min;
      c.dims = dims;
      c.first_row = r0;
      c.num_rows = r1 - r0;
      c.evidence_q = e.data();
      c.has_evidence = has.data();
      c.views_seen = seen.data();
      c.reliability_q = rel.data();
      c.row_any = row_any.data();
      const long added = batched.AddEvidenceChunk(c, /*threaded=*/frame != 1);
      EXPECT_EQ(added, std::count(has.begin(), has.end(), uint8_t{1}));
    }
    ASSERT_TRUE(batched.SameState(reference)) << "frame " << frame;
    EXPECT_EQ(*batched.TrackedVolumes(), batched.CountVolumes(t));
    EXPECT_EQ(*batched.TrackedVolumes(), *reference.TrackedVolumes());
    EXPECT_EQ(batched.tree().size(), batched.tree().calcNumNodes());
    EXPECT_EQ(batched.tree().size(), reference.tree().size());
  }
  EXPECT_GT(batched.NumVoxels(), 20000);
}

TEST(OccluderMap, TheMemoryBudgetCoarsensTheResolutionByPowersOfTwo) {
  VolumeSpec courtyard;  // 40 x 40 x 4 m
  courtyard.min_m = Eigen::Vector3d(-20, -20, 0);
  courtyard.max_m = Eigen::Vector3d(20, 20, 4);
  // 4 cm: 1001 x 1001 x 101 lattice voxels x 112 B = 10.7 GiB; 8 cm: 501 x 501 x 51 -> 1.34 GiB,
  // within the default budget (1536 MiB), not within the session-6 one (1024 MiB).
  const double default_mb = OccluderMapOptions{}.max_map_mb;
  EXPECT_DOUBLE_EQ(BudgetedResolution(courtyard, 0.04, default_mb), 0.08);
  EXPECT_DOUBLE_EQ(BudgetedResolution(courtyard, 0.04, 1024), 0.16);
  EXPECT_DOUBLE_EQ(BudgetedResolution(courtyard, 0.04, 16384), 0.04);
  EXPECT_DOUBLE_EQ(BudgetedResolution(courtyard, 0.04, 0), 0.04);  // no budget
  EXPECT_DOUBLE_EQ(BudgetedResolution(courtyard, 0.04, 200), 0.16);  // 251 x 251 x 26 -> 175 MiB
  VolumeSpec plaza;  // 6 x 6 x 2.2 m: 151 x 151 x 56 x 112 B = 136 MiB, fits
  plaza.min_m = Eigen::Vector3d(-3, -3, 0);
  plaza.max_m = Eigen::Vector3d(3, 3, 2.2);
  EXPECT_DOUBLE_EQ(BudgetedResolution(plaza, 0.04, default_mb), 0.04);
  // The chosen lattice fits the budget and the next finer one does not.
  for (double mb : {10.0, 100.0, 1000.0}) {
    VolumeSpec l = courtyard;
    l.voxel_size_m = BudgetedResolution(courtyard, 0.04, mb);
    EXPECT_LE(static_cast<double>(l.VoxelCount()) * OccluderMap::kBytesPerVoxel, mb * 1024 * 1024);
    l.voxel_size_m /= 2;
    EXPECT_GT(static_cast<double>(l.VoxelCount()) * OccluderMap::kBytesPerVoxel, mb * 1024 * 1024);
  }
  OccluderMapOptions bad;
  bad.max_map_mb = -1;
  EXPECT_FALSE(bad.Check(nullptr));
}

TEST(OccluderMap, BytesPerVoxelBoundsTheTreeOfADenseBlock) {
  // A dense 32^3 block of leaves: OctoMap's own accounting of nodes and child arrays (no malloc
  // headers) per voxel must stay below the budget's figure, which adds the headers.
  OccluderMapOptions options;
  OccluderMap map(options, 12);
  map.BeginFrame(0);
  const std::vector<uint8_t> rel(12, 9);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) map.AddEvidence(Eigen::Vector3i(i, j, k), 1, 3, rel.data());
  const double per_voxel = static_cast<double>(map.tree().memoryUsage()) / map.NumVoxels();
  EXPECT_GT(per_voxel, 0.8 * OccluderMap::kBytesPerVoxel - 16);  // the figure is not far off
  EXPECT_LE(per_voxel, OccluderMap::kBytesPerVoxel);
}

TEST(OccluderMap, RejectsDoubleCountedFrames) {
  OccluderMap a = NewMap(), b = NewMap();
  RunFrames({0, 1}, &a);
  RunFrames({1, 2}, &b);
  const auto& walk = SharedPillarWalk();
  EXPECT_THROW(Integrator().IntegrateLattice(walk.hull[1], walk.foreground_share[1], 1, &a), InputError);
  EXPECT_THROW(a.Merge(b), InputError);
  OccluderMapOptions other;
  other.resolution_m = 0.08;
  OccluderMap coarse(other, walk.scene.num_cameras);
  EXPECT_THROW(a.Merge(coarse), InputError);
  EXPECT_THROW(Integrator().IntegrateLattice(walk.hull[3], walk.foreground_share[3], 3, &coarse), InputError);
}

TEST(OccluderMap, LoadRejectsForeignAndCorruptFiles) {
  const fs::path dir = TestDir();
  { std::ofstream(dir / "garbage.ot") << "not an octree\n"; }
  EXPECT_THROW(OccluderMap::Load(dir / "garbage.ot"), InputError);
  EXPECT_THROW(OccluderMap::Load(dir / "missing.ot"), InputError);
  octomap::OcTree plain(0.05);
  plain.updateNode(octomap::point3d(0.1f, 0.1f, 0.1f), true);
  plain.write((dir / "plain.ot").string());
  EXPECT_THROW(OccluderMap::Load(dir / "plain.ot"), InputError);
  OccluderMap map = NewMap();
  RunFrames({0, 1}, &map);
  map.Save(dir / "full.ot");
  const auto size = fs::file_size(dir / "full.ot");
  fs::copy_file(dir / "full.ot", dir / "cut.ot", fs::copy_options::overwrite_existing);
  fs::resize_file(dir / "cut.ot", size / 2);
  EXPECT_THROW(OccluderMap::Load(dir / "cut.ot"), InputError);
}

/// Bytes of the provenance block of format version 3 (known, p_dynamic_min, min_views,
/// corroborate, p_view_miss, volume min and max, rig fingerprint).
constexpr size_t kProvenanceBytes = 1 + 8 + 4 + 1 + 8 + 6 * 8 + 8;

/// Rewrites an occluder.ot of format version 3 as version `version`: versions 1 and 2 lose the
/// provenance block, version 1 also every node payload's see-through maxima (the 48-byte layout
/// of sessions <= 6); other versions only get the number patched. Parses the file layout of
/// occluder_octree.cc: OctoMap's text header up to "data\n", the metadata block (magic, version,
/// 6 doubles, 2 int32, uint64 frame count, frames, provenance), then the nodes depth first
/// (payload, child mask byte).
std::string RewriteAsVersion(const std::string& v2, uint32_t version) {
  const size_t data = v2.find("data\n");
  EXPECT_NE(data, std::string::npos);
  size_t pos = data + 5;
  const size_t version_at = pos + 16;
  uint64_t num_frames = 0;
  const size_t frames_count_at = version_at + 4 + 6 * sizeof(double) + 2 * sizeof(int32_t);
  std::memcpy(&num_frames, v2.data() + frames_count_at, sizeof(num_frames));
  pos = frames_count_at + sizeof(num_frames) + num_frames * sizeof(int32_t);
  std::string out = v2.substr(0, pos);
  std::memcpy(&out[version_at], &version, sizeof(version));
  if (version > 2) return out + v2.substr(pos);
  pos += kProvenanceBytes;
  if (version == 2) return out + v2.substr(pos);
  std::function<void(int)> copy_node = [&](int depth) {
    out.append(v2, pos, kOccluderVoxelDataV1Bytes);
    pos += sizeof(OccluderVoxelData);
    const unsigned char children = static_cast<unsigned char>(v2[pos]);
    out.push_back(v2[pos++]);
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) copy_node(depth + 1);
  };
  copy_node(0);
  EXPECT_EQ(pos, v2.size());
  return out;
}

TEST(OccluderMap, MapsOfFormatVersionOneLoadWithoutSeeThroughAndUnknownVersionsAreRejected) {
  const fs::path dir = TestDir();
  OccluderMap map = NewMap();
  RunFrames({0, 1, 2, 3, 4, 5}, &map);
  map.Save(dir / "v2.ot");
  std::string v2;
  {
    std::ifstream in(dir / "v2.ot", std::ios::binary);
    v2.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  { std::ofstream(dir / "v1.ot", std::ios::binary) << RewriteAsVersion(v2, 1); }
  { std::ofstream(dir / "v99.ot", std::ios::binary) << RewriteAsVersion(v2, 99); }
  { std::ofstream(dir / "v2_old.ot", std::ios::binary) << RewriteAsVersion(v2, 2); }
  const OccluderMap v2_old = OccluderMap::Load(dir / "v2_old.ot");
  EXPECT_TRUE(v2_old.SameState(map)) << "version 2 differs from 3 only by the provenance block";
  EXPECT_FALSE(v2_old.provenance().known);
  const OccluderMap v1 = OccluderMap::Load(dir / "v1.ot");
  EXPECT_EQ(v1.frames(), map.frames());
  // The old map is the new one with every see-through maximum unknown (0): the same log-odds and
  // opportunities, and R without the see-through discount (>= the new R everywhere).
  long voxels = 0, discounted = 0;
  const double pd = map.options().model.p_detect;
  map.tree().ForEachLeaf([&](const octomap::OcTreeKey& key, const OccluderVoxelData& d) {
    if (d.frames_with_evidence == 0) return;
    const OccluderOcTreeNode* node = v1.tree().search(key);
    ASSERT_NE(node, nullptr);
    OccluderVoxelData expected = d;
    std::fill(std::begin(expected.view_see_through_max), std::end(expected.view_see_through_max), uint8_t{0});
    EXPECT_TRUE(node->getValue() == expected);
    const double r_old = ReliabilityFromViewMaxima(d.view_reliability_max, OccluderMap::kMaxViews, pd);
    const double r_new = ReliabilityFromViewMaxima(d.view_reliability_max, d.view_see_through_max,
                                                   OccluderMap::kMaxViews, pd);
    EXPECT_LE(r_new, r_old + 1e-12);
    discounted += r_new < r_old - 1e-9;
    ++voxels;
  });
  EXPECT_EQ(v1.NumVoxels(), voxels);
  EXPECT_GT(discounted, 0);  // the pillar walk has seen-through views
  try {
    OccluderMap::Load(dir / "v99.ot");
    ADD_FAILURE() << "version 99 loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("v99.ot"), std::string::npos) << e.what();
  }
  // A version-1 map continues and merges like any other (see-through maxima start at 0).
  OccluderMap continued = OccluderMap::Load(dir / "v1.ot");
  RunFrames({6, 7}, &continued);
  EXPECT_EQ(continued.frames().size(), 8u);
}

TEST(OccluderMap, EmptyMapRoundTripsWithItsMetadata) {
  OccluderMap map = NewMap();
  map.BeginFrame(7);
  map.Save(TestDir() / "empty.ot");
  const OccluderMap loaded = OccluderMap::Load(TestDir() / "empty.ot");
  EXPECT_EQ(loaded.frames(), std::vector<int>{7});
  EXPECT_EQ(loaded.NumVoxels(), 0);
  EXPECT_DOUBLE_EQ(loaded.Probability(Eigen::Vector3i(1, 2, 3)), loaded.options().model.p_occluder_prior);
}

TEST(OccluderIntegrator, FloatGridAndLatticeInputsGiveTheSameMap) {
  const auto& walk = SharedPillarWalk();
  const double res = walk.scene.volume.voxel_size_m;
  OccluderMap from_lattice = NewMap(), from_grid = NewMap();
  for (int f : {0, 3}) {
    Integrator().IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &from_lattice);
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(res));
    auto acc = grid->getAccessor();
    for (long idx = 0; idx < Integrator().NumVoxels(); ++idx)
      if (walk.hull[f][idx] >= 0.01f) {
        const Eigen::Vector3i ijk = Integrator().IjkOf(idx);
        acc.setValue(openvdb::Coord(ijk.x(), ijk.y(), ijk.z()), walk.hull[f][idx]);
      }
    const OccluderUpdateSummary s = Integrator().Integrate(*grid, walk.foreground_share[f], f, &from_grid);
    EXPECT_GT(s.voxels_updated, 0) << s.message;
  }
  EXPECT_TRUE(from_grid.SameState(from_lattice));
}

TEST(OccluderIntegrator, ChunkedEvidenceGivesTheSameMapWithBoundedScratch) {
  // The evidence is computed and added chunk by chunk (whole lattice rows); one row per chunk and
  // an odd chunk size must give exactly the single-chunk map; the per-voxel scratch (9 + V bytes
  // per voxel of a chunk) shrinks to one row's.
  const auto& walk = SharedPillarWalk();
  const long n_vox = Integrator().NumVoxels();
  OccluderIntegratorOptions whole, one_row, odd;
  whole.chunk_voxels = n_vox;
  one_row.chunk_voxels = 1;
  odd.chunk_voxels = 7777;
  const double res = walk.scene.volume.voxel_size_m;
  OccluderIntegrator a(walk.scene.cameras, walk.scene.volume, res, whole);
  OccluderIntegrator b(walk.scene.cameras, walk.scene.volume, res, one_row);
  OccluderIntegrator c(walk.scene.cameras, walk.scene.volume, res, odd);
  OccluderMap ma = NewMap(), mb = NewMap(), mc = NewMap();
  long updated = 0;
  for (int f : {1, 4}) {
    updated += a.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &ma).voxels_updated;
    const OccluderUpdateSummary sb = b.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &mb);
    c.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &mc);
    EXPECT_GT(sb.inferable_voxels, 0);
  }
  EXPECT_GT(updated, 1000);
  EXPECT_TRUE(ma.SameState(mb));
  EXPECT_TRUE(ma.SameState(mc));
  const size_t views = static_cast<size_t>(walk.scene.num_cameras);
  ASSERT_LT(b.ScratchBytes(), a.ScratchBytes());
  EXPECT_GE(static_cast<double>(a.ScratchBytes() - b.ScratchBytes()), 0.9 * n_vox * (9 + views))
      << "scratch: one chunk " << a.ScratchBytes() << " bytes, one-row chunks " << b.ScratchBytes();
}

TEST(OccluderIntegrator, SerialAndThreadedRunsAgreeExactly) {
  const auto& walk = SharedPillarWalk();
  OccluderIntegratorOptions serial;
  serial.threaded = false;
  OccluderIntegrator one_thread(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m, serial);
  OccluderMap a = NewMap(), b = NewMap();
  for (int f : {2, 5}) {
    one_thread.IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &a);
    Integrator().IntegrateLattice(walk.hull[f], walk.foreground_share[f], f, &b);
  }
  EXPECT_TRUE(a.SameState(b));
}

TEST(OccluderIntegrator, NothingDynamicMeansNoUpdate) {
  const auto& walk = SharedPillarWalk();
  OccluderMap map = NewMap();
  const std::vector<float> empty(static_cast<size_t>(Integrator().NumVoxels()), 0.0f);
  const OccluderUpdateSummary s = Integrator().IntegrateLattice(empty, walk.foreground_share[0], 0, &map);
  EXPECT_EQ(s.voxels_updated, 0);
  EXPECT_EQ(map.NumVoxels(), 0);
  EXPECT_EQ(map.frames(), std::vector<int>{0});
}

TEST(OccluderIntegrator, VoxelsSeenByTooFewCamerasAreNotInferable) {
  const auto& walk = SharedPillarWalk();
  OccluderIntegratorOptions options;
  options.min_views = walk.scene.num_cameras + 1;
  OccluderIntegrator strict(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m, options);
  OccluderMap map = NewMap();
  const auto s = strict.IntegrateLattice(walk.hull[0], walk.foreground_share[0], 0, &map);
  EXPECT_EQ(s.inferable_voxels, 0);
  EXPECT_EQ(map.NumVoxels(), 0);
  // With the default (3), every updated voxel is seen by at least 3 cameras.
  OccluderMap normal = NewMap();
  RunFrames({0}, &normal);
  normal.ForEachVoxel([](const Eigen::Vector3i&, const OccluderVoxelState& st) { EXPECT_GE(st.views_seen, 3); });
}

TEST(OccluderIntegrator, BadForegroundMapsThrowAndLeaveTheMapUntouched) {
  const auto& walk = SharedPillarWalk();
  OccluderMap map = NewMap();
  std::vector<cv::Mat> shares = walk.foreground_share[0];
  shares[2] = cv::Mat(10, 10, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(Integrator().IntegrateLattice(walk.hull[0], shares, 0, &map), InputError);
  shares.pop_back();
  EXPECT_THROW(Integrator().IntegrateLattice(walk.hull[0], shares, 0, &map), InputError);
  EXPECT_TRUE(map.frames().empty());
  EXPECT_EQ(map.NumVoxels(), 0);
}

TEST(OccluderExport, BtOpensAsAPlainOcTreeWithTheOccupiedVoxels) {
  const OccluderMap& map = OneRun();
  const fs::path path = TestDir() / "occluder.bt";
  ExportOccluderBt(map, path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path.string()));
  EXPECT_DOUBLE_EQ(tree.getResolution(), map.resolution_m());
  long occupied_expected = 0, mismatches = 0;
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    const bool occ = s.p_occluder > 0.5;
    occupied_expected += occ;
    const octomap::OcTreeKey key(ijk.x() + 32768, ijk.y() + 32768, ijk.z() + 32768);
    const octomap::OcTreeNode* node = tree.search(key);
    if (!node || tree.isNodeOccupied(node) != occ) ++mismatches;
  });
  EXPECT_GT(occupied_expected, 0);
  EXPECT_EQ(mismatches, 0);
}

TEST(OccluderExport, VdbHoldsPOccluderWithPriorBackgroundAndReliability) {
  const OccluderMap& map = OneRun();
  const fs::path path = TestDir() / "occluder.vdb";
  ExportOccluderVdb(map, path);
  openvdb::initialize();
  openvdb::io::File file(path.string());
  file.open();
  auto p = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("p_occluder"));
  auto r = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("reliability"));
  file.close();
  ASSERT_TRUE(p && r);
  EXPECT_FLOAT_EQ(p->background(), static_cast<float>(map.options().model.p_occluder_prior));
  EXPECT_FLOAT_EQ(r->background(), 0.0f);
  const openvdb::Vec3d w = p->indexToWorld(openvdb::Coord(3, -2, 5));
  EXPECT_NEAR(w.x(), 3 * map.resolution_m(), 1e-12);
  EXPECT_NEAR(w.y(), -2 * map.resolution_m(), 1e-12);
  long checked = 0;
  auto pa = p->getConstAccessor();
  auto ra = r->getConstAccessor();
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (checked++ % 97) return;
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    EXPECT_FLOAT_EQ(pa.getValue(c), static_cast<float>(s.p_occluder));
    EXPECT_FLOAT_EQ(ra.getValue(c), static_cast<float>(s.reliability));
  });
  EXPECT_FLOAT_EQ(pa.getValue(openvdb::Coord(5000, 5000, 5000)), p->background());
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {

TEST(OccluderMap, ProvenanceIsSavedAndDifferencesAreNamed) {
  const fs::path dir = TestDir();
  OccluderMap map = NewMap();
  OccluderMapProvenance p;
  p.known = true;
  p.p_dynamic_min = 0.01;
  p.min_views = 3;
  p.corroborate = true;
  p.p_view_miss = 0.2;
  p.volume_min_m = {-1, -2, 0};
  p.volume_max_m = {1, 2, 2.5};
  p.rig_fingerprint = 0x1234567890abcdefull;
  map.SetProvenance(p);
  map.Save(dir / "provenance.ot");
  const OccluderMapProvenance back = OccluderMap::Load(dir / "provenance.ot").provenance();
  EXPECT_TRUE(back.known);
  EXPECT_EQ(back.Differences(p), "");
  EXPECT_EQ(back.rig_fingerprint, p.rig_fingerprint);
  OccluderMapProvenance other = p;
  other.min_views = 4;
  other.volume_max_m.z() = 3;
  const std::string d = p.Differences(other);
  EXPECT_NE(d.find("occluder.integrator.min_views 3 (map) vs 4 (this run)"), std::string::npos) << d;
  EXPECT_NE(d.find("volume.max z 2.5 (map) vs 3 (this run)"), std::string::npos) << d;
  other = p;
  other.rig_fingerprint = 1;
  EXPECT_NE(p.Differences(other).find("cameras"), std::string::npos);
  EXPECT_EQ(OccluderMapProvenance{}.Differences(p), "") << "an unknown provenance is not checked";
  // Merging maps of different known provenance is refused.
  OccluderMap a = NewMap(), b = NewMap();
  a.SetProvenance(p);
  b.SetProvenance(other);
  EXPECT_THROW(a.Merge(b), InputError);
}

}  // namespace
}  // namespace obscura
