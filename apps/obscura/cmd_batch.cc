// SPDX-License-Identifier: Apache-2.0
/// @file cmd_batch.cc
/// @brief `obscura batch <scene.yaml> --out <dir> [--frames a:b] [reconstruct's options]`: the
///        restartable offline job (pipeline/batch.h, docs/batch.md). Rerunning the same command
///        resumes; a changed option is refused with the keys named. `mpirun -np K obscura batch`
///        splits the frames across K ranks (batch_distributed.h, docs/cluster.md).
#include <iostream>

#include "command_registry.h"
#include "obscura/core/scene.h"
#include "obscura/pipeline/batch.h"
#include "obscura/pipeline/batch_distributed.h"
#include "reconstruct_cli.h"

namespace {

void SetupBatch(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "batch", "Offline job: reconstruct, resumed where it stopped when the same command is rerun (docs/batch.md)");
  auto a = obscura::cli::AddReconstructOptions(cmd, /*with_resume=*/false);
  cmd->callback([a, cmd] {
    const obscura::Scene scene = obscura::LoadScene(obscura::cli::SceneArg(*a));
    const obscura::ReconstructOptions o = obscura::cli::ToReconstructOptions(*a, *cmd, scene);
    obscura::cli::KeepFreedFrameBuffersInTheHeap();
    // Under mpirun / srun the frames are split across the ranks (docs/cluster.md).
    const obscura::BatchSummary s = obscura::LaunchedUnderMpi()
                                        ? obscura::RunDistributedBatch(scene, o, obscura::cli::CommandLine())
                                        : obscura::RunBatch(scene, o, obscura::cli::CommandLine());
    if (s.already_complete) {
      std::cout << "job complete: " << s.batch_json.string() << " (nothing to do)\n";
      return;
    }
    obscura::cli::PrintReconstructSummary(s.reconstruct, obscura::cli::JsonArg(*a));
    if (!obscura::cli::JsonArg(*a)) std::cout << "job:           " << s.batch_json.string() << "\n";
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupBatch);
