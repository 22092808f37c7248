// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct_options.cc
/// @brief ReconstructOptions: validation (Check). Its fields by key (run.json "parameters",
///        --config, config/reconstruct.yaml): options_fields.cc.
#include <cmath>
#include <string>

#include "obscura/pipeline/reconstruct.h"

namespace obscura {

bool ReconstructOccluderOptions::Check(std::string* error) const {
  if (every < 1) {
    *error = "every must be >= 1, got " + std::to_string(every);
    return false;
  }
  std::string sub;
  if (!map.Check(&sub)) {
    *error = "map: " + sub;
    return false;
  }
  if (!integrator.Check(&sub)) {
    *error = "integrator: " + sub;
    return false;
  }
  if (!prior.Check(&sub)) {
    *error = "prior: " + sub;
    return false;
  }
  if (!(thresholds.p_threshold > 0 && thresholds.p_threshold < 1) ||
      !(thresholds.reliability_min >= 0 && thresholds.reliability_min < 1)) {
    *error = "thresholds: p_threshold must be in (0, 1) and reliability_min in [0, 1)";
    return false;
  }
  return true;
}

bool ReconstructOptions::Check(std::string* error) const {
  if (out_dir.empty()) {
    *error = "out_dir is required";
    return false;
  }
  if (!(label_threshold > 0 && label_threshold < 1)) {
    *error = "label_threshold must be in (0, 1), got " + std::to_string(label_threshold);
    return false;
  }
  if (max_frames_in_flight < 1) {
    *error = "max_frames_in_flight must be >= 1, got " + std::to_string(max_frames_in_flight);
    return false;
  }
  if (report_frames < 1) {
    *error = "report_frames must be >= 1, got " + std::to_string(report_frames);
    return false;
  }
  if (report_thumbnail_width < 32) {
    *error = "report_thumbnail_width must be >= 32, got " + std::to_string(report_thumbnail_width);
    return false;
  }
  if (std::abs(hull.p_object_prior - evidence.sensor.p_object_prior) > 1e-12) {
    *error = "hull.p_object_prior (" + std::to_string(hull.p_object_prior) +
             ") and evidence.sensor.p_object_prior (" + std::to_string(evidence.sensor.p_object_prior) +
             ") must be equal: they are the same prior p(G = 1) of eq. (24)";
    return false;
  }
  std::string sub;
  if (!mesh.Check(&sub)) {
    *error = "mesh: " + sub;
    return false;
  }
  if (!evidence.Check(&sub)) {
    *error = "evidence: " + sub;
    return false;
  }
  if (!appearance.Check(&sub)) {
    *error = "appearance: " + sub;
    return false;
  }
  if (!hull.Check(&sub)) {
    *error = "hull: " + sub;
    return false;
  }
  if (!occluder.Check(&sub)) {
    *error = "occluder: " + sub;
    return false;
  }
  if (!budget.Check(&sub)) {
    *error = "budget: " + sub;
    return false;
  }
  if (multi_object.enabled && !multi_object.Check(&sub)) {
    *error = "multi_object: " + sub;
    return false;
  }
  if (checkpoint_every < 0) {
    *error = "checkpoint_every must be >= 0 (0: no checkpoints), got " + std::to_string(checkpoint_every);
    return false;
  }
  return true;
}

}  // namespace obscura
