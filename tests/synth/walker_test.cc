// SPDX-License-Identifier: Apache-2.0
/// @file walker_test.cc
/// @brief The walking person: on the ground, of the right height, following its path.
#include "obscura/synth/walker.h"

#include <gtest/gtest.h>

namespace obscura::synth {
namespace {

PersonSpec StraightWalk() {
  PersonSpec p;
  p.path_m = {{-2.0, 0.0}, {2.0, 0.0}};
  p.speed_mps = 1.0;
  p.start_s = 0.5;
  return p;
}

TEST(PoseAt, AbsentBeforeStartAndAfterTheEndOfAnOpenPath) {
  const PersonSpec p = StraightWalk();
  EXPECT_FALSE(PoseAt(p, 1.75, 0.4).present);
  EXPECT_TRUE(PoseAt(p, 1.75, 0.5).present);
  EXPECT_TRUE(PoseAt(p, 1.75, 4.4).present);
  EXPECT_FALSE(PoseAt(p, 1.75, 4.6).present);
}

TEST(PoseAt, FollowsThePathAtItsSpeed) {
  const PersonSpec p = StraightWalk();
  const PersonPose pose = PoseAt(p, 1.75, 2.0);  // 1.5 s of walking
  EXPECT_NEAR(pose.ground_m.x(), -0.5, 1e-12);
  EXPECT_NEAR(pose.ground_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(pose.heading.x(), 1.0, 1e-12);
}

TEST(PoseAt, StaysOnTheGroundWithItsHeightThroughTheGaitCycle) {
  const PersonSpec p = StraightWalk();
  for (double t = 0.5; t < 4.4; t += 0.037) {
    const PersonPose pose = PoseAt(p, 1.80, t);
    ASSERT_TRUE(pose.present);
    EXPECT_GE(pose.bounds.min_m.z(), 0.0) << "no part below the ground at t=" << t;
    EXPECT_LT(pose.bounds.min_m.z(), 0.06) << "a foot is on the ground at t=" << t;
    // The pelvis bobs down by a few centimetres when the legs are apart.
    EXPECT_LE(pose.bounds.max_m.z(), 1.80 + 1e-9) << "head top at most the body height at t=" << t;
    EXPECT_GT(pose.bounds.max_m.z(), 1.80 - 0.08) << "head top near the body height at t=" << t;
    EXPECT_LT((pose.bounds.max_m - pose.bounds.min_m).head<2>().maxCoeff(), 1.2);
  }
}

TEST(PoseAt, LimbsSwingWhileWalkingAndNotWhileStanding) {
  PersonSpec standing = StraightWalk();
  standing.speed_mps = 0.0;
  const PersonPose s0 = PoseAt(standing, 1.75, 1.0), s1 = PoseAt(standing, 1.75, 2.0);
  for (size_t i = 0; i < s0.capsules.size(); ++i)
    EXPECT_NEAR((s0.capsules[i].shape.b_m - s1.capsules[i].shape.b_m).norm(), 0.0, 1e-12);
  const PersonSpec walk = StraightWalk();
  // Half a stride apart the left and right legs swap; the feet move relative to the pelvis.
  const PersonPose a = PoseAt(walk, 1.75, 1.0), b = PoseAt(walk, 1.75, 1.0 + 0.675);
  const Eigen::Vector3d foot_a = a.capsules[2].shape.a_m - Eigen::Vector3d(a.ground_m.x(), a.ground_m.y(), 0);
  const Eigen::Vector3d foot_b = b.capsules[2].shape.a_m - Eigen::Vector3d(b.ground_m.x(), b.ground_m.y(), 0);
  EXPECT_GT((foot_a - foot_b).norm(), 0.2);
}

TEST(PathPointAt, WrapsClosedPaths) {
  PersonSpec p;
  p.path_m = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.loop = true;
  EXPECT_NEAR(PathLengthM(p), 4.0, 1e-12);
  Eigen::Vector2d x, h;
  PathPointAt(p, 4.5, &x, &h);
  EXPECT_NEAR((x - Eigen::Vector2d(0.5, 0)).norm(), 0.0, 1e-12);
  PathPointAt(p, 3.5, &x, &h);
  EXPECT_NEAR((x - Eigen::Vector2d(0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(h.y(), -1.0, 1e-9);
}

}  // namespace
}  // namespace obscura::synth
