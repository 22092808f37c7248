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

#include "obscura/appearance/foreground_evidence.h"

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

}  // namespace

// OBSCURA_BENCH_THREADS=n sets OpenCV's thread count (1 = per-core cost).
int main(int argc, char** argv) {
  if (const char* t = std::getenv("OBSCURA_BENCH_THREADS")) cv::setNumThreads(std::atoi(t));
  F();  // build the fixture (GMM training) outside the timed loops
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
