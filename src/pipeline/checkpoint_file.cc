// SPDX-License-Identifier: Apache-2.0
/// @file checkpoint_file.cc
/// @brief checkpoint/checkpoint.json: writing and reading (see checkpoint.h). Depends on core only,
///        so the checkpoint loader's fuzz target (fuzz/) links it alone.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "checkpoint.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

namespace {
constexpr int kCheckpointVersion = 1;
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
  // Only the files of older checkpoints go: with --checkpoint-every <= the frames in flight, the
  // map of a later checkpoint frame can already be on disk (its occluder update ran ahead of this
  // frame's write) and must survive, else that checkpoint would name a missing map.
  auto older = [&](const std::string& name, const std::string& prefix) {
    int frame = 0;
    return name.rfind(prefix, 0) == 0 && std::sscanf(name.c_str() + prefix.size(), "%d", &frame) == 1 &&
           frame < c.last_frame;
  };
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (older(name, "occluder_") && entry.path().extension() == ".ot") fs::remove(entry.path(), ec);
    if (older(name, "multiobject_") && entry.is_directory(ec)) fs::remove_all(entry.path(), ec);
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
  // Names inside the checkpoint folder, as WriteCheckpoint writes them: nothing outside it.
  auto plain_name = [&](const std::string& name, const char* prefix, const char* key) {
    if (!name.empty() && (name.rfind(prefix, 0) != 0 || name.find('/') != std::string::npos || name.find("..") != std::string::npos))
      throw InputError(file.string() + ": key '" + key + "': '" + name + "' is not a " + prefix +
                       "* name inside the checkpoint folder");
  };
  plain_name(c.occluder_map, "occluder_", "occluder_map");
  plain_name(c.multi_object_state, "multiobject_", "multi_object_state");
  if (!c.parameters.is_object()) throw InputError(file.string() + ": key 'parameters': expected an object");
  if (!c.occluder_map.empty() && !fs::exists(dir / c.occluder_map))
    throw InputError(file.string() + ": its occluder map '" + c.occluder_map + "' is missing");
  if (!c.multi_object_state.empty() && !fs::is_directory(dir / c.multi_object_state))
    throw InputError(file.string() + ": its multi-object state folder '" + c.multi_object_state + "' is missing");
  return c;
}

}  // namespace obscura::pipeline_internal
