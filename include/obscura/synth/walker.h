// SPDX-License-Identifier: Apache-2.0
/// @file walker.h
/// @brief Articulated walking people: an analytic union of capsules posed by a gait cycle.
///
/// A person is 15 capsules (head, neck, torso, shoulders, hips, upper arms, forearms, thighs,
/// shins, feet) scaled by body height. The pose at time t is a function of the distance walked
/// along a ground-plane polyline: hips swing +-24 degrees with phase 2 pi s / stride, knees flex in
/// the swing phase, arms swing in anti-phase, and the pelvis height keeps the lower foot on the
/// ground (which gives the vertical bob of walking). Standing people (speed 0 or one waypoint)
/// have the neutral pose. Deterministic and closed-form: the same time always gives the same
/// capsules, which gt/objects.json records exactly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "obscura/synth/primitive.h"
#include "obscura/synth/synth_spec.h"

namespace obscura::synth {

enum class BodyPart : std::uint8_t {
  kHead, kNeck, kTorso, kShoulders, kHips, kUpperArm, kForearm, kThigh, kShin, kFoot
};

struct BodyCapsule {
  Primitive shape;  // a capsule, world coordinates
  BodyPart part = BodyPart::kTorso;
};

/// A person at one instant.
struct PersonPose {
  bool present = false;             // false before start_s and after the end of an open path
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();  // position on the ground plane
  Eigen::Vector2d heading = Eigen::Vector2d::UnitX();  // unit walking direction
  double gait_phase_rad = 0.0;
  std::vector<BodyCapsule> capsules;
  Aabb bounds;                      // of all capsules
};

/// Length of the path in metres (closed when loop).
double PathLengthM(const PersonSpec& person);
/// Position and unit heading after walking `distance_m` along the path (wraps when loop).
void PathPointAt(const PersonSpec& person, double distance_m, Eigen::Vector2d* point, Eigen::Vector2d* heading);
/// The pose of a person of the given height at time t (seconds).
PersonPose PoseAt(const PersonSpec& person, double height_m, double time_s);

}  // namespace obscura::synth
