// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv.cc
/// @brief tracks.csv text and atomic write.
#include "obscura/multiobject/tracks_csv.h"

#include <cstdio>

#include "obscura/core/atomic_file.h"

namespace obscura::multiobject {

std::string FormatTracksCsv(const std::vector<TrackRecord>& rows) {
  std::string out = "frame,label,x,y,z,volume_m3,state\n";
  char line[256];
  for (const TrackRecord& r : rows) {
    std::snprintf(line, sizeof(line), "%d,%d,%.4f,%.4f,%.4f,%.5f,%s\n", r.frame, r.label, r.x_m,
                  r.y_m, r.z_m, r.volume_m3, r.state.c_str());
    out += line;
  }
  return out;
}

void WriteTracksCsv(const std::filesystem::path& path, const std::vector<TrackRecord>& rows) {
  WriteTextFileAtomically(path, FormatTracksCsv(rows));
}

}  // namespace obscura::multiobject
