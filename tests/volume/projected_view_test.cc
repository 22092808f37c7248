// SPDX-License-Identifier: Apache-2.0
/// @file projected_view_test.cc
/// @brief Per-voxel projection against Camera::Project, the vectorized block kernel against the
///        scalar projection, and conservativeness of the cell bounds: every voxel of a random cell
///        has its evidence inside the cell's [lo, hi].
#include "volume/projected_view.h"

#include <gtest/gtest.h>

#include <random>

#include "volume/sphere_scene.h"

namespace obscura::volume_internal {
namespace {

using obscura::testing::LookAtCamera;

// Evidence = a smooth pattern plus pixel noise: footprint bounds are tight (a few pixels wide),
// so a footprint that missed a voxel's pixel would show.
cv::Mat PatternEvidence(int w, int h, int seed) {
  cv::Mat e(h, w, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(e, cv::RNG::UNIFORM, -0.3, 0.3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) e.at<float>(y, x) += static_cast<float>(4.0 * std::sin(x / 7.0) * std::cos(y / 5.0) + 0.5);
  return e;
}

void CheckCellBoundsContainVoxels(const Camera& cam, int seed) {
  const cv::Mat e = PatternEvidence(cam.image_width, cam.image_height, seed);
  const double voxel = 0.02;
  const ProjectedView view(cam, e, voxel);
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> pos(-120, 120), size_log(0, 4);
  int checked_voxels = 0, bounded_cells = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3i lo(pos(gen), pos(gen), pos(gen) / 2);
    const int s = 1 << size_log(gen);
    const Eigen::Vector3i hi = lo + Eigen::Vector3i::Constant(s - 1);
    double blo, bhi;
    view.CellBounds(lo, hi, &blo, &bhi);
    // A real, tight footprint (a single voxel's bounds are its one pixel's value: lo == hi).
    if (bhi - blo < 3.0 && !(blo == 0.0 && bhi == 0.0)) ++bounded_cells;
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const Eigen::Vector3d rb = view.RowBase(i, j);
          const float ev = view.EvidenceAt(rb.x() + view.a2().x() * k, rb.y() + view.a2().y() * k, rb.z() + view.a2().z() * k);
          ASSERT_GE(ev, blo) << "voxel " << i << "," << j << "," << k << " cell size " << s;
          ASSERT_LE(ev, bhi) << "voxel " << i << "," << j << "," << k << " cell size " << s;
          ++checked_voxels;
        }
  }
  EXPECT_GT(checked_voxels, 10000);
  EXPECT_GT(bounded_cells, 20);  // the test exercised real footprints, not only global bounds
}

// The footprint is that of the voxel centres, not of the voxels' extents: a one-voxel cell seen by
// a pinhole camera is bounded by exactly its own pixel's evidence (lo == hi == EvidenceAt), except
// where its projection lies within the 1e-6 px padding of a pixel border (this camera's principal
// point is a pixel corner, so a few test voxels do: there the bounds hold the two pixels).
TEST(ProjectedView, CellBoundsOfOneVoxelAreItsPixelsEvidence) {
  const Camera cam = LookAtCamera("c", Eigen::Vector3d(3.0, 0.5, 1.0), Eigen::Vector3d(0, 0, 0), 140, 160, 120);
  const cv::Mat e = PatternEvidence(cam.image_width, cam.image_height, 5);
  const ProjectedView view(cam, e, 0.02);
  int inside = 0, exact = 0;
  for (int i = -40; i <= 40; i += 7)
    for (int j = -40; j <= 40; j += 7)
      for (int k = 0; k <= 40; k += 7) {
        const Eigen::Vector3i ijk(i, j, k);
        const Eigen::Vector3d rb = view.RowBase(i, j);
        const float ev = view.EvidenceAt(rb.x() + view.a2().x() * k, rb.y() + view.a2().y() * k, rb.z() + view.a2().z() * k);
        double lo, hi;
        view.CellBounds(ijk, ijk, &lo, &hi);
        if (ev == 0.0f) continue;  // unseen
        ++inside;
        ASSERT_LE(lo, ev) << i << "," << j << "," << k;
        ASSERT_GE(hi, ev) << i << "," << j << "," << k;
        exact += lo == ev && hi == ev;
      }
  EXPECT_GT(inside, 100);
  EXPECT_GE(exact, 0.9 * inside);
}

TEST(ProjectedView, EvidenceAtMatchesCameraProjectNearestPixel) {
  Camera cam = LookAtCamera("c", Eigen::Vector3d(2.0, -1.5, 1.2), Eigen::Vector3d(0, 0, 0.3), 150, 160, 120);
  cam.dist << -0.2, 0.05, 0.001, -0.002, 0.0;
  const cv::Mat e = PatternEvidence(160, 120, 1);
  const ProjectedView view(cam, e, 0.02);
  int inside = 0;
  for (int i = -60; i <= 60; i += 3)
    for (int j = -60; j <= 60; j += 3)
      for (int k = -10; k <= 60; k += 3) {
        const Eigen::Vector3d rb = view.RowBase(i, j);
        const float got = view.EvidenceAt(rb.x() + view.a2().x() * k, rb.y() + view.a2().y() * k, rb.z() + view.a2().z() * k);
        Eigen::Vector2d px;
        float want = 0.0f;
        if (cam.Project(Eigen::Vector3d(i, j, k) * 0.02, &px) && cam.InImage(px)) {
          want = e.at<float>(static_cast<int>(std::floor(px.y() + 0.5)), static_cast<int>(std::floor(px.x() + 0.5)));
          ++inside;
        }
        ASSERT_EQ(got, want) << i << "," << j << "," << k;
      }
  EXPECT_GT(inside, 1000);
}

// The block kernel of the exact evaluation picks, for every voxel, the pixel EvidenceAt reads (or
// none where EvidenceAt returns 0 for an unseen voxel): blocks of 4 and 8 (the vector paths) and
// odd sizes (the generic path), in front of, around and behind the camera.
void CheckBlockKernelMatchesEvidenceAt(const Camera& cam, int seed) {
  const cv::Mat e = PatternEvidence(cam.image_width, cam.image_height, seed) + 100.0f;  // > 0: unseen is 0
  const ProjectedView view(cam, e, 0.02);
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> pos(-150, 150), size(1, 8);
  const float* evidence = view.evidence();
  int seen = 0, unseen = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int ni = size(gen), nj = size(gen), nk = trial % 3 == 0 ? 4 : trial % 3 == 1 ? 8 : size(gen);
    const int i0 = pos(gen), j0 = pos(gen), k0 = pos(gen) / 2;
    int32_t pixel[512];
    NearestPixelBlock(view.kernel_camera(), view.a0().data(), view.a1().data(), view.a2().data(), view.t().data(), i0,
                      ni, j0, nj, k0, nk, pixel);
    for (int di = 0; di < ni; ++di)
      for (int dj = 0; dj < nj; ++dj)
        for (int dk = 0; dk < nk; ++dk) {
          const int i = i0 + di, j = j0 + dj, k = k0 + dk;
          const Eigen::Vector3d rb = view.RowBase(i, j);
          const float want = view.EvidenceAt(rb.x() + view.a2().x() * k, rb.y() + view.a2().y() * k, rb.z() + view.a2().z() * k);
          const int32_t p = pixel[(di * nj + dj) * nk + dk];
          const float got = p >= 0 ? evidence[p] : 0.0f;
          ASSERT_EQ(got, want) << "voxel " << i << "," << j << "," << k << " block " << ni << "x" << nj << "x" << nk;
          ++(p >= 0 ? seen : unseen);
        }
  }
  EXPECT_GT(seen, 5000);
  EXPECT_GT(unseen, 500);
}

TEST(ProjectedView, BlockKernelPicksTheSamePixelsPinhole) {
  CheckBlockKernelMatchesEvidenceAt(LookAtCamera("c", Eigen::Vector3d(3.0, 0.5, 1.0), Eigen::Vector3d(0, 0, 0), 140, 160, 120), 21);
}

TEST(ProjectedView, BlockKernelPicksTheSamePixelsCameraInsideTheVolume) {
  CheckBlockKernelMatchesEvidenceAt(LookAtCamera("c", Eigen::Vector3d(0.3, 0.2, 0.5), Eigen::Vector3d(2, 1, 0), 100, 160, 120), 22);
}

TEST(ProjectedView, BlockKernelPicksTheSamePixelsWithLensDistortion) {
  Camera cam = LookAtCamera("c", Eigen::Vector3d(-2.5, 1.5, 1.5), Eigen::Vector3d(0, 0, 0), 120, 160, 120);
  cam.dist << -0.25, 0.08, 0.002, -0.001, -0.01;
  CheckBlockKernelMatchesEvidenceAt(cam, 23);
}

TEST(ProjectedView, CellBoundsContainEveryVoxelPinhole) {
  CheckCellBoundsContainVoxels(LookAtCamera("c", Eigen::Vector3d(3.0, 0.5, 1.0), Eigen::Vector3d(0, 0, 0), 140, 160, 120), 11);
}

TEST(ProjectedView, CellBoundsContainEveryVoxelCameraInsideTheVolume) {
  // Cells straddle the camera plane or lie behind it.
  CheckCellBoundsContainVoxels(LookAtCamera("c", Eigen::Vector3d(0.3, 0.2, 0.5), Eigen::Vector3d(2, 1, 0), 100, 160, 120), 12);
}

TEST(ProjectedView, CellBoundsContainEveryVoxelWithLensDistortion) {
  Camera cam = LookAtCamera("c", Eigen::Vector3d(-2.5, 1.5, 1.5), Eigen::Vector3d(0, 0, 0), 120, 160, 120);
  cam.dist << -0.25, 0.08, 0.002, -0.001, -0.01;
  CheckCellBoundsContainVoxels(cam, 13);
}

}  // namespace
}  // namespace obscura::volume_internal
