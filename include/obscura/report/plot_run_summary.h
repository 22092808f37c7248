// SPDX-License-Identifier: Apache-2.0
/// @file plot_run_summary.h
/// @brief The summary at the top of report/index.html (docs/report.md): inputs, effective
///        parameters, timings per stage, warnings, and, once `obscura eval` has scored the run
///        against ground truth, its figures.
///
/// run.json is assembled after the report's images, so the summary is data, not HTML:
/// WriteRunSummary writes report/run_summary.js (`window.OBSCURA_RUN = <run.json>;`), and
/// `obscura eval` writes report/eval_summary.js (`window.OBSCURA_EVAL = <eval JSON>;`). index.html
/// loads both with <script src> (works from file://; a missing one is skipped) and renders them.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace obscura {

/// Writes report_dir/run_summary.js from the run.json document (atomically).
std::filesystem::path WriteRunSummary(const std::filesystem::path& report_dir, const nlohmann::json& run_json);

/// Writes report_dir/eval_summary.js from `obscura eval --json`'s document (atomically).
std::filesystem::path WriteEvalSummary(const std::filesystem::path& report_dir, const nlohmann::json& eval_json);

/// The summary's section of index.html (placeholders, the <script> tags and the renderer).
std::string RunSummaryHtml();

/// Style rules of the summary (inside index.html's <style>).
std::string RunSummaryCss();

}  // namespace obscura
