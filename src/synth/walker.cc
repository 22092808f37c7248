// SPDX-License-Identifier: Apache-2.0
/// @file walker.cc
/// @brief Gait cycle of the capsule people (see walker.h for the model).
#include "obscura/synth/walker.h"

#include <algorithm>
#include <cmath>

namespace obscura::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStrideM = 1.35;         // distance of one full gait cycle (two steps), for 1.75 m
constexpr double kHeadingWindowM = 0.35;  // the heading is the chord over +-this distance

int Segments(const PersonSpec& p) {
  const int n = static_cast<int>(p.path_m.size());
  return p.loop ? n : n - 1;
}

}  // namespace

double PathLengthM(const PersonSpec& p) {
  double len = 0;
  const int n = static_cast<int>(p.path_m.size());
  for (int i = 0; i < Segments(p); ++i) len += (p.path_m[(i + 1) % n] - p.path_m[i]).norm();
  return len;
}

void PathPointAt(const PersonSpec& p, double d, Eigen::Vector2d* point, Eigen::Vector2d* heading) {
  const int n = static_cast<int>(p.path_m.size());
  const double len = PathLengthM(p);
  if (n == 1 || len <= 0) {
    *point = p.path_m[0];
    *heading = Eigen::Vector2d::UnitX();
    return;
  }
  auto at = [&](double s) {
    s = p.loop ? std::fmod(std::fmod(s, len) + len, len) : std::clamp(s, 0.0, len);
    for (int i = 0; i < Segments(p); ++i) {
      const Eigen::Vector2d a = p.path_m[i], b = p.path_m[(i + 1) % n];
      const double l = (b - a).norm();
      if (s <= l || i == Segments(p) - 1) return Eigen::Vector2d(l > 0 ? a + (b - a) * std::min(1.0, s / l) : a);
      s -= l;
    }
    return p.path_m.back();
  };
  *point = at(d);
  Eigen::Vector2d chord = at(d + kHeadingWindowM) - at(d - kHeadingWindowM);
  if (chord.norm() < 1e-9) chord = at(d + 1e-3) - at(d - 1e-3);
  *heading = chord.norm() > 1e-12 ? Eigen::Vector2d(chord.normalized()) : Eigen::Vector2d::UnitX();
}

PersonPose PoseAt(const PersonSpec& p, double height_m, double t) {
  PersonPose pose;
  if (t < p.start_s) return pose;
  const double len = PathLengthM(p);
  const bool standing = p.speed_mps <= 0 || len <= 0;
  const double d = standing ? 0.0 : (t - p.start_s) * p.speed_mps;
  if (!standing && !p.loop && d > len) return pose;  // walked off the end: gone
  pose.present = true;
  PathPointAt(p, d, &pose.ground_m, &pose.heading);

  const double s = height_m / 1.75;  // all body dimensions are for a 1.75 m person, scaled
  const double phase = standing ? 0.0 : 2.0 * kPi * d / (kStrideM * s);
  pose.gait_phase_rad = std::fmod(phase, 2.0 * kPi);
  const Eigen::Vector3d fwd(pose.heading.x(), pose.heading.y(), 0.0);
  const Eigen::Vector3d left(-pose.heading.y(), pose.heading.x(), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  auto limb = [&](double forward_angle, double side, double abduction) {
    return Eigen::Vector3d(std::sin(forward_angle) * fwd + std::sin(abduction) * side * left -
                           std::cos(forward_angle) * up).normalized();
  };

  const double thigh = 0.44 * s, shin = 0.43 * s, ankle_z = 0.08 * s;
  const double amp = standing ? 0.0 : 0.42;
  struct Leg { double side, hip_angle, knee_flex; };
  Leg legs[2];
  for (int i = 0; i < 2; ++i) {
    const double ph = phase + (i == 0 ? 0.0 : kPi);  // left leg leads with phase 0
    legs[i].side = i == 0 ? 1.0 : -1.0;
    legs[i].hip_angle = amp * std::sin(ph);
    // Knee flexion peaks in mid-swing (leg moving forward: cos(ph) > 0).
    legs[i].knee_flex = standing ? 0.02 : 0.06 + 0.6 * std::pow(std::max(0.0, std::cos(ph)), 1.5);
  }
  double extent = 0;
  for (const Leg& l : legs)
    extent = std::max(extent, thigh * std::cos(l.hip_angle) + shin * std::cos(l.hip_angle - l.knee_flex));
  const double hip_z = ankle_z + extent;  // the lower foot touches the ground
  const Eigen::Vector3d pelvis(pose.ground_m.x(), pose.ground_m.y(), hip_z);

  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, BodyPart part) {
    pose.capsules.push_back({Primitive::Capsule(a, b, r), part});
  };
  for (const Leg& l : legs) {
    const Eigen::Vector3d hip = pelvis + l.side * 0.095 * s * left;
    const Eigen::Vector3d knee = hip + thigh * limb(l.hip_angle, l.side, 0.02);
    const Eigen::Vector3d ankle = knee + shin * limb(l.hip_angle - l.knee_flex, l.side, 0.0);
    add(hip, knee, 0.075 * s, BodyPart::kThigh);
    add(knee, ankle, 0.055 * s, BodyPart::kShin);
    add(ankle, ankle + 0.13 * s * fwd - 0.03 * s * up, 0.045 * s, BodyPart::kFoot);
  }
  add(pelvis + 0.09 * s * left + 0.02 * s * up, pelvis - 0.09 * s * left + 0.02 * s * up, 0.11 * s, BodyPart::kHips);
  add(pelvis + 0.12 * s * up, pelvis + 0.43 * s * up, 0.14 * s, BodyPart::kTorso);
  add(pelvis + 0.49 * s * up + 0.16 * s * left, pelvis + 0.49 * s * up - 0.16 * s * left, 0.065 * s, BodyPart::kShoulders);
  add(pelvis + 0.50 * s * up, pelvis + 0.62 * s * up, 0.05 * s, BodyPart::kNeck);
  const Eigen::Vector3d head = pelvis + 0.70 * s * up;
  add(head, head, 0.10 * s, BodyPart::kHead);  // top at 0.95 + 0.70 + 0.10 = 1.75 (standing)
  const double arm_amp = standing ? 0.0 : 0.35;
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const double swing = -arm_amp * std::sin(phase + (i == 0 ? 0.0 : kPi));  // anti-phase to the leg
    const double elbow = 0.2 + 0.3 * std::max(0.0, swing / 0.35);
    const Eigen::Vector3d shoulder = pelvis + 0.47 * s * up + side * 0.215 * s * left;
    const Eigen::Vector3d elbow_p = shoulder + 0.29 * s * limb(swing, side, 0.12);
    const Eigen::Vector3d hand = elbow_p + 0.27 * s * limb(swing + elbow, side, 0.06);
    add(shoulder, elbow_p, 0.045 * s, BodyPart::kUpperArm);
    add(elbow_p, hand, 0.04 * s, BodyPart::kForearm);
  }
  for (const auto& c : pose.capsules) pose.bounds.Extend(c.shape.Bounds());
  return pose;
}

}  // namespace obscura::synth
