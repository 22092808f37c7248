// SPDX-License-Identifier: Apache-2.0
/// @file truth_positions.cc
/// @brief Tolerant reader of the generator's per-frame object positions (see the header).
#include "obscura/eval/truth_positions.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

using nlohmann::json;

bool ReadPosition(const json& entry, Eigen::Vector2d* xy) {
  for (const char* key : {"ground", "ground_position", "ground_xy", "position", "xy", "center", "centre", "root"}) {
    const auto it = entry.find(key);
    if (it == entry.end()) continue;
    const json& p = *it;
    if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number()) {
      *xy = Eigen::Vector2d(p[0].get<double>(), p[1].get<double>());
      return true;
    }
    if (p.is_object() && p.contains("x") && p.contains("y") && p["x"].is_number() && p["y"].is_number()) {
      *xy = Eigen::Vector2d(p["x"].get<double>(), p["y"].get<double>());
      return true;
    }
  }
  return false;
}

bool Skipped(const json& entry) {
  for (const char* key : {"present", "partly_in_volume", "inside_volume"}) {
    const auto it = entry.find(key);
    if (it != entry.end() && it->is_boolean() && !it->get<bool>()) return true;
  }
  return false;
}

bool IntField(const json& entry, const char* key, int* value) {
  const auto it = entry.find(key);
  if (it == entry.end() || !it->is_number_integer()) return false;
  *value = it->get<int>();
  return true;
}

void ReadPerFrame(const json& frames, TruthPositions* out) {
  for (const json& f : frames) {
    int frame = 0;
    if (!f.is_object() || !IntField(f, "frame", &frame)) continue;
    const auto objects = f.find("objects");
    if (objects == f.end() || !objects->is_array()) continue;
    for (const json& o : *objects) {
      int label = 0;
      Eigen::Vector2d xy;
      if (!o.is_object() || !IntField(o, "label", &label)) continue;
      if (!Skipped(o) && ReadPosition(o, &xy)) out->by_frame[frame][label] = xy;
      const auto inside = o.find("in_volume");
      if (inside != o.end() && inside->is_boolean()) out->wholly_inside[frame][label] = inside->get<bool>();
    }
  }
}

void ReadPerObject(const json& objects, TruthPositions* out) {
  for (const json& o : objects) {
    int label = 0;
    if (!o.is_object() || !IntField(o, "label", &label)) continue;
    for (const char* key : {"frames", "track", "trajectory", "positions"}) {
      const auto track = o.find(key);
      if (track == o.end() || !track->is_array()) continue;
      for (const json& s : *track) {
        int frame = 0;
        Eigen::Vector2d xy;
        if (s.is_object() && IntField(s, "frame", &frame) && !Skipped(s) && ReadPosition(s, &xy))
          out->by_frame[frame][label] = xy;
      }
    }
  }
}

}  // namespace

bool TruthPositions::Has(int frame, int label) const {
  const auto f = by_frame.find(frame);
  return f != by_frame.end() && f->second.count(label) > 0;
}

TruthPositions ReadObjectsJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  json root;
  try {
    root = json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": malformed JSON: " + e.what());
  }
  TruthPositions out;
  out.source = "objects.json";
  if (root.is_array()) {
    ReadPerFrame(root, &out);
  } else if (root.is_object()) {
    if (root.contains("frames") && root["frames"].is_array()) ReadPerFrame(root["frames"], &out);
    if (root.contains("objects") && root["objects"].is_array()) ReadPerObject(root["objects"], &out);
  }
  return out;
}

}  // namespace obscura::eval
