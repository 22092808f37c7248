// SPDX-License-Identifier: Apache-2.0
/// @file viewing_line_modes_test.cc
/// @brief Buffered viewing-line modes (one ViewDepthBuffer per view) against the brute-force
///        enumeration of every cell per query, and against a literal ray march.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "obscura/occluder/view_depth_buffer.h"
#include "obscura/occluder/viewing_line_modes.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

std::vector<Camera> SmallRing(int n) {
  std::vector<Camera> cams;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    cams.push_back(testing::LookAtCamera(Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.5),
                                         Eigen::Vector3d(0, 0, 0.5), 160, 120, 140,
                                         "c" + std::to_string(i)));
  }
  return cams;
}

TEST(ComputeViewingLineModes, EqualsBruteForceOnRandomSparseGrid) {
  std::mt19937 rng(0);
  std::uniform_int_distribution<int> idx(-12, 12);
  std::uniform_real_distribution<double> u01(0, 1);
  const double res = 0.05;
  ProbabilityCells cells;
  cells.cell_size_m = res;
  for (int c = 0; c < 400; ++c) {
    cells.centers_in_world.push_back(
        (Eigen::Vector3d(idx(rng), idx(rng), idx(rng) + 12) * res).cast<float>());
    cells.p.push_back(static_cast<float>(0.01 + 0.99 * u01(rng)));
  }
  std::vector<Eigen::Vector3d> queries;
  for (int q = 0; q < 600; ++q)
    queries.push_back(Eigen::Vector3d(idx(rng), idx(rng), idx(rng) + 12) * res);
  const auto cams = SmallRing(5);
  const auto buffered = ComputeViewingLineModes(cams, cells, queries, 0.5 * res);
  const auto brute = ComputeViewingLineModesBruteForce(cams, cells, queries, 0.5 * res);
  ASSERT_EQ(buffered.size(), brute.size());
  int nonzero = 0;
  for (size_t k = 0; k < brute.size(); ++k) {
    ASSERT_EQ(buffered[k].seen, brute[k].seen) << k;
    ASSERT_EQ(buffered[k].p_front, brute[k].p_front) << "query " << k / cams.size();
    ASSERT_EQ(buffered[k].p_back, brute[k].p_back) << "query " << k / cams.size();
    nonzero += brute[k].p_front > 0 || brute[k].p_back > 0;
  }
  EXPECT_GT(nonzero, static_cast<int>(brute.size() / 4));  // the test exercises real overlaps
}

TEST(ComputeViewingLineModes, AgreesWithRayMarchOnABall) {
  // A ball of p = 0.8 (radius 0.3 m) at 4 cm: the modes along each query's line are 0 or 0.8;
  // the splat footprints and the ray samples differ only at the ball's silhouette rim.
  const double res = 0.04, radius = 0.3;
  const Eigen::Vector3d center(0, 0, 0.6);
  ProbabilityCells cells;
  cells.cell_size_m = res;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j)
      for (int k = -10; k <= 10; ++k) {
        const Eigen::Vector3d x = center + Eigen::Vector3d(i, j, k) * res;
        if ((x - center).norm() <= radius) {
          cells.centers_in_world.push_back(x.cast<float>());
          cells.p.push_back(0.8f);
        }
      }
  auto p_at = [&](const Eigen::Vector3d& point) {
    const Eigen::Vector3d cell = ((point - center) / res).array().round().matrix() * res + center;
    return (cell - center).norm() <= radius ? 0.8f : 0.0f;
  };
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  std::vector<Eigen::Vector3d> queries;
  for (int q = 0; q < 800; ++q) queries.push_back(center + Eigen::Vector3d(u(rng), u(rng), 0.5 * u(rng)));
  const auto cams = SmallRing(4);
  const auto buffered = ComputeViewingLineModes(cams, cells, queries, 0.5 * res);
  const auto marched = ComputeViewingLineModesRayMarch(cams, p_at, queries, 0.5 * res, 0.25 * res, 8.0);
  int agree = 0, total = 0, hits = 0;
  for (size_t k = 0; k < buffered.size(); ++k) {
    if (!buffered[k].seen) continue;
    ++total;
    agree += buffered[k].p_front == marched[k].p_front && buffered[k].p_back == marched[k].p_back;
    hits += marched[k].p_front > 0 || marched[k].p_back > 0;
  }
  EXPECT_GT(hits, total / 5);
  EXPECT_GE(agree, 0.95 * total) << agree << " of " << total;
}

TEST(ViewDepthBuffer, StaircasesAnswerFrontAndBackMaxima) {
  // Three cells on the optical axis of one camera at depths 1, 2, 3 m with p 0.5, 0.9, 0.3.
  Camera cam = testing::LookAtCamera(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 41, 41, 40, "c");
  ProbabilityCells cells;
  cells.cell_size_m = 0.01;
  for (auto [d, p] : {std::pair{1.0, 0.5f}, {2.0, 0.9f}, {3.0, 0.3f}}) {
    cells.centers_in_world.push_back(Eigen::Vector3f(static_cast<float>(d), 0, 0));
    cells.p.push_back(p);
  }
  ViewDepthBuffer buf;
  buf.Build(cam, cells);
  const int pix = 20 * 41 + 20;
  EXPECT_FLOAT_EQ(buf.MaxInFront(pix, 0.5f), 0.0f);
  EXPECT_FLOAT_EQ(buf.MaxInFront(pix, 1.5f), 0.5f);
  EXPECT_FLOAT_EQ(buf.MaxInFront(pix, 9.0f), 0.9f);
  EXPECT_FLOAT_EQ(buf.MaxBehind(pix, 0.5f), 0.9f);
  EXPECT_FLOAT_EQ(buf.MaxBehind(pix, 2.5f), 0.3f);
  EXPECT_FLOAT_EQ(buf.MaxBehind(pix, 3.5f), 0.0f);
  EXPECT_TRUE(buf.Empty(0));
}


TEST(ViewDepthBuffer, CoverageTilesAnswerRectangleQueriesLikeAPixelScan) {
  // Random cells splatted into one view; every rectangle query must equal the brute-force scan
  // of Empty() over the rectangle grown to whole coverage tiles (conservative, never a miss).
  std::mt19937 rng(3);
  const std::vector<Camera> cams = SmallRing(1);
  ProbabilityCells cells;
  cells.cell_size_m = 0.05;
  std::uniform_real_distribution<float> pos(-0.6f, 0.6f), height(0.0f, 1.2f);
  for (int c = 0; c < 12; ++c) {
    cells.centers_in_world.push_back(Eigen::Vector3f(pos(rng), pos(rng), height(rng)));
    cells.p.push_back(0.5f);
  }
  ViewDepthBuffer buf;
  buf.Build(cams[0], cells);
  const int w = buf.width(), h = buf.height(), t = ViewDepthBuffer::kCoverageTilePx;
  std::uniform_int_distribution<int> u(-5, w + 5), v(-5, h + 5), size(0, 30);
  int hits = 0, exact_hits = 0;
  for (int q = 0; q < 3000; ++q) {
    const int u0 = u(rng), v0 = v(rng), u1 = u0 + size(rng), v1 = v0 + size(rng);
    bool in_rect = false, in_tiles = false;
    for (int y = std::max(0, v0 / t * t); y <= std::min(h - 1, (v1 / t + 1) * t - 1); ++y)
      for (int x = std::max(0, u0 / t * t); x <= std::min(w - 1, (u1 / t + 1) * t - 1); ++x) {
        const bool covered = !buf.Empty(y * w + x);
        const bool inside = x >= u0 && x <= u1 && y >= v0 && y <= v1;
        in_rect = in_rect || (covered && inside);
        in_tiles = in_tiles || (covered && std::max(u0, 0) <= std::min(u1, w - 1) &&
                                std::max(v0, 0) <= std::min(v1, h - 1));
      }
    const bool answer = buf.AnyCoveredIn(u0, u1, v0, v1);
    if (in_rect) EXPECT_TRUE(answer) << "missed a covered pixel in " << u0 << " " << u1 << " " << v0 << " " << v1;
    EXPECT_EQ(answer, in_tiles) << u0 << " " << u1 << " " << v0 << " " << v1;
    hits += answer;
    exact_hits += in_rect;
  }
  EXPECT_GT(exact_hits, 100);
  EXPECT_LT(hits, 2900);
}

}  // namespace
}  // namespace obscura
