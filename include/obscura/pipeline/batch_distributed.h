// SPDX-License-Identifier: Apache-2.0
/// @file batch_distributed.h
/// @brief `mpirun -np K obscura batch ...`: the frames split across K ranks (docs/cluster.md).
///
/// Rank r of K runs RunBatch (batch.h) on the r-th contiguous chunk of the frame range in its own
/// job folder <out>/ranks/rank_<r>_of_<K>/ (checkpoints, models, occluder map of the chunk, report),
/// whose frames/ is a link to <out>/frames, so every frame's grids land in <out>/frames as in a
/// single-process run. Then the occluder evidence is reduced in sparse form onto rank 0: each rank
/// sends its chunk's map (the .ot octree: quantized log-odds sum and per-view maxima per voxel with
/// evidence) and rank 0 merges them with OccluderMap::Merge, exactly `obscura occluder merge`;
/// the sums are integers (kLogOddsQuantum), so the merged map equals the single-process map.
/// Rank 0 writes <out>/occluder/occluder.{ot,bt,vdb} and marks <out>/batch.json complete.
/// A rank that fails (exception) fails the job: rank 0 names the rank, its frames and its error,
/// with the exit code of that error. Rerunning the same command resumes each rank's chunk.
/// Not supported with K > 1 (UsageError): --multi-object (chunk stitching not done),
/// --occluder-prior (two passes not done) and --occluder-map.
#pragma once

#include <string>

#include "obscura/core/scene.h"
#include "obscura/pipeline/batch.h"

namespace obscura {

/// True when started by mpirun / srun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK is set).
bool LaunchedUnderMpi();

/// The frames of rank `rank` of `ranks`: contiguous chunks, sizes differing by at most one, in
/// rank order; empty (first > last) when there are more ranks than frames.
FrameRange RankFrames(const FrameRange& all, int rank, int ranks);

/// The MPI job (see above); with one rank, RunBatch in options.out_dir. UsageError when built
/// without MPI (OBSCURA_MPI off).
BatchSummary RunDistributedBatch(const Scene& scene, const ReconstructOptions& options,
                                 const std::string& command_line);

}  // namespace obscura
