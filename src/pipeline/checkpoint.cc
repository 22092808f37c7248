// SPDX-License-Identifier: Apache-2.0
/// @file checkpoint.cc
/// @brief checkpoint/ of `obscura reconstruct` (see checkpoint.h).
#include "checkpoint.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

namespace {
constexpr int kCheckpointVersion = 1;
}

nlohmann::json ResumeRelevantParameters(const ReconstructOptions& options, const Scene& scene,
                                        const FrameRange& frames) {
  nlohmann::json p = ToJson(options);
  // Proven not to change any output value (tests: frames in flight, resume) or not an output of the
  // frame loop (report, checkpoint cadence).
  for (const char* key : {"resume", "max_frames_in_flight", "report", "report_frames",
                          "report_thumbnail_width", "checkpoint_every"})
    p.erase(key);
  p["frames"] = {frames.first, frames.last};
  p["scene"] = fs::absolute(scene.scene_file).lexically_normal().string();
  return p;
}

std::string OptionsHash(const nlohmann::json& parameters) {
  const std::string text = parameters.dump();  // object keys are sorted: canonical
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {
/// Dotted paths under `prefix` whose values differ between a and b (objects recursively).
void AddDifferingKeys(const nlohmann::json& a, const nlohmann::json& b, const std::string& prefix,
                      std::vector<std::string>* out) {
  if (a == b) return;
  if (!a.is_object() || !b.is_object()) {
    out->push_back(prefix);
    return;
  }
  const std::string dot = prefix.empty() ? "" : prefix + ".";
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key())) out->push_back(dot + it.key());
    else AddDifferingKeys(it.value(), b.at(it.key()), dot + it.key(), out);
  for (auto it = b.begin(); it != b.end(); ++it)
    if (!a.contains(it.key())) out->push_back(dot + it.key());
}
}  // namespace

std::string DifferingKeys(const nlohmann::json& a, const nlohmann::json& b) {
  std::vector<std::string> keys;
  AddDifferingKeys(a, b, "", &keys);
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

std::string CheckpointMapName(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "occluder_%06d.ot", frame);
  return buf;
}

std::string CheckpointMultiObjectStateName(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "multiobject_%06d", frame);
  return buf;
}

void WriteCheckpoint(const fs::path& dir, const Checkpoint& c) {
  nlohmann::json series = nlohmann::json::array();
  for (const auto& s : c.occluder_volume)
    series.push_back({{"frame", s.frame}, {"volume_m3", s.volume_m3}, {"reliable_volume_m3", s.reliable_volume_m3}});
  const nlohmann::json j = {{"version", kCheckpointVersion},
                            {"last_frame", c.last_frame},
                            {"options_hash", c.options_hash},
                            {"parameters", c.parameters},
                            {"occluder_map", c.occluder_map},
                            {"occluder_volume", series},
                            {"multi_object_state", c.multi_object_state}};
  WriteTextFileAtomically(dir / "checkpoint.json", j.dump(2) + "\n");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("occluder_", 0) == 0 && entry.path().extension() == ".ot" && name != c.occluder_map)
      fs::remove(entry.path(), ec);
    if (name.rfind("multiobject_", 0) == 0 && entry.is_directory(ec) && name != c.multi_object_state)
      fs::remove_all(entry.path(), ec);
  }
}

std::optional<Checkpoint> ReadCheckpoint(const fs::path& dir) {
  const fs::path file = dir / "checkpoint.json";
  if (!fs::exists(file)) return std::nullopt;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  Checkpoint c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    if (j.at("version").get<int>() != kCheckpointVersion)
      throw InputError(file.string() + ": checkpoint version " + j.at("version").dump() + ", expected " +
                       std::to_string(kCheckpointVersion));
    c.last_frame = j.at("last_frame").get<int>();
    c.options_hash = j.at("options_hash").get<std::string>();
    c.parameters = j.at("parameters");
    c.occluder_map = j.at("occluder_map").get<std::string>();
    c.multi_object_state = j.value("multi_object_state", std::string());
    for (const auto& s : j.at("occluder_volume"))
      c.occluder_volume.push_back({s.at("frame").get<int>(), s.at("volume_m3").get<double>(),
                                   s.at("reliable_volume_m3").get<double>()});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a valid checkpoint (" + e.what() + ")");
  }
  if (!c.occluder_map.empty() && !fs::exists(dir / c.occluder_map))
    throw InputError(file.string() + ": its occluder map '" + c.occluder_map + "' is missing");
  if (!c.multi_object_state.empty() && !fs::is_directory(dir / c.multi_object_state))
    throw InputError(file.string() + ": its multi-object state folder '" + c.multi_object_state + "' is missing");
  return c;
}

}  // namespace obscura::pipeline_internal
