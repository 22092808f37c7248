// SPDX-License-Identifier: Apache-2.0
/// @file object_discovery_test.cc
/// @brief U components and the discovery criteria of Sect. 4.3 on synthetic component tracks.
#include "obscura/multiobject/object_discovery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace obscura::multiobject {
namespace {

VolumeSpec Volume() {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-2, -2, 0);
  v.max_m = Eigen::Vector3d(2, 2, 2);
  v.voxel_size_m = 0.04;
  return v;
}

/// A U component; by default person-shaped in z (0 to 1.7 m).
LabelComponent Blob(double x, double y, double half_width, double volume_m3, double z0 = 0.0,
                    double z1 = 1.7) {
  LabelComponent c;
  c.centroid_xy_m = {x, y};
  c.min_xy_m = {x - half_width, y - half_width};
  c.max_xy_m = {x + half_width, y + half_width};
  c.volume_m3 = volume_m3;
  c.min_z_m = z0;
  c.max_z_m = z1;
  return c;
}

/// Appearance of a component in 6 views: every view has 200 pixels of mean colour `bgr`.
ComponentAppearance Colour(float b, float g, float r) {
  ComponentAppearance a;
  for (int i = 0; i < 6; ++i) {
    a.mean_bgr.emplace_back(b, g, r);
    a.pixels.push_back(200);
  }
  return a;
}

/// Runs `frames` frames from `first_frame`; components(f) gives frame f's components and
/// appearance(f, c) their appearance. Returns the frames at which labels were created (one entry
/// per label) and stops feeding a component once it is a label (it is no longer U).
std::vector<int> RunDiscovery(const DiscoveryOptions& options, int first_frame, int frames,
                              const std::function<std::vector<LabelComponent>(int)>& components,
                              const std::function<ComponentAppearance(int, int)>& appearance) {
  DiscoveryTracker tracker(Volume(), options);
  std::vector<int> created;
  std::vector<Eigen::Vector2d> labelled;
  for (int f = first_frame; f < first_frame + frames; ++f) {
    std::vector<LabelComponent> comps;
    for (const LabelComponent& c : components(f)) {
      bool is_label = false;
      for (Eigen::Vector2d& xy : labelled)
        if ((xy - c.centroid_xy_m).norm() < 0.5) {
          is_label = true;
          xy = c.centroid_xy_m;  // the label follows its person
        }
      if (!is_label) comps.push_back(c);
    }
    const auto ready = tracker.Update(f, comps, [&](int c) { return appearance(f, c); });
    for (int c : ready) {
      created.push_back(f);
      labelled.push_back(comps[c].centroid_xy_m);
    }
  }
  return created;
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
  // The person enters after the start window (the run starts at frame -10 with nobody inside).
  DiscoveryTracker tracker(Volume(), DiscoveryOptions{});
  tracker.Update(-10, {});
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
  small.Update(-10, {});
  int small_created = 0;
  for (int f = 0; f < 8; ++f)
    small_created += static_cast<int>(small.Update(f, {Blob(-2.02 + 0.15 * f, 0.3, 0.15, 0.015)}).size());
  EXPECT_EQ(small_created, 0);
}

TEST(DiscoveryTracker, ShortNoiseBlobAndInteriorGhostGetNoLabel) {
  DiscoveryTracker tracker(Volume(), DiscoveryOptions{});
  int created = 0;
  for (int f = 0; f < 12; ++f) {
    std::vector<LabelComponent> comps;
    // Ghost: big, steady, never at the boundary, first seen after the start window (frames 0-4),
    // where only the boundary lets a label in.
    if (f >= 5) comps.push_back(Blob(0.1, 0.2, 0.2, 0.15));
    if (f == 3 || f == 4) comps.push_back(Blob(-1.9, -1.0, 0.1, 0.06));  // 2-frame blob at the boundary
    if (f % 2 == 0) comps.push_back(Blob(1.85, 1.0, 0.1, 0.08));         // flickers: track breaks
    created += static_cast<int>(tracker.Update(f, comps).size());
  }
  EXPECT_EQ(created, 0);
}

// Issue 22: a run (or a chunk, `--frames 50:`) that starts with people inside the volume. They
// never cross the boundary; the start window lets them in by shape and appearance consistency.
TEST(DiscoveryTracker, PeopleInsideFromTheFirstFrameGetOneLabelEachWithinTheStartWindow) {
  for (const int first_frame : {0, 50}) {  // the run's first frame, and a chunk's mid-sequence
    const auto comps = [&](int f) {
      const double t = f - first_frame;
      return std::vector<LabelComponent>{Blob(0.3, -0.4, 0.25, 0.09),                // standing
                                         Blob(-1.0 + 0.12 * t, 0.8, 0.25, 0.08)};    // walking
    };
    const auto colour = [](int, int c) { return c == 0 ? Colour(40, 40, 200) : Colour(200, 60, 30); };
    const std::vector<int> created = RunDiscovery(DiscoveryOptions{}, first_frame, 10, comps, colour);
    ASSERT_EQ(created.size(), 2u) << "run starting at " << first_frame;
    for (int f : created) {
      EXPECT_GE(f, first_frame + 2) << "three frames on the track (criterion 4)";
      EXPECT_LE(f, first_frame + 4);
    }
  }
  // Off (start_window_frames = 0, the paper): the same people get no label.
  DiscoveryOptions off;
  off.start_window_frames = 0;
  EXPECT_TRUE(RunDiscovery(off, 0, 10, [](int) { return std::vector<LabelComponent>{Blob(0.3, -0.4, 0.25, 0.09)}; },
                           [](int, int) { return Colour(40, 40, 200); })
                  .empty());
}

// The start criteria reject what is not one person: a floor shadow, a low object (a bag, a
// bench), two people whose components touch (too wide), a person-sized blob whose colours jump
// from frame to frame (its pixels are different things in different frames), and a blob below the
// start volume. Each is tested alone so that each criterion is shown to decide.
TEST(DiscoveryTracker, StartWindowRejectsShadowsLowObjectsGroupsAndInconsistentColours) {
  const auto steady = [](int, int) { return Colour(40, 40, 200); };
  struct Case {
    const char* what;
    LabelComponent blob;
    std::function<ComponentAppearance(int, int)> appearance;
    DiscoveryOptions options;
  };
  const std::vector<Case> cases = {
      {"floor shadow", Blob(0.2, 0.1, 0.4, 0.03, 0.0, 0.1), steady, {}},
      {"low object", Blob(0.2, 0.1, 0.3, 0.05, 0.0, 0.8), steady, {}},
      {"two people side by side", Blob(0.2, 0.1, 0.7, 0.18), steady, {}},
      {"colours jump", Blob(0.2, 0.1, 0.25, 0.09),
       [](int f, int) { return f % 2 ? Colour(40, 40, 200) : Colour(200, 200, 40); }, {}},
      {"below the start volume", Blob(0.2, 0.1, 0.1, 0.008), steady, {}},
  };
  for (const Case& c : cases) {
    const auto comps = [&](int) { return std::vector<LabelComponent>{c.blob}; };
    EXPECT_TRUE(RunDiscovery(c.options, 0, 12, comps, c.appearance).empty()) << c.what;
  }
  // A person's torso seen from far (courtyard-s1: 0.012 m3, z 0.9-1.4 m) with steady colours does
  // get its label (the cases are not vacuous).
  EXPECT_EQ(RunDiscovery(DiscoveryOptions{}, 0, 12,
                         [](int) { return std::vector<LabelComponent>{Blob(0.2, 0.1, 0.15, 0.012, 0.9, 1.4)}; }, steady)
                .size(),
            1u);
}

// A hull ghost between the people present at the start (small, person-like, steady colours) is U
// like them until they have labels; it waits min_track_frames - 1 frames after their labels, and
// the labels' inference carves it meanwhile (here: it is gone from frame 3). A small person's torso
// that stays U gets its label then.
TEST(DiscoveryTracker, SmallStartCandidatesWaitUntilThePeoplesLabelsHadTheirFrames) {
  const auto steady = [](int, int) { return Colour(40, 40, 200); };
  const auto with_ghost = [](int f) {
    std::vector<LabelComponent> c = {Blob(-1.0, -0.5, 0.25, 0.09), Blob(1.0, 0.5, 0.25, 0.08)};
    if (f < 3) c.push_back(Blob(0.0, 0.0, 0.15, 0.015, 0.4, 1.27));  // ghost, carved from frame 3
    return c;
  };
  EXPECT_EQ(RunDiscovery(DiscoveryOptions{}, 0, 10, with_ghost, steady), (std::vector<int>{2, 2}));
  const auto with_torso = [](int) {
    return std::vector<LabelComponent>{Blob(-1.0, -0.5, 0.25, 0.09), Blob(1.0, 0.5, 0.25, 0.08),
                                       Blob(0.0, 0.0, 0.15, 0.015, 0.4, 1.27)};
  };
  EXPECT_EQ(RunDiscovery(DiscoveryOptions{}, 0, 10, with_torso, steady), (std::vector<int>{2, 2, 4}));
}

TEST(AppearanceChange, IsTheMedianOverViewsSeenInBoth) {
  ComponentAppearance a = Colour(0, 0, 0), b = Colour(0, 0, 0);
  for (int i = 0; i < 6; ++i) b.mean_bgr[i] = Eigen::Vector3f(3.f * i, 4.f * i, 0.f);  // |d| = 5 i
  EXPECT_NEAR(AppearanceChange(a, b, 20), 15.0, 1e-6);  // 0 5 10 [15] 20 25
  b.pixels[5] = b.pixels[4] = 10;                          // too few pixels: not compared
  EXPECT_NEAR(AppearanceChange(a, b, 20), 10.0, 1e-6);  // 0 5 [10] 15
  for (int& p : b.pixels) p = 0;
  EXPECT_TRUE(std::isinf(AppearanceChange(a, b, 20)));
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
  EXPECT_NEAR(comps[0].min_z_m, 0.0 - 0.05, 1e-9);  // voxel faces
  EXPECT_NEAR(comps[0].max_z_m, 0.3 + 0.05, 1e-9);
}

TEST(DistanceToSideFaces, IsTheNearestSideFace) {
  EXPECT_NEAR(DistanceToSideFaces(Volume(), {-1.5, 0}, {-1.0, 1.9}), 0.1, 1e-12);
  EXPECT_LT(DistanceToSideFaces(Volume(), {-2.5, 0}, {-1.0, 1.0}), 0);
}

}  // namespace
}  // namespace obscura::multiobject
