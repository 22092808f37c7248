// SPDX-License-Identifier: Apache-2.0
/// @file batch.cc
/// @brief `obscura batch` (see batch.h): batch.json, the resume decision, RunReconstruction.
#include "obscura/pipeline/batch.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "checkpoint.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

constexpr int kBatchVersion = 1;

nlohmann::json ReadBatchJson(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  try {
    nlohmann::json j = nlohmann::json::parse(text.str());
    if (j.at("version").get<int>() != kBatchVersion)
      throw InputError(file.string() + ": batch.json version " + j.at("version").dump() + ", expected " +
                       std::to_string(kBatchVersion));
    (void)j.at("parameters");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a valid batch.json (" + e.what() + ")");
  }
}

void WriteBatchJson(const fs::path& file, const nlohmann::json& parameters, const std::string& command_line,
                    bool completed) {
  const nlohmann::json j = {{"version", kBatchVersion},
                            {"parameters", parameters},
                            {"command_line", command_line},
                            {"completed", completed}};
  WriteTextFileAtomically(file, j.dump(2) + "\n");
}

/// Removes the temporaries of WriteFileAtomically (".tmp.<pid>.<n>.<name>") that a killed run
/// left under `out_dir`; returns how many. One job per folder, so none belongs to a live writer.
int RemoveStaleTemporaries(const fs::path& out_dir) {
  int removed = 0;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(out_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->path().filename().string().rfind(".tmp.", 0) == 0) stale.push_back(it->path());
  for (const fs::path& p : stale) removed += fs::remove_all(p, ec) > 0;
  return removed;
}

}  // namespace

nlohmann::json BatchParameters(const Scene& scene, const ReconstructOptions& options) {
  const FrameRange frames = options.frames.value_or(scene.frame_range);
  return pipeline_internal::ResumeRelevantParameters(options, scene, frames);
}

bool OpenBatchJob(const fs::path& batch_json, const nlohmann::json& parameters, const std::string& command_line) {
  if (!fs::exists(batch_json)) {
    WriteBatchJson(batch_json, parameters, command_line, false);
    return false;
  }
  const nlohmann::json job = ReadBatchJson(batch_json);
  if (job.at("parameters") != parameters)
    throw UsageError("batch: " + batch_json.string() + " is a job with other options (" +
                     pipeline_internal::DifferingKeys(job.at("parameters"), parameters) +
                     "); rerun it with the same options, or give another --out for a new job");
  return job.value("completed", false);
}

void CompleteBatchJob(const fs::path& batch_json, const nlohmann::json& parameters, const std::string& command_line,
                      const nlohmann::json& extra) {
  nlohmann::json j = {{"version", kBatchVersion},
                      {"parameters", parameters},
                      {"command_line", command_line},
                      {"completed", true}};
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  WriteTextFileAtomically(batch_json, j.dump(2) + "\n");
}

BatchSummary RunBatch(const Scene& scene, ReconstructOptions options, const std::string& command_line) {
  BatchSummary summary;
  summary.batch_json = options.out_dir / "batch.json";
  const nlohmann::json parameters = BatchParameters(scene, options);
  if (OpenBatchJob(summary.batch_json, parameters, command_line)) {
    summary.already_complete = true;
    spdlog::info("batch: {} is complete; nothing to do", options.out_dir.string());
    return summary;
  }
  if (const int n = RemoveStaleTemporaries(options.out_dir))
    spdlog::info("batch: removed {} temporary files of an interrupted write", n);
  options.resume = fs::exists(options.out_dir / "checkpoint" / "checkpoint.json");
  summary.reconstruct = RunReconstruction(scene, options, command_line);
  summary.resumed_after_frame = summary.reconstruct.resumed_after_frame;
  CompleteBatchJob(summary.batch_json, parameters, command_line, nlohmann::json::object());
  return summary;
}

}  // namespace obscura
