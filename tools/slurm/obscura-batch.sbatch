#!/bin/bash
# Example Slurm job for `obscura batch` over MPI ranks (docs/cluster.md).
#   sbatch tools/slurm/obscura-batch.sbatch /shared/data/city/scene.yaml /shared/jobs/city
# Resubmitting the same script with the same arguments resumes every rank's chunk after its last
# checkpoint (same ranks: --ntasks is part of the job, a changed count is refused).
#SBATCH --job-name=obscura-batch
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=4          # ranks per node
#SBATCH --cpus-per-task=8            # TBB threads per rank (TBB follows the affinity mask)
#SBATCH --mem-per-cpu=1G             # ~8 GB per rank: the per-rank peak (frames in flight + map)
#SBATCH --time=12:00:00
#SBATCH --requeue                    # a node failure requeues the job: the rerun resumes
#SBATCH --output=%x-%j.out
set -euo pipefail

SCENE=${1:?usage: sbatch obscura-batch.sbatch <scene.yaml> <out dir on the shared file system> [options]}
OUT=${2:?usage: sbatch obscura-batch.sbatch <scene.yaml> <out dir> [options]}
shift 2

# The scene, its frames and <out> must be on a file system every node sees (frames/ of all ranks
# land in <out>/frames; rank 0 reads nothing of the others' but their reduced maps, sent over MPI).
# Background models: learn them once before the job (e.g. `obscura batch ... --frames 0:0 --models
# /shared/models/city`) and pass --models, so the ranks only load them.
export OMP_NUM_THREADS=1
srun --mpi=pmix --cpu-bind=cores obscura batch "$SCENE" --out "$OUT" \
  --checkpoint-every 25 --frames-in-flight 2 --no-report "$@"
