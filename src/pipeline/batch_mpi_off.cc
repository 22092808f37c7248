// SPDX-License-Identifier: Apache-2.0
/// @file batch_mpi_off.cc
/// @brief RunDistributedBatch in a build without MPI (OBSCURA_MPI off): a clear UsageError.
#include "obscura/core/error.h"
#include "obscura/pipeline/batch_distributed.h"

namespace obscura {

BatchSummary RunDistributedBatch(const Scene&, const ReconstructOptions&, const std::string&) {
  throw UsageError("batch: started by mpirun, but this obscura is built without MPI (configure with "
                   "-DOBSCURA_MPI=ON and Debian's libopenmpi-dev; docs/cluster.md)");
}

}  // namespace obscura
