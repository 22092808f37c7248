// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv.h
/// @brief Reading tracks.csv of a result folder (shared/spec/outputs.md).
///
/// Format: a header line naming the columns, then one row per (frame, label):
/// `frame,label,x,y,z,volume_m3,state` with state tracked | lost | new. Columns are found by their
/// header names (so extra columns are allowed); frame, label, x and y are required.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace obscura::eval {

struct TrackRow {
  int frame = 0;
  int label = 0;
  double x_m = 0, y_m = 0, z_m = 0;  // world, metres
  double volume_m3 = 0;
  std::string state;  // "tracked", "lost", "new" (empty if the column is absent)
};

/// Throws InputError naming the file (and line) on a missing file, missing column or bad value.
std::vector<TrackRow> ReadTracksCsv(const std::filesystem::path& file);

}  // namespace obscura::eval
