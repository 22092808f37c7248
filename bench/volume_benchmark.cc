// SPDX-License-Identifier: Apache-2.0
/// @file volume_benchmark.cc
/// @brief ComputeProbabilisticHull per frame, sparse (coarse-to-fine) vs dense, on the analytic
///        `plaza` scene, and sparse on `courtyard` (800 M voxels, which no dense grid can hold).
///
/// Counters: cpu_s_per_frame (all threads, getrusage: meaningful on a loaded machine), grid_MB
/// (openvdb memUsage of the result), peak_rss_MB (getrusage; process-wide, so run one benchmark per
/// process for an honest peak: --benchmark_filter=...), active voxels, leaves, tiles, finest-level
/// exact evaluations, and for the dense run the IoU / max |dp| of the sparse result against it.
/// Timing is wall-clock (UseRealTime), TBB threads = all cores the process may use (pin with
/// `taskset -c 0,1` for the 2-core figure).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>

#include "bench_scene.h"
#include "obscura/volume/probabilistic_hull.h"

namespace {

using namespace obscura;

double PeakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // ru_maxrss is KiB on Linux
}

// CPU seconds of all threads of the process (user + system).
double ProcessCpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// IoU of the p >= 0.5 sets and max |dp| of two grids over the volume (the acceptance test).
void Agreement(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, const VolumeSpec& v, double* iou,
               double* max_dp) {
  auto aa = a.getConstAccessor();
  auto ba = b.getConstAccessor();
  long inter = 0, uni = 0;
  *max_dp = 0;
  const Eigen::Vector3i lo = v.IndexMin(), hi = v.IndexMax();
  for (int i = lo.x(); i <= hi.x(); ++i)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int k = lo.z(); k <= hi.z(); ++k) {
        const openvdb::Coord c(i, j, k);
        const float pa = aa.getValue(c), pb = ba.getValue(c);
        *max_dp = std::max(*max_dp, static_cast<double>(std::abs(pa - pb)));
        inter += pa >= 0.5f && pb >= 0.5f;
        uni += pa >= 0.5f || pb >= 0.5f;
      }
  *iou = uni ? static_cast<double>(inter) / uni : 1.0;
}

// plaza with Gaussian noise (sigma 0.5 in log-odds) on every evidence pixel: a rough stand-in
// for background-subtraction evidence, where footprints are rarely uniform.
const bench::BenchScene& NoisyPlaza() {
  static const bench::BenchScene s = [] {
    bench::BenchScene n = bench::MakePlaza();
    cv::RNG rng(9);
    for (cv::Mat& e : n.evidence) {
      cv::Mat noise(e.size(), CV_32FC1);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.5);
      e += noise;
    }
    return n;
  }();
  return s;
}

const bench::BenchScene& Plaza() {
  static const bench::BenchScene s = bench::MakePlaza();
  return s;
}

// plaza with the evidence of robust fusion (silhouette_sensor.h ViewFusion::kRobust, ε = 0.4):
// the reconstruct pipeline's recommended rule; the hull adds c = log(P_d / (1 - P_d)) to the prior.
const bench::BenchScene& RobustPlaza() {
  static const bench::BenchScene s = [] {
    bench::BenchScene r = bench::MakePlaza();
    SilhouetteSensorOptions sensor;
    sensor.fusion = ViewFusion::kRobust;
    for (size_t i = 0; i < r.evidence.size(); ++i) r.evidence[i] = EvidenceFromMask(r.masks[i], sensor);
    return r;
  }();
  return s;
}

const bench::BenchScene& Courtyard() {
  static const bench::BenchScene s = bench::MakeCourtyard();
  return s;
}

void RunHull(benchmark::State& state, const bench::BenchScene& scene, bool dense, double logit_offset = 0.0) {
  HullOptions options;
  options.dense = dense;
  options.logit_offset = logit_offset;
  HullStats stats;
  openvdb::FloatGrid::Ptr last;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    HullResult r = ComputeProbabilisticHull(scene.cameras, scene.evidence, scene.volume, options);
    stats = r.stats;
    benchmark::DoNotOptimize(r.p_object);
    last = r.p_object;
  }
  state.counters["cpu_s_per_frame"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  if (dense) {  // acceptance: sparse equals dense within tolerance on this scene
    options.dense = false;
    const HullResult sparse = ComputeProbabilisticHull(scene.cameras, scene.evidence, scene.volume, options);
    double iou, max_dp;
    Agreement(*sparse.p_object, *last, scene.volume, &iou, &max_dp);
    state.counters["sparse_iou"] = iou;
    state.counters["sparse_max_dp"] = max_dp;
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
void BM_HullPlazaNoisySparse(benchmark::State& state) { RunHull(state, NoisyPlaza(), false); }
double RobustOffset() {
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kRobust;
  return sensor.PriorLogitOffset();
}
void BM_HullPlazaRobustSparse(benchmark::State& state) { RunHull(state, RobustPlaza(), false, RobustOffset()); }
void BM_HullPlazaRobustDense(benchmark::State& state) { RunHull(state, RobustPlaza(), true, RobustOffset()); }

BENCHMARK(BM_HullPlazaSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullPlazaDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HullPlazaRobustSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullPlazaRobustDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HullPlazaNoisySparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullCourtyardSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
