// SPDX-License-Identifier: Apache-2.0
/// @file reliability_diagnosis.h
/// @brief Why occluder voxels are (not) reliable: per-voxel and per-view figures of R (eq. 12)
///        on a map against the true occluder (`obscura occluder diagnose`, issue #20).
///
/// Map voxels are classed by their centre: *true* if the true occluder (a gt FloatGrid
/// `occluder`, > 0.5 inside, voxel ijk centred at ijk * truth_voxel_m) holds it, *far* if no true
/// voxel lies within one map voxel (the 27 map-voxel centres around it), else near. Only voxels
/// observed by some view (ρ_i > 0 for some i: X unobstructed with something dynamic behind it)
/// are counted. For every class the report gives: counts by the number of observing views n_obs,
/// occupied (p > p_threshold), reliable (also R > reliability_min), and for the true unreliable
/// voxels which term of R failed (p(O), n_obs below the floor, the opportunities ρ_i / P_d, the
/// see-through discounts σ_i / P_d). Per view: the share of true observed voxels it observed,
/// its mean opportunity term and see-through share.
#pragma once

#include <openvdb/openvdb.h>

#include <array>
#include <string>
#include <vector>

#include "obscura/occluder/occluder_map.h"

namespace obscura {

struct ReliabilityClassCounts {
  long observed = 0, occupied = 0, reliable = 0;
  long reliable_weighted = 0;  ///< reliable under Σ o_i (1 - s_i) / max(Σ o_i, floor) (a candidate form)
  std::array<long, 10> by_views{};           ///< observed voxels with n_obs = 1 .. 9, 10+ (index n - 1)
  std::array<long, 10> reliable_by_views{};  ///< of those, reliable
};

struct ReliabilityDiagnosis {
  ReliabilityClassCounts on_truth, near_truth, far_from_truth;
  /// True, occupied, unreliable voxels by the first failing term: n_obs < floor; else the mean
  /// opportunity term below the threshold with no see-through; else see-through.
  long unreliable_few_views = 0, unreliable_opportunity = 0, unreliable_see_through = 0;
  /// Mean of min(1, ρ_i / P_d) over the observing views of the true, occupied, unreliable voxels
  /// with n_obs >= the floor, and the mean share of those terms below 0.8.
  double unreliable_mean_opportunity = 0, unreliable_low_term_share = 0;
  struct View {
    long observed = 0;            ///< true observed voxels with ρ_i > 0
    double mean_opportunity = 0;  ///< mean min(1, ρ_i / P_d) over those
    double full_share = 0;        ///< share of those with ρ_i / P_d >= 0.95
    double seen_through_share = 0;  ///< share of those with σ_i > P_d / 2
  };
  std::vector<View> views;
  double p_detect = 0.9;
  /// Development aid (OBSCURA_DIAG_VARIANTS set): per candidate (floor 3..6 x evidence > 0/4/8),
  /// reliable voxels on / near / far, and the far ones by distance 2..5, more (map voxels).
  std::array<std::array<long, 10>, 12> variants{};
};

ReliabilityDiagnosis DiagnoseReliability(const OccluderMap& map, const openvdb::FloatGrid& truth_occluder,
                                         double truth_voxel_m, const OccluderThresholds& thresholds = {});

std::string ToText(const ReliabilityDiagnosis& d);

}  // namespace obscura
