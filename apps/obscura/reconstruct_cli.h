// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct_cli.h
/// @brief The options of `obscura reconstruct` (cmd_reconstruct.cc), shared with `obscura batch`
///        (cmd_batch.cc) so that both commands take the same options with one source of defaults.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "obscura/core/scene.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura::cli {

struct ReconstructArgs;

/// Adds the scene positional and every option of `reconstruct` to `cmd`; `--resume` only if asked.
std::shared_ptr<ReconstructArgs> AddReconstructOptions(CLI::App* cmd, bool with_resume);
/// The scene.yaml argument.
const std::string& SceneArg(const ReconstructArgs& a);
/// `--json`: print run.json instead of the text summary.
bool JsonArg(const ReconstructArgs& a);
/// The parsed arguments as ReconstructOptions (`--fusion auto` resolved for the scene): the
/// `--config` file's tree first, then every flag given on `cmd`'s command line.
ReconstructOptions ToReconstructOptions(const ReconstructArgs& a, const CLI::App& cmd, const Scene& scene);
/// mallopt settings for the frame loop (process-wide; call once before the first frame).
void KeepFreedFrameBuffersInTheHeap();
/// This process's command line (from /proc/self/cmdline), for run.json.
std::string CommandLine();
/// Prints where the results are, or with `json` the run.json document (stdout).
void PrintReconstructSummary(const ReconstructSummary& s, bool json = false);

}  // namespace obscura::cli
