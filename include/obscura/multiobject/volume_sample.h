// SPDX-License-Identifier: Apache-2.0
/// @file volume_sample.h
/// @brief Volume of one label at one frame (e.g. the unidentified label U of a multi-object run):
///        the record the report's per-label volume plot (report/plot_label_volume.h) reads
///        besides the tracks.csv rows.
#pragma once

namespace obscura {

struct VolumeSample {
  int frame = 0;
  double volume_m3 = 0;
};

}  // namespace obscura
