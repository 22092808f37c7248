// SPDX-License-Identifier: Apache-2.0
/// @file soft_prior.h
/// @brief The per-voxel label prior p(G) of eqs. (13), (20) and (24): a cylindrical soft prior
///        around each localized object (Sect. 4.2), the compactness constraint for the next frame.
///
/// p(G ≠ ∅ | X) = p_dyn(X) = p_dynamic + (p_dynamic_inside − p_dynamic) · max_k g(d_k): the
/// voxels inside a localized object's cylinder are a priori more likely occupied (compactness),
/// elsewhere the single-label hull's prior p_dynamic holds; p(G = ∅) = 1 − p_dyn(X). The dynamic
/// mass is split over the non-empty labels in proportion to weights:
///   object k localized at c_k:  w_k(X) = floor + (peak − floor) · g(d),  d = |X_xy − c_k|,
///                               g(d) = 1 for d <= radius, exp(−(d − radius)² / (2 σ²)) beyond;
///   object k not localized (new, lost or never seen): w_k = unlocalized_weight;
///   U: w_U = unknown_weight.
/// The raised p_dyn inside cylinders decides the voxels that no view can observe: a voxel inside
/// object k, hidden behind k's own front surface in every view, has f_i(k) = f_i(∅) in all views
/// (eqs. 15, 23), so its posterior is its prior. With the defaults a voxel inside a tracked person's cylinder gives that person 4/(4 + 1 + ...)
/// of the dynamic mass, and almost none (floor 0.1) to tracked persons far away, so a label cannot
/// jump across the scene, while U and unlocalized labels stay possible everywhere (new objects,
/// re-identification of returning ones).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject {

struct SoftPriorOptions {
  /// p(G ≠ ∅) before any view (the single-label hull's prior).
  double p_dynamic = 0.5;
  /// p(G ≠ ∅) inside the cylinder (d <= radius) of a localized object.
  double p_dynamic_inside = 0.75;
  /// Cylinder radius (m) around a localized object's ground position, and the σ (m) of its
  /// Gaussian fall-off. The radius covers a person's half-width plus one frame of motion.
  double radius_m = 0.4;
  double sigma_m = 0.2;
  /// Weights (see the file comment).
  double peak_weight = 4.0;
  double floor_weight = 0.1;
  double unlocalized_weight = 1.0;
  double unknown_weight = 1.0;
  bool Check(std::string* error) const;
};

/// Where an object is expected in the coming frame.
struct ObjectPriorState {
  bool localized = false;
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
};

/// g(d): 1 inside the radius, Gaussian fall-off beyond.
double CylinderProfile(double distance_m, const SoftPriorOptions& options);
/// w_k at ground distance d from a localized object's centre.
double CylinderWeight(double distance_m, const SoftPriorOptions& options);

/// Priors of all active voxels; objects[k - 1] is object label index k. Rows sum to 1.
LabelDistributions ComputeLabelPriors(const ActiveVoxels& active,
                                      const std::vector<ObjectPriorState>& objects,
                                      const SoftPriorOptions& options);

}  // namespace obscura::multiobject
