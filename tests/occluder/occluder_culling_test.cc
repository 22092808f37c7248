// SPDX-License-Identifier: Apache-2.0
/// @file occluder_culling_test.cc
/// @brief Frustum culling of the occluder integrator (`cull_frusta`): the culled path gives the
///        identical map (OccluderMap::SameState) as visiting every lattice voxel, on the analytic
///        pillar walk, with the dynamic object at the volume boundary, with a camera that sees
///        nothing, and with lens distortion; the inferable count equals a per-voxel enumeration;
///        and the culled path visits far fewer voxels than the lattice holds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

using testing::SharedPillarWalk;

OccluderMap NewMap(int num_views) {
  OccluderMapOptions options;
  options.resolution_m = SharedPillarWalk().scene.volume.voxel_size_m;
  return OccluderMap(options, num_views);
}

struct Pair {
  OccluderMap culled, full;
  long updated = 0, visited = 0, lattice = 0, inferable = 0;
};

/// Integrates the same frames with and without culling. p_dynamic(frame) gives P_G on the
/// lattice, share(frame) the foreground shares.
Pair RunBoth(const std::vector<Camera>& cameras, const std::vector<int>& frames,
             const std::function<std::vector<float>(int)>& p_dynamic,
             const std::function<std::vector<cv::Mat>(int)>& share) {
  const auto& walk = SharedPillarWalk();
  const double res = walk.scene.volume.voxel_size_m;
  OccluderIntegratorOptions culled_options, full_options;
  full_options.cull_frusta = false;
  // The reference also takes the reference tree path: AddEvidence voxel by voxel, serially.
  full_options.batched_tree_insert = false;
  OccluderIntegrator culled(cameras, walk.scene.volume, res, culled_options);
  OccluderIntegrator full(cameras, walk.scene.volume, res, full_options);
  const int n = static_cast<int>(cameras.size());
  Pair out{NewMap(n), NewMap(n)};
  for (int f : frames) {
    const std::vector<float> p = p_dynamic(f);
    const std::vector<cv::Mat> m = share(f);
    const OccluderUpdateSummary a = culled.IntegrateLattice(p, m, f, &out.culled);
    const OccluderUpdateSummary b = full.IntegrateLattice(p, m, f, &out.full);
    EXPECT_EQ(a.voxels_updated, b.voxels_updated) << "frame " << f;
    EXPECT_GE(a.voxels_visited, a.voxels_updated);
    out.updated += a.voxels_updated;
    out.visited += a.voxels_visited;
    out.lattice += a.lattice_voxels;
    out.inferable = a.inferable_voxels;
  }
  return out;
}

std::vector<cv::Mat> WalkShare(int f) { return SharedPillarWalk().foreground_share[f]; }

TEST(OccluderCulling, PillarWalkGivesTheSameMapAsVisitingEveryVoxel) {
  const auto& walk = SharedPillarWalk();
  const Pair r = RunBoth(walk.scene.cameras, {0, 5, 11, 17},
                         [&](int f) { return walk.hull[f]; }, WalkShare);
  EXPECT_GT(r.updated, 1000);
  EXPECT_TRUE(r.culled.SameState(r.full));
  EXPECT_EQ(r.culled.NumVoxels(), r.full.NumVoxels());
}

TEST(OccluderCulling, InferableCountEqualsPerVoxelEnumeration) {
  const auto& walk = SharedPillarWalk();
  OccluderIntegrator integrator(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m);
  long inferable = 0;
  for (long idx = 0; idx < integrator.NumVoxels(); ++idx)
    if (integrator.ViewsSeen(idx) >= 3) ++inferable;
  EXPECT_GT(inferable, 0);
  EXPECT_EQ(integrator.InferableVoxels(), inferable);
}

TEST(OccluderCulling, SmallObjectAtTheVolumeBoundaryIsCulledExactly) {
  // A ball of dynamic cells centred on the volume's corner edge (x max, y min), cut by the
  // boundary: blocks at the lattice end are partial and the frusta leave the volume.
  const auto& walk = SharedPillarWalk();
  OccluderIntegrator probe(walk.scene.cameras, walk.scene.volume, walk.scene.volume.voxel_size_m);
  const double res = walk.scene.volume.voxel_size_m;
  const Eigen::Vector3d centre(walk.scene.volume.max_m.x(), walk.scene.volume.min_m.y(), 1.0);
  auto ball = [&](int) {
    std::vector<float> p(static_cast<size_t>(probe.NumVoxels()), 0.0f);
    for (long idx = 0; idx < probe.NumVoxels(); ++idx) {
      const Eigen::Vector3d x = probe.IjkOf(idx).cast<double>() * res;
      if ((x - centre).norm() < 0.25) p[idx] = 0.95f;
    }
    return p;
  };
  const Pair r = RunBoth(walk.scene.cameras, {2, 9}, ball, WalkShare);
  EXPECT_GT(r.updated, 100);
  EXPECT_TRUE(r.culled.SameState(r.full));
  // The work follows the frusta: far fewer voxels visited than the lattice holds.
  EXPECT_LT(r.visited, r.lattice / 2) << r.visited << " of " << r.lattice;
}

TEST(OccluderCulling, ACameraThatSeesNothingIsCulledExactly) {
  // Camera 3 is replaced by one above the volume looking up: it sees no lattice voxel.
  const auto& walk = SharedPillarWalk();
  std::vector<Camera> cameras = walk.scene.cameras;
  cameras[3] = testing::LookAtCamera(Eigen::Vector3d(0, 0, 6), Eigen::Vector3d(0.1, 0, 12),
                                     walk.scene.width, walk.scene.height, walk.scene.focal_px, "up");
  const Pair r = RunBoth(cameras, {4, 13}, [&](int f) { return walk.hull[f]; }, WalkShare);
  EXPECT_GT(r.updated, 1000);
  EXPECT_TRUE(r.culled.SameState(r.full));
  OccluderIntegrator probe(cameras, walk.scene.volume, walk.scene.volume.voxel_size_m);
  long inferable = 0;
  for (long idx = 0; idx < probe.NumVoxels(); ++idx) {
    EXPECT_LT(probe.ViewsSeen(idx), 8) << "camera 'up' sees no voxel";
    if (probe.ViewsSeen(idx) >= 3) ++inferable;
  }
  EXPECT_EQ(r.inferable, inferable);
}

TEST(OccluderCulling, DistortedCamerasAreCulledExactly) {
  // Lens distortion: the pixel boxes fall back to the whole image; the map is still identical.
  const auto& walk = SharedPillarWalk();
  std::vector<Camera> cameras = walk.scene.cameras;
  for (size_t i = 0; i < cameras.size(); i += 2) {
    cameras[i].dist[0] = -0.2;
    cameras[i].dist[1] = 0.05;
  }
  const Pair r = RunBoth(cameras, {6}, [&](int f) { return walk.hull[f]; }, WalkShare);
  EXPECT_GT(r.updated, 1000);
  EXPECT_TRUE(r.culled.SameState(r.full));
}

}  // namespace
}  // namespace obscura
