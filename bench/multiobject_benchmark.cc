// SPDX-License-Identifier: Apache-2.0
/// @file multiobject_benchmark.cc
/// @brief Algorithm 1 per frame on a cluster-sized analytic scene: 5 people within 3 m, 8
///        cameras (640x480), 2 cm voxels, known appearance models (as the paper's CLUSTER).
///
/// Each iteration is one whole ProcessFrame: single-label hull (volume module, coarse-to-fine),
/// projections, colour likelihoods, coarse inference, dominant buffers, refined inference,
/// discovery and localization. Counters give the per-stage seconds of the last frame and the
/// active voxel count. Run: build-*/bench/bench_multiobject --benchmark_min_time=3
/// MO_DECIDED_EMPTY_P=1 (environment) runs the full evaluation (MultiObjectOptions::decided_empty_p)
/// for a same-run comparison; labelled_voxels counts the refined argmax != ∅. MO_BLOCKS=0 turns
/// the coarse-to-fine block evaluation off (MultiObjectOptions::blocks.enabled), MO_FINE_PASSES=k
/// sets blocks.fine_passes.
/// The allocator is set as `obscura reconstruct` sets it (apps/obscura/cmd_reconstruct.cc: freed
/// per-frame buffers stay in the heap), so the benchmark measures the stage as the CLI runs it and
/// not the kernel's page faults on fresh mmap'd blocks (about a quarter of the time without it).
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cstdlib>

#include "obscura/multiobject/analytic_scene.h"
#include "obscura/multiobject/multi_object_tracker.h"

namespace obscura::multiobject {
namespace {

std::vector<AnalyticPerson> Cluster() {
  const double xy[5][2] = {{-0.9, -0.6}, {0.2, -1.0}, {1.0, 0.1}, {-0.2, 0.5}, {-1.0, 0.9}};
  const cv::Vec3b bgr[5] = {{40, 40, 200}, {200, 60, 30}, {30, 170, 60}, {30, 200, 220}, {170, 40, 170}};
  std::vector<AnalyticPerson> persons;
  for (int k = 0; k < 5; ++k) {
    AnalyticPerson p;
    p.label = k + 1;
    p.center_xy_m = {xy[k][0], xy[k][1]};
    p.radius_m = 0.2;
    p.height_m = 1.75;
    p.bgr = bgr[k];
    persons.push_back(p);
  }
  return persons;
}

void BM_AlgorithmOnePerFrame_Cluster(benchmark::State& state) {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);  // as cmd_reconstruct.cc
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  openvdb::initialize();
  const auto cameras = MakeRingCameras(8, 6.0, 2.8, Eigen::Vector3d(0, 0, 0.9), 640, 480, 520);
  const auto persons = Cluster();
  const AnalyticViews views = RenderAnalyticViews(cameras, persons, 3.0, 1);
  VolumeSpec volume;
  volume.min_m = Eigen::Vector3d(-2.0, -2.0, 0.0);
  volume.max_m = Eigen::Vector3d(2.0, 2.0, 2.0);
  volume.voxel_size_m = 0.02;
  MultiObjectOptions options;
  if (const char* e = std::getenv("MO_DECIDED_EMPTY_P")) options.decided_empty_p = std::atof(e);
  if (const char* e = std::getenv("MO_BLOCKS")) options.blocks.enabled = std::atoi(e) != 0;
  if (const char* e = std::getenv("MO_FINE_PASSES")) options.blocks.fine_passes = std::atoi(e);
  MultiObjectTracker tracker(cameras, volume, options);
  for (const AnalyticPerson& p : persons) {
    std::vector<ColorGmm> models;
    for (const Camera& c : cameras) models.push_back(UniformColorModel(p.bgr, 8.0, p.label, c.name));
    tracker.AddObject(p.label, models);
  }
  MultiObjectFrameInput in;
  in.bgr = views.bgr;
  in.log_background = views.log_background;
  MultiObjectFrameResult r = tracker.ProcessFrame(in);  // warm-up: localizes, sets the priors
  for (auto _ : state) {
    ++in.frame;
    r = tracker.ProcessFrame(in);
    benchmark::DoNotOptimize(r.refined.p.data());
  }
  long labelled = 0, confident_empty = 0;
  for (size_t v = 0; v < r.refined.voxels(); ++v) {
    const float* p = r.refined.Row(v);
    labelled += std::max_element(p, p + r.refined.num_labels) != p;
    confident_empty += p[0] >= 0.99f;
  }
  state.counters["labelled_voxels"] = static_cast<double>(labelled);
  state.counters["confident_empty_voxels"] = static_cast<double>(confident_empty);
  state.counters["active_voxels"] = static_cast<double>(r.active.size() + r.decided_empty_voxels);
  state.counters["decided_empty_voxels"] = static_cast<double>(r.decided_empty_voxels);
  state.counters["hull_s"] = r.timing.hull_s;
  state.counters["likelihoods_s"] = r.timing.likelihoods_s;
  state.counters["coarse_s"] = r.timing.coarse_s;
  state.counters["buffers_s"] = r.timing.buffers_s;
  state.counters["refined_s"] = r.timing.refined_s;
  state.counters["discovery_s"] = r.timing.discovery_s;
  state.counters["localization_s"] = r.timing.localization_s;
  state.counters["labels"] = tracker.NumObjects();
  state.counters["refined_evaluations"] = static_cast<double>(r.refined_evaluations);
  state.counters["block_evaluations"] = static_cast<double>(r.block_evaluations);
  state.counters["fine_voxels"] = static_cast<double>(r.fine_voxels);
  state.counters["total_s"] = r.timing.total_s;
}
BENCHMARK(BM_AlgorithmOnePerFrame_Cluster)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace obscura::multiobject

BENCHMARK_MAIN();
