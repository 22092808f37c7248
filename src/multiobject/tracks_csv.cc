// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv.cc
/// @brief tracks.csv text and atomic write.
#include "obscura/multiobject/tracks_csv.h"

#include <cstdio>
#include <fstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"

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

std::vector<TrackRecord> ReadTracksCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != "frame,label,x,y,z,volume_m3,state")
    throw InputError(path.string() + ": line 1: expected the header 'frame,label,x,y,z,volume_m3,state'");
  std::vector<TrackRecord> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    TrackRecord r;
    char state[32] = {0};
    int consumed = 0;
    if (std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%lf,%31[a-z]%n", &r.frame, &r.label, &r.x_m, &r.y_m, &r.z_m,
                    &r.volume_m3, state, &consumed) != 7 ||
        consumed != static_cast<int>(line.size()))
      throw InputError(path.string() + ": line " + std::to_string(number) +
                       ": expected frame,label,x,y,z,volume_m3,state, got '" + line + "'");
    r.state = state;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace obscura::multiobject
