// SPDX-License-Identifier: Apache-2.0
/// @file occluder_scene_test.cc
/// @brief The analytic scene: one pillar, one person walking around it, 8 cameras on a ring,
///        exact silhouettes. Occluder recovery (precision / recall of the reliable occluder
///        against the revealed part of the pillar) and occluder-aware dynamic inference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"
#include "obscura/occluder/viewing_line_modes.h"
#include "occluder/pillar_scene.h"

namespace obscura {
namespace {

using testing::PillarWalk;
using testing::SharedPillarWalk;

OccluderMap AccumulateWalk(const PillarWalk& walk, OccluderIntegrator* integrator) {
  OccluderMapOptions options;
  options.resolution_m = walk.scene.volume.voxel_size_m;
  OccluderMap map(options, walk.scene.num_cameras);
  for (size_t f = 0; f < walk.hull.size(); ++f)
    integrator->IntegrateLattice(walk.hull[f], walk.foreground_share[f], static_cast<int>(f), &map);
  return map;
}

TEST(OccluderScene, ReliableOccluderRecoversTheRevealedPillar) {
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  OccluderIntegrator integrator(scene.cameras, scene.volume, scene.volume.voxel_size_m);
  const OccluderMap map = AccumulateWalk(walk, &integrator);
  const double res = scene.volume.voxel_size_m;

  // Revealed: pillar voxels X such that, at some frame, some camera's ray through X hits the
  // person behind X.
  long revealed = 0, revealed_found = 0, predicted = 0, predicted_true = 0;
  for (long idx = 0; idx < integrator.NumVoxels(); ++idx) {
    const Eigen::Vector3i ijk = integrator.IjkOf(idx);
    const Eigen::Vector3d x = ijk.cast<double>() * res;
    const auto state = map.Find(ijk);
    const bool reliable_occluder = state && state->p_occluder > 0.5 && state->reliability > 0.8;
    if (reliable_occluder) {
      ++predicted;
      // The cell overlaps the pillar (centre within half a cell diagonal of it).
      const bool ok = scene.InsidePillar(x, res * std::sqrt(2.0) / 2);
      predicted_true += ok;
      if (!ok && std::getenv("OBSCURA_DEBUG_OCCLUDER"))
        std::printf("false positive at r=%.2f z=%.2f angle=%.0f p=%.3f R=%.2f\n", x.head<2>().norm(), x.z(),
                    std::atan2(x.y(), x.x()) * 180 / M_PI, state->p_occluder, state->reliability);
    }
    if (!scene.InsidePillar(x)) continue;
    bool is_revealed = false;
    for (size_t f = 0; f < walk.person.size() && !is_revealed; ++f)
      for (const Camera& cam : scene.cameras) {
        const Eigen::Vector3d c = cam.CenterInWorld();
        const Eigen::Vector3d dir = (x - c).normalized();
        const double t_person = scene.HitPerson(c, dir, walk.person[f]);
        if (std::isfinite(t_person) && t_person > (x - c).norm()) {
          is_revealed = true;
          break;
        }
      }
    if (!is_revealed) continue;
    ++revealed;
    revealed_found += reliable_occluder;
  }
  const double precision = predicted ? double(predicted_true) / predicted : 0.0;
  const double recall = revealed ? double(revealed_found) / revealed : 0.0;
  std::printf("[occluder scene] reliable occluder: %ld voxels, precision %.3f, recall %.3f of %ld "
              "revealed pillar voxels\n", predicted, precision, recall, revealed);
  EXPECT_GT(revealed, 100);
  EXPECT_GE(precision, 0.9);
  EXPECT_GE(recall, 0.7);
}

// Person volume (voxels with p > 0.5 within 0.5 m of the person's axis), m^3.
double PersonVolume(const std::vector<float>& p, const OccluderIntegrator& lattice,
                    const Eigen::Vector3d& person) {
  const double res = lattice.lattice().voxel_size_m;
  long n = 0;
  for (long idx = 0; idx < lattice.NumVoxels(); ++idx) {
    if (p[idx] <= 0.5f) continue;
    const Eigen::Vector3d x = lattice.IjkOf(idx).cast<double>() * res;
    if ((x - person).head<2>().norm() < 0.5) ++n;
  }
  return n * res * res * res;
}

TEST(OcclusionAwareInference, PersonBehindPillarKeepsItsVolume) {
  const PillarWalk& walk = SharedPillarWalk();
  const testing::PillarScene& scene = walk.scene;
  OccluderIntegrator integrator(scene.cameras, scene.volume, scene.volume.voxel_size_m);
  const OccluderMap map = AccumulateWalk(walk, &integrator);
  const auto buffers = FrontOccluderBuffer::Build(map, scene.cameras);
  ASSERT_GT(buffers[0].num_cells(), 0);
  SilhouetteSensorOptions sensor;
  double worst_with = 0, mean_drop_without = 0;
  const int positions = scene.num_cameras;
  for (int c = 0; c < positions; ++c) {
    // Directly behind the pillar as seen from camera c (cameras sit at angles 2 pi (c + 0.5) / n).
    const double a = 2 * M_PI * (c + 0.5) / scene.num_cameras + M_PI;
    const Eigen::Vector3d person(scene.orbit_radius_m * std::cos(a), scene.orbit_radius_m * std::sin(a), 0);
    std::vector<cv::Mat> occluded, clear;
    for (int i = 0; i < scene.num_cameras; ++i) {
      occluded.push_back(EvidenceFromMask(scene.RenderMask(i, person, true), sensor));
      clear.push_back(EvidenceFromMask(scene.RenderMask(i, person, false), sensor));
    }
    const double v_clear = PersonVolume(testing::DenseHull(scene.cameras, clear, scene.volume), integrator, person);
    const double v_without = PersonVolume(testing::DenseHull(scene.cameras, occluded, scene.volume), integrator, person);
    const double v_with = PersonVolume(
        testing::DenseHull(scene.cameras, occluded, scene.volume,
                           [&](int view, int pixel, float depth, float e) {
                             return OcclusionAwareEvidence(e, buffers[view].PFront(pixel, depth));
                           }),
        integrator, person);
    std::printf("[occlusion-aware] behind pillar from cam %d: unoccluded %.4f m^3, without "
                "reasoning %.4f (%.1f%%), with reasoning %.4f (%.1f%%)\n", c, v_clear, v_without,
                100 * v_without / v_clear, v_with, 100 * v_with / v_clear);
    worst_with = std::max(worst_with, std::abs(v_with - v_clear) / v_clear);
    mean_drop_without += (v_clear - v_without) / v_clear / positions;
    EXPECT_LT(v_without, v_with) << "camera " << c;
  }
  EXPECT_LE(worst_with, 0.15);
  EXPECT_GT(mean_drop_without, 0.02);
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {
TEST(DebugOccluder, DISABLED_TraceVoxel) {
  const auto& walk = SharedPillarWalk();
  const auto& scene = walk.scene;
  OccluderIntegrator integrator(scene.cameras, scene.volume, 0.04);
  const double x = std::atof(std::getenv("DX")), y = std::atof(std::getenv("DY")), z = std::atof(std::getenv("DZ"));
  const Eigen::Vector3i ijk(std::lround(x / 0.04), std::lround(y / 0.04), std::lround(z / 0.04));
  const Eigen::Vector3d X = ijk.cast<double>() * 0.04;
  OccluderModelOptions model;
  for (size_t f = 0; f < walk.hull.size(); ++f) {
    ProbabilityCells cells;
    cells.cell_size_m = 0.04;
    for (long idx = 0; idx < integrator.NumVoxels(); ++idx)
      if (walk.hull[f][idx] >= 0.01f) {
        cells.centers_in_world.push_back((integrator.IjkOf(idx).cast<double>() * 0.04).cast<float>());
        cells.p.push_back(walk.hull[f][idx]);
      }
    const auto modes = ComputeViewingLineModes(scene.cameras, cells, {X}, 0.02);
    std::vector<ViewObservation> obs;
    std::string line;
    for (int i = 0; i < scene.num_cameras; ++i) {
      if (!modes[i].seen) continue;
      int pix; float depth;
      PixelOfPoint(scene.cameras[i], X, &pix, &depth);
      const double m = walk.foreground_share[f][i].ptr<float>()[pix];
      obs.push_back({modes[i].p_front, modes[i].p_back, m});
      char buf[100];
      std::snprintf(buf, sizeof buf, " c%d(%.2f,%.2f,%.0f)", i, modes[i].p_front, modes[i].p_back, m);
      line += buf;
    }
    const double pg = walk.hull[f][integrator.Index(ijk)];
    std::printf("f%2zu PG=%.2f e=%+.3f %s\n", f, pg, FrameEvidence(model, pg >= 0.01 ? pg : 0, obs), line.c_str());
  }
}
}  // namespace
}  // namespace obscura
