// SPDX-License-Identifier: Apache-2.0
/// @file cmd_eval.cc
/// @brief `obscura eval <dataset> <result-dir> [--json] [--csv FILE]`: score a result against gt/.
#include <iostream>

#include "command_registry.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/eval/evaluate.h"
#include "obscura/report/plot_run_summary.h"

namespace {

struct EvalArgs {
  std::string dataset;
  std::string result_dir;
  bool json = false;
  std::string csv;
  std::string frames;  // "first:last"
  bool no_occluder = false;
  bool no_occluded = false;
  double ghost_distance_m = 0.10;
};

obscura::FrameRange ParseFrames(const std::string& text) {
  const size_t colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("");
    size_t a = 0, b = 0;
    const int first = std::stoi(text.substr(0, colon), &a), last = std::stoi(text.substr(colon + 1), &b);
    if (a != colon || b != text.size() - colon - 1) throw std::invalid_argument("");
    return {first, last};
  } catch (const std::exception&) {
    throw obscura::UsageError("--frames: expected FIRST:LAST (inclusive), got '" + text + "'");
  }
}

void SetupEval(CLI::App& root) {
  auto* cmd = root.add_subcommand("eval", "Score a result folder against a dataset's ground truth (gt/)");
  auto args = std::make_shared<EvalArgs>();
  cmd->add_option("dataset", args->dataset, "Dataset folder (or its scene.yaml) with gt/")->required();
  cmd->add_option("result", args->result_dir, "Result folder of `obscura reconstruct`")->required();
  cmd->add_flag("--json", args->json, "Print a JSON summary instead of text");
  cmd->add_option("--csv", args->csv, "Write the per-frame table to this CSV file");
  cmd->add_option("--frames", args->frames, "Frames to score, FIRST:LAST (default: the scene's frame_range)");
  cmd->add_flag("--no-occluder", args->no_occluder, "Do not score the occluder map");
  cmd->add_flag("--no-occluded", args->no_occluded,
                "Do not score occluded_recall / occluded_recall_2 (they read gt/silhouettes and gt/masks)");
  cmd->add_option("--ghost-distance", args->ghost_distance_m,
                  "Ghost radius, metres: predicted volume farther than this from every true object")->capture_default_str();
  cmd->callback([args] {
    obscura::eval::EvalOptions options;
    options.ghost_distance_m = args->ghost_distance_m;
    options.score_occluder = !args->no_occluder;
    options.score_occluded = !args->no_occluded;
    if (!args->frames.empty()) options.frames = ParseFrames(args->frames);
    const obscura::eval::EvalSummary summary = obscura::eval::EvaluateResult(args->dataset, args->result_dir, options);
    if (!args->csv.empty()) obscura::WriteTextFileAtomically(args->csv, obscura::eval::PerFrameCsv(summary));
    const nlohmann::json json = obscura::eval::ToJson(summary);
    // The result's report shows the scores in its summary (report/eval_summary.js).
    const std::filesystem::path report_dir = std::filesystem::path(args->result_dir) / "report";
    if (std::filesystem::is_directory(report_dir)) obscura::WriteEvalSummary(report_dir, json);
    if (args->json) std::cout << json.dump(2) << "\n";
    else std::cout << obscura::eval::ToText(summary);
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupEval);
