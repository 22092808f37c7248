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
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bench_scene.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/scene.h"
#include "obscura/volume/probabilistic_hull.h"
#include "obscura/pipeline/reconstruct.h"
#include "pipeline/view_evidence.h"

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

// Real evidence: OBSCURA_BENCH_SCENE (a dataset's scene.yaml), OBSCURA_BENCH_FRAME (default: the
// middle of its frame range) and OBSCURA_BENCH_MODELS (background/colour model cache, default a
// temporary folder: the first run learns them), background subtraction with robust fusion.
// Real(): the constant ε = 0.4 of SilhouetteSensorOptions (BM_HullReal*, the benchmark of sessions
// 4-8); RealAdaptive(): what `obscura reconstruct` does by default on background subtraction
// (`--fusion auto` = adaptive: ReconstructOptions' evidence defaults, ε estimated per view and
// image region from the scene's sample frames before the first hull, BM_HullRealAdaptive*), so that
// its ratios predict `obscura bench`. Empty (skipped) without OBSCURA_BENCH_SCENE.
// OBSCURA_BENCH_EVIDENCE (a folder, optional): the evidence maps are read from it when it holds
// them (raw float32 files, one per camera and variant), else computed and written there, so that
// hull timings stay comparable while the appearance code changes.
struct RealEvidence {
  bench::BenchScene scene;
  double logit_offset = 0;
  bool ok = false;
};
RealEvidence LoadRealEvidence(bool adaptive) {
  RealEvidence out;
  const char* scene_file = std::getenv("OBSCURA_BENCH_SCENE");
  if (scene_file == nullptr) return out;
  const Scene scene = LoadScene(scene_file);
  const char* frame_env = std::getenv("OBSCURA_BENCH_FRAME");
  const int frame = frame_env ? std::atoi(frame_env) : (scene.frame_range.first + scene.frame_range.last) / 2;
  const char* models_env = std::getenv("OBSCURA_BENCH_MODELS");
  const std::filesystem::path models =
      models_env ? std::filesystem::path(models_env) : std::filesystem::temp_directory_path() / "obscura-bench-models";
  ForegroundEvidenceOptions evidence = adaptive ? ReconstructOptions().evidence : ForegroundEvidenceOptions();
  evidence.sensor.fusion = ViewFusion::kRobust;
  evidence.estimate_view_miss = adaptive;
  out.scene.cameras = scene.cameras;
  out.scene.volume = scene.volume;
  const char* cache_env = std::getenv("OBSCURA_BENCH_EVIDENCE");
  auto cache_file = [&](size_t c) {
    return std::filesystem::path(cache_env) / ((adaptive ? "adaptive_f" : "robust_f") + std::to_string(frame) + "_" +
                                               scene.cameras[c].name + ".f32");
  };
  bool cached = cache_env != nullptr;
  for (size_t c = 0; cached && c < scene.cameras.size(); ++c) cached = std::filesystem::exists(cache_file(c));
  if (cached) {
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      cv::Mat e(scene.cameras[c].image_height, scene.cameras[c].image_width, CV_32FC1);
      std::ifstream in(cache_file(c), std::ios::binary);
      in.read(reinterpret_cast<char*>(e.data), static_cast<std::streamsize>(e.total() * sizeof(float)));
      if (!in) throw InputError(cache_file(c).string() + ": truncated evidence cache (delete it)");
      out.scene.evidence.push_back(e);
    }
  } else {
    pipeline_internal::ViewEvidence views(scene, false, models, evidence, AppearanceStoreOptions{});
    const FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      out.scene.evidence.push_back(views.Compute(static_cast<int>(c), frames.Read(static_cast<int>(c), frame)));
      const cv::Mat e = out.scene.evidence.back().isContinuous() ? out.scene.evidence.back()
                                                                 : out.scene.evidence.back().clone();
      if (cache_env)
        WriteFileAtomically(cache_file(c), [&](const std::filesystem::path& tmp) {
          std::ofstream f(tmp, std::ios::binary);
          f.write(reinterpret_cast<const char*>(e.data), static_cast<std::streamsize>(e.total() * sizeof(float)));
        });
    }
  }
  out.logit_offset = evidence.sensor.PriorLogitOffset();
  out.ok = true;
  return out;
}
const RealEvidence& Real() {
  static const RealEvidence r = LoadRealEvidence(false);
  return r;
}
const RealEvidence& RealAdaptive() {
  static const RealEvidence r = LoadRealEvidence(true);
  return r;
}

void RunHull(benchmark::State& state, const bench::BenchScene& scene, bool dense, double logit_offset = 0.0) {
  HullOptions options;
  options.dense = dense;
  options.logit_offset = logit_offset;
  HullStats stats;
  openvdb::FloatGrid::Ptr last;
  // Phase wall times (HullStats), summed over the iterations.
  double phase[6] = {0, 0, 0, 0, 0, 0};
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    HullResult r = ComputeProbabilisticHull(scene.cameras, scene.evidence, scene.volume, options);
    stats = r.stats;
    const double p[6] = {stats.prepare_s, stats.coarse_s, stats.leaves_s, stats.assembly_s, stats.seen_s, stats.stats_s};
    for (int i = 0; i < 6; ++i) phase[i] += p[i];
    benchmark::DoNotOptimize(r.p_object);
    last = r.p_object;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["cpu_s_per_frame"] = (ProcessCpuSeconds() - cpu0) / iterations;
  const char* phase_names[6] = {"ms_prepare", "ms_coarse", "ms_leaves", "ms_assembly", "ms_seen", "ms_stats"};
  for (int i = 0; i < 6; ++i) state.counters[phase_names[i]] = 1e3 * phase[i] / iterations;
  if (dense) {  // acceptance: sparse equals dense within tolerance on this scene
    options.dense = false;
    const HullResult sparse = ComputeProbabilisticHull(scene.cameras, scene.evidence, scene.volume, options);
    double iou, max_dp;
    Agreement(*sparse.p_object, *last, scene.volume, &iou, &max_dp);
    state.counters["sparse_iou"] = iou;
    // Leaves of the sparse grid by the range of the exact (dense) posteriors over their voxels.
    long r05 = 0, r10 = 0, r20 = 0, full = 0;
    auto dense_acc = last->getConstAccessor();
    for (auto leaf = sparse.p_object->tree().cbeginLeaf(); leaf; ++leaf) {
      float mn = 1, mx = 0;
      const openvdb::CoordBBox bb = leaf->getNodeBoundingBox();
      for (auto it = bb.begin(); it; ++it) {
        if (!dense_acc.isValueOn(*it)) continue;
        const float p = dense_acc.getValue(*it);
        mn = std::min(mn, p);
        mx = std::max(mx, p);
      }
      r05 += mx - mn <= 0.05f;
      r10 += mx - mn <= 0.1f;
      r20 += mx - mn <= 0.2f;
      full += leaf->isValueMaskOn();
    }
    state.counters["leaves_range_le_0.05"] = r05;
    state.counters["leaves_range_le_0.10"] = r10;
    state.counters["leaves_range_le_0.20"] = r20;
    state.counters["leaves_full"] = full;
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
void RunReal(benchmark::State& state, const RealEvidence& real, bool dense) {
  if (!real.ok) {
    state.SkipWithError("set OBSCURA_BENCH_SCENE=<scene.yaml> (and OBSCURA_BENCH_MODELS, OBSCURA_BENCH_FRAME)");
    for (auto _ : state) {
    }
    return;
  }
  RunHull(state, real.scene, dense, real.logit_offset);
}
void BM_HullRealSparse(benchmark::State& state) { RunReal(state, Real(), false); }
void BM_HullRealDense(benchmark::State& state) { RunReal(state, Real(), true); }
void BM_HullRealAdaptiveSparse(benchmark::State& state) { RunReal(state, RealAdaptive(), false); }
void BM_HullRealAdaptiveDense(benchmark::State& state) { RunReal(state, RealAdaptive(), true); }

BENCHMARK(BM_HullPlazaSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullPlazaDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HullPlazaRobustSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullPlazaRobustDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HullPlazaNoisySparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullRealSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullRealDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_HullRealAdaptiveSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_HullRealAdaptiveDense)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_HullCourtyardSparse)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
