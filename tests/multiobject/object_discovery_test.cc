// SPDX-License-Identifier: Apache-2.0
/// @file object_discovery_test.cc
/// @brief U components and the discovery criteria of Sect. 4.3 on synthetic component tracks.
#include "obscura/multiobject/object_discovery.h"

#include <gtest/gtest.h>

namespace obscura::multiobject {
namespace {

VolumeSpec Volume() {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-2, -2, 0);
  v.max_m = Eigen::Vector3d(2, 2, 2);
  v.voxel_size_m = 0.04;
  return v;
}

LabelComponent Blob(double x, double y, double half_width, double volume_m3) {
  LabelComponent c;
  c.centroid_xy_m = {x, y};
  c.min_xy_m = {x - half_width, y - half_width};
  c.max_xy_m = {x + half_width, y + half_width};
  c.volume_m3 = volume_m3;
  return c;
}

TEST(DiscoveryTracker, PersonEnteringFromTheBoundaryGetsExactlyOneLabel) {
  DiscoveryTracker tracker(Volume(), DiscoveryOptions{});
  int created = 0, created_frame = -1;
  for (int f = 0; f < 12; ++f) {
    // Walks in from x = -2 at 0.2 m per frame; partly outside (small) at first.
    const double x = -2.1 + 0.2 * f;
    const double inside_fraction = std::clamp((x + 0.2 - -2.0) / 0.4, 0.0, 1.0);
    std::vector<LabelComponent> comps;
    if (inside_fraction > 0) comps.push_back(Blob(std::max(x, -1.95), 0.3, 0.2, 0.2 * inside_fraction));
    const auto ready = tracker.Update(f, comps);
    if (!ready.empty() && created_frame < 0) created_frame = f;
    created += static_cast<int>(ready.size());
    // Once a label exists the blob is no longer U (the tracker would label it): stop feeding it.
    if (created) break;
  }
  EXPECT_EQ(created, 1);
  EXPECT_GE(created_frame, 2);
  EXPECT_LE(created_frame, 5);
}

// Issue 6, plaza-s1: a person walking in behind static occluders keeps only part of its U volume
// in each frame (measured 0.02-0.05 m3 for an adult). Its largest volume on the track decides
// criterion 1, so it gets its label as soon as it is inside and has been tracked long enough,
// even in a frame where it is mostly hidden; a blob that never reaches the volume gets none.
TEST(DiscoveryTracker, PartlyOccludedPersonGetsItsLabelWithinTwoFramesOfBeingInside) {
  DiscoveryTracker tracker(Volume(), DiscoveryOptions{});
  // U volume per frame: entering (partly outside), then hidden to a third or less of a person.
  const double volume_m3[] = {0.010, 0.024, 0.015, 0.012, 0.014, 0.012, 0.016, 0.030};
  int created = 0, created_frame = -1, inside_frame = -1;
  for (int f = 0; f < 8; ++f) {
    const double x = -2.02 + 0.15 * f;  // half width 0.15: 0.1 m inside from frame 2
    if (inside_frame < 0 && x - 0.15 >= -2.0 + 0.1) inside_frame = f;
    const auto ready = tracker.Update(f, {Blob(x, 0.3, 0.15, volume_m3[f])});
    if (!ready.empty() && created_frame < 0) created_frame = f;
    created += static_cast<int>(ready.size());
    if (created) break;
  }
  EXPECT_EQ(created, 1);
  ASSERT_GE(inside_frame, 0);
  EXPECT_GE(created_frame, inside_frame);
  EXPECT_LE(created_frame, inside_frame + 2);
  // In the frame it is inside, its current volume (0.015 m3) is below min_volume_m3: the track's
  // largest volume decides. The same track with 0.015 m3 in every frame gets no label.
  DiscoveryTracker small(Volume(), DiscoveryOptions{});
  int small_created = 0;
  for (int f = 0; f < 8; ++f)
    small_created += static_cast<int>(small.Update(f, {Blob(-2.02 + 0.15 * f, 0.3, 0.15, 0.015)}).size());
  EXPECT_EQ(small_created, 0);
}

TEST(DiscoveryTracker, ShortNoiseBlobAndInteriorGhostGetNoLabel) {
  DiscoveryTracker tracker(Volume(), DiscoveryOptions{});
  int created = 0;
  for (int f = 0; f < 10; ++f) {
    std::vector<LabelComponent> comps;
    comps.push_back(Blob(0.1, 0.2, 0.2, 0.15));           // ghost: big, steady, never at the boundary
    if (f == 3 || f == 4) comps.push_back(Blob(-1.9, -1.0, 0.1, 0.06));  // 2-frame blob at the boundary
    if (f % 2 == 0) comps.push_back(Blob(1.85, 1.0, 0.1, 0.08));         // flickers: track breaks
    created += static_cast<int>(tracker.Update(f, comps).size());
  }
  EXPECT_EQ(created, 0);
}

TEST(FindLabelComponents, SeparatesBlobsAndMeasuresVolume) {
  ActiveVoxels a = ActiveVoxelsInBox(Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(9, 3, 3), 0.1);
  LabelDistributions p;
  p.Resize(a.size(), 3);
  for (size_t v = 0; v < a.size(); ++v) {
    const int x = a.ijk[v].x();
    float* r = p.Row(v);
    if (x <= 2) r[2] = 0.9f, r[0] = 0.1f;       // blob 1: 3 x 4 x 4
    else if (x >= 5) r[2] = 0.7f, r[1] = 0.3f;  // blob 2: 5 x 4 x 4
    else r[0] = 1.f;
  }
  const auto comps = FindLabelComponents(a, p, 2, 0.5);
  ASSERT_EQ(comps.size(), 2u);
  EXPECT_NEAR(comps[0].volume_m3, 80 * 1e-3, 1e-9);
  EXPECT_NEAR(comps[1].volume_m3, 48 * 1e-3, 1e-9);
  EXPECT_NEAR(comps[0].centroid_xy_m.x(), 0.7, 1e-9);
}

TEST(DistanceToSideFaces, IsTheNearestSideFace) {
  EXPECT_NEAR(DistanceToSideFaces(Volume(), {-1.5, 0}, {-1.0, 1.9}), 0.1, 1e-12);
  EXPECT_LT(DistanceToSideFaces(Volume(), {-2.5, 0}, {-1.0, 1.0}), 0);
}

}  // namespace
}  // namespace obscura::multiobject
