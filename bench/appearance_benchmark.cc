// SPDX-License-Identifier: Apache-2.0
/// @file appearance_benchmark.cc
/// @brief Per-frame cost of the appearance maps on a 720x480 view: background log-likelihood
///        (radius 0 and 1), gain estimation, GMM table lookup vs direct, and the full evidence
///        (default = with shadows, without shadows, with one object GMM), the 3x3 window on every
///        pixel, the three-object mixture, and adaptive fusion in two passes vs one. OBSCURA_BENCH_THREADS=1: per-core cost.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <limits>
#include <opencv2/core/utility.hpp>

#include <ctime>
#include <malloc.h>
#include <filesystem>
#include <memory>
#include <vector>

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/scene.h"

namespace {

using namespace obscura;

struct Fixture {
  cv::Mat frame;
  BackgroundModel model;
  ColorGmm gmm, gmm_direct;
  Fixture() {
    // Background texture, and a live frame with sensor noise (σ = 3) and a 120x300 "person".
    cv::Mat mean8(480, 720, CV_8UC3);
    cv::RNG(1).fill(mean8, cv::RNG::UNIFORM, 20, 220);
    cv::Mat mean;
    mean8.convertTo(mean, CV_32FC3);
    model = BackgroundModel({"cam0", "", 0, 9, 1}, mean, cv::Mat(mean.size(), CV_32FC3, cv::Scalar::all(20)), 10, 16);
    cv::Mat noise(mean.size(), CV_32FC3);
    cv::RNG(4).fill(noise, cv::RNG::NORMAL, 0, 3);
    cv::Mat noisy = mean + noise;
    noisy.convertTo(frame, CV_8UC3);
    cv::Mat square = frame(cv::Rect(300, 100, 120, 300));
    cv::RNG(2).fill(square, cv::RNG::NORMAL, cv::Scalar(200, 60, 40), cv::Scalar::all(10));
    cv::Mat samples(5000, 1, CV_8UC3);
    cv::RNG(3).fill(samples, cv::RNG::NORMAL, cv::Scalar(200, 60, 40), cv::Scalar::all(10));
    gmm = ColorGmm::Train(samples, {"cam0", 1}, {});
    gmm_direct = ColorGmm({"cam0", 1}, gmm.Weights(), gmm.Means(), gmm.Covariances(), 0);
  }
};

Fixture& F() {
  static Fixture f;
  return f;
}

void BM_BackgroundLogLikelihood(benchmark::State& state) {
  const int radius = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(F().model.LogLikelihood(F().frame, {1, 1, 1}, radius));
}
BENCHMARK(BM_BackgroundLogLikelihood)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_EstimateColorCompensation(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(EstimateColorCompensation(F().frame, F().model, {}));
}
BENCHMARK(BM_EstimateColorCompensation)->Unit(benchmark::kMillisecond);

void BM_GmmLogLikelihoodTable(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(F().gmm.LogLikelihood(F().frame));
}
BENCHMARK(BM_GmmLogLikelihoodTable)->Unit(benchmark::kMillisecond);

void BM_GmmLogLikelihoodDirect(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(F().gmm_direct.LogLikelihood(F().frame));
}
BENCHMARK(BM_GmmLogLikelihoodDirect)->Unit(benchmark::kMillisecond);

void BM_EvidenceFromLogLikelihoods(benchmark::State& state) {
  const cv::Mat lb = F().model.LogLikelihood(F().frame);
  const cv::Mat lu(lb.size(), CV_32FC1, cv::Scalar(kLogUniformColorDensity));
  for (auto _ : state) benchmark::DoNotOptimize(EvidenceFromLogLikelihoods(lb, lu, {}));
}
BENCHMARK(BM_EvidenceFromLogLikelihoods)->Unit(benchmark::kMillisecond);

void BM_ComputeForegroundEvidence(benchmark::State& state) {
  ForegroundEvidenceOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeForegroundEvidence(F().frame, F().model, options));
}
BENCHMARK(BM_ComputeForegroundEvidence)->Unit(benchmark::kMillisecond);

void BM_ComputeForegroundEvidenceWithoutShadows(benchmark::State& state) {
  ForegroundEvidenceOptions options;
  options.shadow.enabled = false;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeForegroundEvidence(F().frame, F().model, options));
}
BENCHMARK(BM_ComputeForegroundEvidenceWithoutShadows)->Unit(benchmark::kMillisecond);

void BM_ComputeForegroundEvidenceWithGmm(benchmark::State& state) {
  ForegroundEvidenceOptions options;
  for (auto _ : state)
    benchmark::DoNotOptimize(ComputeForegroundEvidence(F().frame, F().model, options, {&F().gmm}));
}
BENCHMARK(BM_ComputeForegroundEvidenceWithGmm)->Unit(benchmark::kMillisecond);

// The 3x3 misregistration window on every pixel (accept = +inf: no pixel skips it).
void BM_BackgroundWindowEveryPixel(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(F().model.LogLikelihood(F().frame, {1, 1, 1}, 1, std::numeric_limits<float>::infinity()));
}
BENCHMARK(BM_BackgroundWindowEveryPixel)->Unit(benchmark::kMillisecond);

// The U / object mixture of three object models (plaza's case) and its evidence.
void BM_ObjectMixtureEvidence3(benchmark::State& state) {
  const PixelLikelihoods l = ComputePixelLikelihoods(F().frame, F().model, {&F().gmm, &F().gmm, &F().gmm}, {});
  for (auto _ : state) benchmark::DoNotOptimize(ForegroundEvidence(l, SilhouetteSensorOptions{}, 0.5));
}
BENCHMARK(BM_ObjectMixtureEvidence3)->Unit(benchmark::kMillisecond);

// Adaptive fusion with a per-pixel ε map: independent evidence + RobustEvidenceWithViewMiss (two
// passes) against the one-pass RobustEvidenceFromLogLikelihoods.
struct ViewMissInputs {
  cv::Mat lb, lu, eps;
  ViewMissInputs() {
    lb = F().model.LogLikelihood(F().frame);
    lu = cv::Mat(lb.size(), CV_32FC1, cv::Scalar(kLogUniformColorDensity));
    eps = cv::Mat(lb.size(), CV_32FC1);
    cv::RNG(5).fill(eps, cv::RNG::UNIFORM, 0.02, 0.8);
  }
};
void BM_ViewMissEvidenceTwoPass(benchmark::State& state) {
  static const ViewMissInputs in;
  SilhouetteSensorOptions independent;
  independent.fusion = ViewFusion::kIndependent;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        RobustEvidenceWithViewMiss(EvidenceFromLogLikelihoods(in.lb, in.lu, independent), in.eps, independent.p_detect));
}
BENCHMARK(BM_ViewMissEvidenceTwoPass)->Unit(benchmark::kMillisecond);
void BM_ViewMissEvidenceOnePass(benchmark::State& state) {
  static const ViewMissInputs in;
  for (auto _ : state)
    benchmark::DoNotOptimize(RobustEvidenceFromLogLikelihoods(in.lb, in.lu, in.eps, SilhouetteSensorOptions{}.p_detect));
}
BENCHMARK(BM_ViewMissEvidenceOnePass)->Unit(benchmark::kMillisecond);

// Real frames: OBSCURA_BENCH_SCENE (a dataset's scene.yaml), OBSCURA_BENCH_MODELS (model cache,
// default a temporary folder: the first run learns them), OBSCURA_BENCH_FRAME (default: the middle
// of the frame range). Skipped without OBSCURA_BENCH_SCENE.
struct RealFrame {
  std::unique_ptr<Scene> scene;
  std::unique_ptr<FrameSource> frames;
  std::vector<BackgroundModel> backgrounds;
  std::vector<std::vector<const ColorGmm*>> objects;  // per view
  std::vector<std::vector<ColorGmm>> object_models;
  std::vector<cv::Mat> images, eps;
  int frame = 0;
  bool ok = false;
};
const RealFrame& Real() {
  static const RealFrame r = [] {
    RealFrame out;
    const char* scene_file = std::getenv("OBSCURA_BENCH_SCENE");
    if (scene_file == nullptr) return out;
    out.scene = std::make_unique<Scene>(LoadScene(scene_file));
    const Scene& scene = *out.scene;
    const char* frame_env = std::getenv("OBSCURA_BENCH_FRAME");
    out.frame = frame_env ? std::atoi(frame_env) : (scene.frame_range.first + scene.frame_range.last) / 2;
    const char* models_env = std::getenv("OBSCURA_BENCH_MODELS");
    const std::filesystem::path models = models_env ? std::filesystem::path(models_env)
                                                    : std::filesystem::temp_directory_path() / "obscura-bench-models";
    out.backgrounds = LearnOrLoadBackgroundModels(scene, models, AppearanceStoreOptions{});
    out.object_models = LearnOrLoadObjectModels(scene, models, AppearanceStoreOptions{});
    out.frames = std::make_unique<FrameSource>(scene, scene.frames, "frames", FrameSource::Kind::kColor);
    for (size_t c = 0; c < scene.cameras.size(); ++c) {
      out.objects.emplace_back();
      for (const auto& object : out.object_models) out.objects.back().push_back(&object.at(c));
      out.images.push_back(out.frames->Read(static_cast<int>(c), out.frame));
      out.eps.emplace_back(out.images.back().size(), CV_32FC1, cv::Scalar(0.4));
    }
    out.ok = true;
    return out;
  }();
  return r;
}
double ProcessCpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
bool SkipWithoutReal(benchmark::State& state) {
  if (Real().ok) return false;
  state.SkipWithError("set OBSCURA_BENCH_SCENE=<scene.yaml> (and OBSCURA_BENCH_MODELS, OBSCURA_BENCH_FRAME)");
  for (auto _ : state) {
  }
  return true;
}
void BM_RealFrameRead(benchmark::State& state) {
  if (SkipWithoutReal(state)) return;
  const RealFrame& r = Real();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
    for (size_t c = 0; c < r.images.size(); ++c) benchmark::DoNotOptimize(r.frames->Read(static_cast<int>(c), r.frame));
  state.counters["cpu_s_per_frame"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RealFrameRead)->Unit(benchmark::kMillisecond);
void BM_RealFrameEvidence(benchmark::State& state) {
  if (SkipWithoutReal(state)) return;
  const RealFrame& r = Real();
  ForegroundEvidenceOptions options;
  options.sensor.fusion = ViewFusion::kRobust;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
    for (size_t c = 0; c < r.images.size(); ++c)
      benchmark::DoNotOptimize(
          ComputeForegroundEvidence(r.images[c], r.backgrounds[c], options, r.objects[c], r.eps[c]).evidence);
  state.counters["cpu_s_per_frame"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RealFrameEvidence)->Unit(benchmark::kMillisecond);

}  // namespace

// OBSCURA_BENCH_THREADS=n sets OpenCV's thread count (1 = per-core cost).
int main(int argc, char** argv) {
  if (const char* t = std::getenv("OBSCURA_BENCH_THREADS")) cv::setNumThreads(std::atoi(t));
  // Keep freed maps in the heap: otherwise glibc returns each call's ~1.4 MB maps to the kernel and
  // the next call pays page faults on first touch, which the pipeline's steady state (many threads,
  // long-lived maps) mostly does not; the benchmarks measure the arithmetic.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  F();  // build the fixture (GMM training) outside the timed loops
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
