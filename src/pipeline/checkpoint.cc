// SPDX-License-Identifier: Apache-2.0
/// @file checkpoint.cc
/// @brief checkpoint/ of `obscura reconstruct`: the resume parameters and the resume check (see
///        checkpoint.h; the file itself is checkpoint_file.cc).
#include "checkpoint.h"

#include <cstdint>
#include <cstdio>

#include "obscura/core/error.h"

namespace obscura::pipeline_internal {
namespace fs = std::filesystem;

nlohmann::json ResumeRelevantParameters(const ReconstructOptions& options, const Scene& scene,
                                        const FrameRange& frames) {
  nlohmann::json p = ToJson(options);
  // Proven not to change any output value (tests: frames in flight, resume) or not an output of the
  // frame loop (report, checkpoint cadence).
  for (const char* key : {"resume", "max_frames_in_flight", "report", "report_frames",
                          "report_thumbnail_width", "checkpoint_every", "budget"})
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

void CheckResumable(const Checkpoint& c, const nlohmann::json& parameters, const std::string& options_hash,
                    const FrameRange& frames, const fs::path& dir) {
  const std::string file = (dir / "checkpoint.json").string();
  // Another scene or another output folder: the checkpoint belongs to another run (bad input);
  // the same run with other options: a usage error (resume with the same options).
  for (const char* key : {"scene", "out_dir"})
    if (c.parameters.value(key, nlohmann::json()) != parameters.value(key, nlohmann::json()))
      throw InputError(file + ": key 'parameters." + key + "': the checkpoint is from another run (" +
                       c.parameters.value(key, nlohmann::json()).dump() + ", this run: " +
                       parameters.value(key, nlohmann::json()).dump() + "); run without --resume");
  if (c.options_hash != options_hash)
    throw UsageError("reconstruct --resume: the options differ from the checkpointed run in " + file + " (" +
                     DifferingKeys(c.parameters, parameters) + "); resume with the same options, or run without --resume");
  if (c.last_frame < frames.first || c.last_frame > frames.last)
    throw InputError(file + ": key 'last_frame': " + std::to_string(c.last_frame) + " is outside the frames " +
                     std::to_string(frames.first) + ".." + std::to_string(frames.last) + " of the checkpointed run");
}

}  // namespace obscura::pipeline_internal
