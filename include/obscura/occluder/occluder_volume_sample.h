// SPDX-License-Identifier: Apache-2.0
/// @file occluder_volume_sample.h
/// @brief One point of the occluder volume over time (the paper's Figs. 8-9): what the frame loop
///        records after each occluder update, what checkpoint.json and run.json store, and what
///        the report's occluder-volume plot (report/plot_occluder_volume.h) draws.
#pragma once

namespace obscura {

struct OccluderVolumeSample {
  int frame = 0;
  double volume_m3 = 0;           ///< voxels with p(O) >= 0.5 (map resolution^3 each)
  double reliable_volume_m3 = 0;  ///< of which reliable (R > 0.8)
};

}  // namespace obscura
