// SPDX-License-Identifier: Apache-2.0
/// @file view_occlusion_test.cc
/// @brief BuildViewOcclusion (occlusion_prior.h): per view and pixel, the camera depth of the
///        nearest reliable occluder voxel and its p(O), against (1) the brute-force enumeration of
///        every reliable voxel per pixel with the shared footprint definition (exact), and (2) a
///        ray marched through every pixel's centre (agrees up to footprint discretization).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"
#include "obscura/occluder/view_depth_buffer.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

constexpr double kRes = 0.05;
constexpr int kViews = 5;

std::vector<Camera> Rig() {
  std::vector<Camera> cams;
  for (int i = 0; i < kViews - 1; ++i) {
    const double a = 2 * M_PI * i / (kViews - 1) + 0.3;
    cams.push_back(testing::LookAtCamera(Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.6),
                                         Eigen::Vector3d(0, 0, 0.6), 120, 90, 110,
                                         "c" + std::to_string(i)));
  }
  // The last camera looks away from the map: its entry must be Empty().
  cams.push_back(testing::LookAtCamera(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(8, 0, 1), 120, 90,
                                       110, "away"));
  return cams;
}

struct Voxel {
  double p = 0, reliability = 0;
};

/// A map from explicit voxel states: evidence chosen so that p(O) = p, per-view reliability terms
/// all equal to R (R = their mean over the views that see the voxel, eq. 12).
OccluderMap MapOf(const std::map<std::tuple<int, int, int>, Voxel>& voxels) {
  OccluderMapOptions options;
  options.resolution_m = kRes;
  OccluderMap map(options, kViews);
  map.BeginFrame(0);
  const double prior_logit = Logit(options.model.p_occluder_prior);
  for (const auto& [key, v] : voxels) {
    const auto [i, j, k] = key;
    std::vector<uint8_t> rel(kViews, static_cast<uint8_t>(std::lround(255 * v.reliability)));
    map.AddEvidence(Eigen::Vector3i(i, j, k), OccluderMap::QuantizeLogOdds(Logit(v.p) - prior_logit),
                    kViews, rel.data());
  }
  return map;
}

/// Random occluder voxels: a solid block (p ~ 1, reliable) with a fringe of lower p, unreliable
/// voxels and reliable ones below p_occluder_min scattered in front of and around it.
std::map<std::tuple<int, int, int>, Voxel> RandomVoxels(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::uniform_int_distribution<int> idx(-8, 8);
  std::map<std::tuple<int, int, int>, Voxel> voxels;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = 4; k <= 20; ++k) voxels[{i, j, k}] = {0.999, 0.95};
  for (int n = 0; n < 500; ++n) {
    Voxel v;
    const double kind = u01(rng);
    if (kind < 0.4) v = {0.5 + 0.5 * u01(rng), 0.81 + 0.19 * u01(rng)};   // reliable, used
    else if (kind < 0.7) v = {0.5 + 0.5 * u01(rng), 0.79 * u01(rng)};     // unreliable
    else v = {0.49 * u01(rng) + 0.01, 0.81 + 0.19 * u01(rng)};            // reliable, p < 0.5
    voxels[{idx(rng), idx(rng), idx(rng) + 12}] = v;
  }
  return voxels;
}

TEST(BuildViewOcclusion, EqualsBruteForceOverEveryReliableVoxelPerPixel) {
  const auto voxels = RandomVoxels(3);
  const OccluderMap map = MapOf(voxels);
  const auto cams = Rig();
  const OcclusionPriorOptions options;
  const auto occ = BuildViewOcclusion(map, cams, options);
  ASSERT_EQ(occ.size(), cams.size());
  EXPECT_TRUE(occ.back().Empty()) << "a view that sees no occluder has an empty entry";
  // Reliable cells, through the map's own state (p(O) and R as the map reports them).
  struct Cell {
    Eigen::Vector3d center;
    float p;
  };
  std::vector<Cell> cells;
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (s.reliability > options.reliability_min && s.p_occluder >= options.p_occluder_min)
      cells.push_back({(ijk.cast<double>() * kRes).cast<float>().cast<double>(),  // as splatted
                       static_cast<float>(s.p_occluder)});
  });
  ASSERT_GT(cells.size(), 200u);
  long covered = 0, fringe_hidden = 0;
  for (size_t v = 0; v + 1 < cams.size(); ++v) {
    const Camera& cam = cams[v];
    ASSERT_FALSE(occ[v].Empty());
    ASSERT_EQ(occ[v].front_depth_m.size(), cv::Size(cam.image_width, cam.image_height));
    std::vector<float> nearest(cam.image_width * cam.image_height, std::numeric_limits<float>::infinity());
    std::vector<float> p_best(nearest.size(), 0.0f);
    std::vector<SplatRect> rects(cells.size());
    std::vector<bool> ok(cells.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      ok[c] = SplatFootprint(cam, cells[c].center, kRes, &rects[c]);
      if (!ok[c]) continue;
      for (int y = rects[c].v0; y <= rects[c].v1; ++y)
        for (int x = rects[c].u0; x <= rects[c].u1; ++x) {
          float& d = nearest[y * cam.image_width + x];
          d = std::min(d, rects[c].depth_m);
        }
    }
    // p(Ô): the max p(O) of the covering cells in the first layer [nearest, nearest + resolution).
    for (size_t c = 0; c < cells.size(); ++c) {
      if (!ok[c]) continue;
      for (int y = rects[c].v0; y <= rects[c].v1; ++y)
        for (int x = rects[c].u0; x <= rects[c].u1; ++x) {
          const int pix = y * cam.image_width + x;
          if (rects[c].depth_m < nearest[pix] + static_cast<float>(kRes))
            p_best[pix] = std::max(p_best[pix], cells[c].p);
        }
    }
    for (int y = 0; y < cam.image_height; ++y)
      for (int x = 0; x < cam.image_width; ++x) {
        const int pix = y * cam.image_width + x;
        const float d = occ[v].front_depth_m.at<float>(y, x);
        const float p = occ[v].p_front.at<float>(y, x);
        // Equal up to float rounding of the same projection (inlined differently in the library).
        if (std::isinf(nearest[pix])) ASSERT_TRUE(std::isinf(d)) << cam.name << " pixel " << x << "," << y;
        else ASSERT_NEAR(d, nearest[pix], 1e-5f) << cam.name << " pixel " << x << "," << y;
        ASSERT_EQ(p, p_best[pix]) << cam.name << " pixel " << x << "," << y;
        covered += std::isfinite(d);
        // The max over the first layer matters: a lower-p fringe voxel in front of the block.
        if (std::isfinite(d)) {
          float nearest_p = 0;
          for (size_t c = 0; c < cells.size(); ++c)
            if (ok[c] && std::abs(rects[c].depth_m - d) < 1e-5f && x >= rects[c].u0 && x <= rects[c].u1 &&
                y >= rects[c].v0 && y <= rects[c].v1)
              nearest_p = std::max(nearest_p, cells[c].p);
          fringe_hidden += nearest_p < p;
        }
      }
  }
  EXPECT_GT(covered, 2000) << "the test exercises real coverage";
  EXPECT_GT(fringe_hidden, 0) << "the test exercises the first-layer maximum";
}

TEST(BuildViewOcclusion, AgreesWithARayMarchedThroughEveryPixel) {
  // A solid pillar of reliable voxels (r = 0.3 m): the square splat footprints and the ray samples
  // differ only at its silhouette rim.
  std::map<std::tuple<int, int, int>, Voxel> voxels;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = 0; k <= 24; ++k)
        if (std::hypot(i, j) * kRes <= 0.3) voxels[{i, j, k}] = {0.9, 0.9};
  const OccluderMap map = MapOf(voxels);
  const auto cams = Rig();
  const OcclusionPriorOptions options;
  const auto occ = BuildViewOcclusion(map, cams, options);
  // The reliable voxels as a dense lookup over the pillar's box (read back from the map).
  auto slot = [](const Eigen::Vector3i& ijk) {
    return ((ijk.z() * 13) + ijk.y() + 6) * 13 + ijk.x() + 6;
  };
  std::vector<float> reliable_p(13 * 13 * 25, 0.0f);
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (s.reliability > options.reliability_min && s.p_occluder >= options.p_occluder_min)
      reliable_p[slot(ijk)] = static_cast<float>(s.p_occluder);
  });
  auto reliable_at = [&](const Eigen::Vector3d& point, float* p) {
    const Eigen::Vector3i ijk = (point / kRes).array().round().cast<int>();
    if (std::abs(ijk.x()) > 6 || std::abs(ijk.y()) > 6 || ijk.z() < 0 || ijk.z() > 24) return false;
    *p = reliable_p[slot(ijk)];
    return *p > 0;
  };
  long both = 0, agree_cover = 0, depth_close = 0, pixels = 0;
  for (size_t v = 0; v + 1 < cams.size(); ++v) {
    const Camera& cam = cams[v];
    for (int y = 0; y < cam.image_height; ++y)
      for (int x = 0; x < cam.image_width; ++x) {
        const Ray ray = cam.PixelRay(Eigen::Vector2d(x, y));
        const Eigen::Vector3d axis = cam.cam_from_world_R.row(2).transpose();
        float hit_depth = std::numeric_limits<float>::infinity(), p = 0;
        // The cameras are ~3 m from the pillar: march t in [1.5, 5] m.
        for (double t = 1.5; t < 5.0; t += 0.125 * kRes) {
          const Eigen::Vector3d point = ray.origin_in_world + t * ray.direction_in_world;
          if (reliable_at(point, &p)) {
            const Eigen::Vector3i ijk = (point / kRes).array().round().cast<int>();
            hit_depth = static_cast<float>((ijk.cast<double>() * kRes - ray.origin_in_world).dot(axis));
            break;
          }
        }
        const float d = occ[v].front_depth_m.at<float>(y, x);
        ++pixels;
        agree_cover += std::isfinite(d) == std::isfinite(hit_depth);
        if (std::isfinite(d) && std::isfinite(hit_depth)) {
          ++both;
          depth_close += std::abs(d - hit_depth) <= 1.01 * kRes;
        }
      }
  }
  std::printf("[BuildViewOcclusion vs ray march] coverage agrees on %.4f of %ld pixels; depth within "
              "one voxel on %.4f of %ld covered\n", double(agree_cover) / pixels, pixels,
              double(depth_close) / both, both);
  EXPECT_GT(both, 2000);
  EXPECT_GE(agree_cover, 0.95 * pixels);
  EXPECT_GE(depth_close, 0.95 * both);
}

TEST(BuildViewOcclusion, MapWithoutReliableVoxelsHidesNothing) {
  const OccluderMap map = MapOf({{{0, 0, 10}, {0.99, 0.5}}, {{1, 0, 10}, {0.2, 0.99}}});
  const auto occ = BuildViewOcclusion(map, Rig());
  ASSERT_EQ(occ.size(), static_cast<size_t>(kViews));
  for (const ViewOcclusion& o : occ) EXPECT_TRUE(o.Empty());
  OcclusionPriorOptions bad;
  bad.reliability_min = 2;
  EXPECT_THROW(BuildViewOcclusion(map, Rig(), bad), OptionsError);
}

}  // namespace
}  // namespace obscura
