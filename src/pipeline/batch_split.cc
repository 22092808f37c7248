// SPDX-License-Identifier: Apache-2.0
/// @file batch_split.cc
/// @brief The frame split of `mpirun obscura batch` and the launch test (batch_distributed.h).
#include <cstdlib>

#include "obscura/pipeline/batch_distributed.h"

namespace obscura {

bool LaunchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

FrameRange RankFrames(const FrameRange& all, int rank, int ranks) {
  const int n = all.Count(), base = n / ranks, extra = n % ranks;
  const int first = all.first + rank * base + std::min(rank, extra);
  const int count = base + (rank < extra ? 1 : 0);
  return FrameRange{first, first + count - 1};
}

}  // namespace obscura
