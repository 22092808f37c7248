// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv.cc
/// @brief tracks.csv parser: header-driven columns, errors name the file and line.
#include "obscura/eval/tracks_csv.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    const size_t b = field.find_first_not_of(" \t\r"), e = field.find_last_not_of(" \t\r");
    fields.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

}  // namespace

std::vector<TrackRow> ReadTracksCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open tracks file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file.string() + ": empty file, expected a header line");
  std::map<std::string, int> column;
  const std::vector<std::string> header = SplitCsvLine(line);
  for (size_t i = 0; i < header.size(); ++i) column[header[i]] = static_cast<int>(i);
  for (const char* required : {"frame", "label", "x", "y"})
    if (!column.count(required))
      throw InputError(file.string() + ": header lacks column '" + required +
                       "' (expected frame,label,x,y,z,volume_m3,state)");
  std::vector<TrackRow> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    const std::string where = file.string() + ":" + std::to_string(line_number);
    auto field = [&](const char* name) -> const std::string* {
      const auto it = column.find(name);
      if (it == column.end()) return nullptr;
      if (it->second >= static_cast<int>(f.size()))
        throw InputError(where + ": expected " + std::to_string(header.size()) + " fields");
      return &f[it->second];
    };
    auto number = [&](const char* name, double fallback) {
      const std::string* s = field(name);
      if (s == nullptr) return fallback;
      try {
        size_t used = 0;
        const double v = std::stod(*s, &used);
        if (used != s->size() || !std::isfinite(v)) throw std::invalid_argument("");
        return v;
      } catch (const std::exception&) {
        throw InputError(where + ": column '" + name + "': expected a finite number, got '" + *s + "'");
      }
    };
    auto integer = [&](const char* name) {
      const double v = number(name, 0);
      if (v != std::floor(v)) throw InputError(where + ": column '" + name + "': expected an integer");
      return static_cast<int>(v);
    };
    TrackRow row;
    row.frame = integer("frame");
    row.label = integer("label");
    row.x_m = number("x", 0);
    row.y_m = number("y", 0);
    row.z_m = number("z", 0);
    row.volume_m3 = number("volume_m3", 0);
    if (const std::string* s = field("state")) row.state = *s;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace obscura::eval
