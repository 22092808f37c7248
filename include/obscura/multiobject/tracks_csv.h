// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv.h
/// @brief Writing tracks.csv (shared/spec/outputs.md): `frame,label,x,y,z,volume_m3,state`.
///
/// One row per (frame, known label). state: `new` (the frame the label was created), `tracked`
/// (present this frame), `lost` (known but not present: x, y, z are its last known position).
/// Positions in world metres, volume in m³. Written atomically (WriteTextFileAtomically).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace obscura::multiobject {

struct TrackRecord {
  int frame = 0;
  int label = 0;
  double x_m = 0, y_m = 0, z_m = 0;
  double volume_m3 = 0;
  std::string state;  ///< "tracked", "lost" or "new"
};

/// The file's text: header line, then the rows in the given order.
std::string FormatTracksCsv(const std::vector<TrackRecord>& rows);
void WriteTracksCsv(const std::filesystem::path& path, const std::vector<TrackRecord>& rows);
/// Reads a file written by WriteTracksCsv (a resumed run keeps the rows of the frames before its
/// checkpoint); FormatTracksCsv(ReadTracksCsv(f)) reproduces f's text. Throws InputError naming
/// the file and line if it is missing or not in this format.
std::vector<TrackRecord> ReadTracksCsv(const std::filesystem::path& path);

}  // namespace obscura::multiobject
