// SPDX-License-Identifier: Apache-2.0
/// @file occluder_concavity_test.cc
/// @brief The concavity score on an analytic arch: its passage is free space; a map that fills it
///        scores 1, the exact arch 0, a one-voxel dilation of it 0 (the tolerance), and the passage
///        counts as revealed where a person walked through it or stood behind it in a camera's view.
#include "obscura/eval/occluder_concavity.h"

#include <gtest/gtest.h>

#include "eval/eval_dataset.h"

namespace obscura::eval {
namespace {

using testing::Box;
constexpr double kH = 0.04;

openvdb::BoolGrid::Ptr Mask(const std::vector<openvdb::CoordBBox>& boxes, double h) {
  auto mask = openvdb::BoolGrid::create(false);
  mask->setTransform(openvdb::math::Transform::createLinearTransform(h));
  for (const auto& b : boxes)
    for (auto it = b.begin(); it; ++it) mask->tree().setValueOn(*it, true);
  return mask;
}

/// Two posts (x 0..4 and 20..24) and a lintel (z 25..29), all y 0..4: the passage is x 5..19, z 0..24.
std::vector<openvdb::CoordBBox> ArchBoxes() {
  return {Box(0, 0, 0, 4, 4, 29), Box(20, 0, 0, 24, 4, 29), Box(0, 0, 25, 24, 4, 29)};
}

VolumeSpec Volume() {
  VolumeSpec v;
  v.min_m = Eigen::Vector3d(-0.5, -0.5, 0.0);
  v.max_m = Eigen::Vector3d(1.5, 1.0, 1.5);
  v.voxel_size_m = 0.02;
  return v;
}

struct Map {
  openvdb::FloatGrid::Ptr p = openvdb::FloatGrid::create(0.1f), reliability = openvdb::FloatGrid::create(0.0f);
  Map() {
    p->setTransform(openvdb::math::Transform::createLinearTransform(kH));
    reliability->setTransform(openvdb::math::Transform::createLinearTransform(kH));
    // Everything around the arch received evidence and came out free.
    for (auto it = Box(-3, -3, 0, 27, 7, 32).begin(); it; ++it) p->tree().setValueOn(*it, 0.05f);
  }
  void Occluder(const openvdb::CoordBBox& b) {
    for (auto it = b.begin(); it; ++it) {
      p->tree().setValueOn(*it, 0.95f);
      reliability->tree().setValueOn(*it, 0.95f);
    }
  }
};

ConcavityScore Score(const Map& map, const openvdb::BoolGrid& objects, const std::vector<Camera>& cameras = {},
                     const std::vector<openvdb::CoordBBox>& more_occluders = {}) {
  std::vector<openvdb::CoordBBox> boxes = ArchBoxes();
  boxes.insert(boxes.end(), more_occluders.begin(), more_occluders.end());
  const auto truth = Mask(boxes, kH);
  return ScoreOccluderConcavities(*map.p, *map.reliability, *truth, kH, objects, cameras, Volume(),
                                  OccluderThresholds{}, /*threaded=*/false);
}

/// A camera in front of the arch (y < 0) looking through the passage, and a person behind it (y 15..19).
Camera FrontCamera() { return testing::LookAtCamera("front", {0.48, -3.0, 0.5}, {0.48, 0.7, 0.4}, 160, 120, 120); }
openvdb::BoolGrid::Ptr PersonBehindTheArch() { return Mask({Box(10, 15, 0, 14, 19, 19)}, kH); }

TEST(OccluderConcavity, ArchComponentAndItsPassageAreFound) {
  const auto truth = Mask(ArchBoxes(), kH);
  const auto components = ConnectedComponents(*truth);
  ASSERT_EQ(components.size(), 1u);  // posts and lintel touch
  const ConcavityScore s = Score(Map(), *Mask({}, kH));
  ASSERT_EQ(s.components.size(), 1u);
  EXPECT_EQ(s.total.concavity_voxels, 15 * 5 * 25);
  EXPECT_NEAR(s.components[0].min_world_m.x(), -0.5 * kH, 1e-12);
  EXPECT_NEAR(s.components[0].max_world_m.z(), 29.5 * kH, 1e-12);
  EXPECT_EQ(s.total.revealed_voxels, 0);  // nobody came: nothing to score
  EXPECT_FALSE(s.total.raw_occluder_fraction.has_value());
}

TEST(OccluderConcavity, ExactArchLeavesThePassageFreeAndAFilledBoxDoesNot) {
  const auto walker = Mask({Box(10, 0, 0, 14, 4, 19)}, kH);  // walked through the middle of the passage
  Map exact;
  for (const auto& b : ArchBoxes()) exact.Occluder(b);
  const ConcavityScore good = Score(exact, *walker);
  EXPECT_EQ(good.total.scored_voxels, 5 * 5 * 20);
  EXPECT_DOUBLE_EQ(*good.total.raw_occluder_fraction, 0.0);
  EXPECT_DOUBLE_EQ(*good.total.observed_free_fraction, 1.0);

  Map filled;
  filled.Occluder(Box(0, 0, 0, 24, 4, 29));
  const ConcavityScore bad = Score(filled, *walker);
  EXPECT_DOUBLE_EQ(*bad.total.raw_occluder_fraction, 1.0);
  EXPECT_DOUBLE_EQ(*bad.total.reliable_occluder_fraction, 1.0);
  EXPECT_DOUBLE_EQ(*bad.total.observed_free_fraction, 0.0);

  // Half the passage filled (x 5..11): the walker's column x 10..14 is 2/5 inside it.
  Map half;
  for (const auto& b : ArchBoxes()) half.Occluder(b);
  half.Occluder(Box(5, 0, 0, 11, 4, 24));
  EXPECT_NEAR(*Score(half, *walker).total.raw_occluder_fraction, 2.0 / 5.0, 1e-12);
}

TEST(OccluderConcavity, OneVoxelDilationOfTheArchIsWithinTolerance) {
  const auto walker = Mask({Box(5, 0, 0, 9, 4, 19)}, kH);  // hugging the left post
  Map dilated;
  for (const auto& b : ArchBoxes()) {
    openvdb::CoordBBox d = b;
    d.expand(1);
    dilated.Occluder(d);
  }
  const ConcavityScore s = Score(dilated, *walker);
  EXPECT_EQ(s.total.revealed_voxels, 5 * 5 * 20);
  EXPECT_EQ(s.total.scored_voxels, 4 * 5 * 20);  // x = 5 touches the post: not scored
  EXPECT_DOUBLE_EQ(*s.total.raw_occluder_fraction, 0.0);
}

TEST(OccluderConcavity, PersonSeenThroughThePassageRevealsIt) {
  // Camera in front of the arch (y < 0) looking through the passage at a person behind it (y 15..19).
  const std::vector<Camera> cameras = {FrontCamera()};
  const auto behind = PersonBehindTheArch();
  Map filled;
  filled.Occluder(Box(0, 0, 0, 24, 4, 29));
  const ConcavityScore seen = Score(filled, *behind, cameras);
  EXPECT_GT(seen.total.revealed_voxels, 100);
  EXPECT_LT(seen.total.revealed_voxels, seen.total.concavity_voxels);
  EXPECT_DOUBLE_EQ(*seen.total.raw_occluder_fraction, 1.0);
  // Without the camera the person behind reveals nothing.
  EXPECT_EQ(Score(filled, *behind).total.revealed_voxels, 0);
}

TEST(OccluderConcavity, PassageHiddenByAWallIsNotRevealed) {
  // As above, but a wall stands between the camera and the arch, or between the arch and the
  // person: the camera never sees the person through the passage, so no free-space evidence.
  const std::vector<Camera> cameras = {FrontCamera()};
  const auto behind = PersonBehindTheArch();
  Map filled;
  filled.Occluder(Box(0, 0, 0, 24, 4, 29));
  const std::int64_t open = Score(filled, *behind, cameras).total.revealed_voxels;
  ASSERT_GT(open, 100);
  EXPECT_EQ(Score(filled, *behind, cameras, {Box(-10, -12, 0, 34, -11, 36)}).total.revealed_voxels, 0);
  EXPECT_EQ(Score(filled, *behind, cameras, {Box(-10, 8, 0, 34, 9, 36)}).total.revealed_voxels, 0);
  // A low wall that hides only the lower part of the passage from the camera keeps the upper part.
  const std::int64_t partly = Score(filled, *behind, cameras, {Box(-10, -12, 0, 34, -11, 8)}).total.revealed_voxels;
  EXPECT_GT(partly, 0);
  EXPECT_LT(partly, open);
}

TEST(OccluderConcavity, SeparateAndDiagonallyTouchingBoxes) {
  EXPECT_EQ(ConnectedComponents(*Mask({Box(0, 0, 0, 2, 2, 2), Box(5, 0, 0, 6, 2, 2)}, kH)).size(), 2u);
  EXPECT_EQ(ConnectedComponents(*Mask({Box(0, 0, 0, 2, 2, 2), Box(3, 3, 3, 4, 4, 4)}, kH)).size(), 1u);
  EXPECT_TRUE(ConnectedComponents(*Mask({}, kH)).empty());
}

}  // namespace
}  // namespace obscura::eval
