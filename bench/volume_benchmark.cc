// SPDX-License-Identifier: Apache-2.0
/// @file volume_benchmark.cc
/// @brief ComputeProbabilisticHull per frame, sparse (coarse-to-fine) vs dense, on the analytic
///        `plaza` scene, and sparse on `courtyard` (800 M voxels, which no dense grid can hold).
///
/// Counters: grid_MB (openvdb memUsage of the result), peak_rss_MB (getrusage; process-wide, so run
/// one benchmark per process for an honest peak: --benchmark_filter=...), active voxels, leaves,
/// tiles and finest-level exact evaluations. Timing is wall-clock (UseRealTime), TBB threads = all
/// cores the process may use.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "bench_scene.h"
#include "obscura/volume/probabilistic_hull.h"

namespace {

using namespace obscura;

double PeakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // ru_maxrss is KiB on Linux
}

const bench::BenchScene& Plaza() {
  static const bench::BenchScene s = bench::MakePlaza();
  return s;
}

const bench::BenchScene& Courtyard() {
  static const bench::BenchScene s = bench::MakeCourtyard();
  return s;
}

void RunHull(benchmark::State& state, const bench::BenchScene& scene, bool dense) {
  HullOptions options;
  options.dense = dense;
  HullStats stats;
  for (auto _ : state) {
    HullResult r = ComputeProbabilisticHull(scene.cameras, scene.evidence, scene.volume, options);
    stats = r.stats;
    benchmark::DoNotOptimize(r.p_object);
  }
  state.counters["grid_MB"] = stats.memory_bytes / 1048576.0;
  state.counters["peak_rss_MB"] = PeakRssMb();
  state.counters["active_voxels"] = static_cast<double>(stats.active_voxels);
  state.counters["leaves"] = static_cast<double>(stats.leaf_nodes);
  state.counters["tiles"] = static_cast<double>(stats.active_tiles);
  state.counters["exact_evals"] = static_cast<double>(stats.voxels_evaluated_per_level.back());
  state.counters["volume_voxels"] = static_cast<double>(scene.volume.VoxelCount());
}

void BM_HullPlazaSparse(benchmark::State& state) { RunHull(state, Plaza(), false); }
void BM_HullPlazaDense(benchmark::State& state) { RunHull(state, Plaza(), true); }
void BM_HullCourtyardSparse(benchmark::State& state) { RunHull(state, Courtyard(), false); }

BENCHMARK(BM_HullPlazaSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullPlazaDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HullCourtyardSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
