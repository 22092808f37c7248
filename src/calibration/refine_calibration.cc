// SPDX-License-Identifier: Apache-2.0
/// @file refine_calibration.cc
/// @brief The alternation of rim-point search (eq. C5) and Ceres solve (eq. C6).
#include "obscura/calibration/refine_calibration.h"

#include <ceres/ceres.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "obscura/core/error.h"

namespace obscura::calibration {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// Rim points of every stride-th sample (the others are left not found).
std::vector<RaySearchResult> SearchAll(const std::vector<Camera>& cameras, const std::vector<FrameSilhouettes>& frames,
                                       const std::vector<ContourSample>& samples, const VolumeSpec& volume,
                                       const RaySearchOptions& options, int stride) {
  std::vector<RaySearchResult> found(samples.size());
  tbb::parallel_for(size_t(0), samples.size(), [&](size_t s) {
    if (s % stride == 0) found[s] = SearchRimPoint(cameras, frames[samples[s].frame_slot], samples[s], volume, options);
  });
  return found;
}

std::vector<Camera> CurrentCameras(const std::vector<Camera>& base, const std::vector<PoseBlock>& pose,
                                   const std::vector<IntrinsicBlock>& intrinsics) {
  std::vector<Camera> out;
  for (size_t c = 0; c < base.size(); ++c) out.push_back(ApplyParameters(base[c], pose[c], intrinsics[c]));
  return out;
}

/// Eq. C7: r = (mean_c |C_c - F| - m_0) / sigma over the free cameras c, F the fixed camera's centre.
struct ScaleCost {
  std::vector<Eigen::Vector3d> centers0;  // input centres of the free cameras
  Eigen::Vector3d fixed_center;
  double mean0 = 0.0, inv_sigma = 1.0;

  template <typename T>
  bool operator()(T const* const* pose, T* residual) const {
    T sum(0.0);
    for (size_t c = 0; c < centers0.size(); ++c) {
      const T dx = T(centers0[c].x() - fixed_center.x()) + pose[c][3];
      const T dy = T(centers0[c].y() - fixed_center.y()) + pose[c][4];
      const T dz = T(centers0[c].z() - fixed_center.z()) + pose[c][5];
      sum += ceres::sqrt(dx * dx + dy * dy + dz * dz);
    }
    residual[0] = (sum / T(double(centers0.size())) - T(mean0)) * T(inv_sigma);
    return true;
  }
};

}  // namespace

RefineMode ParseRefineMode(const std::string& text) {
  if (text == "pose") return RefineMode::kPose;
  if (text == "pose+focal") return RefineMode::kPoseFocal;
  if (text == "pose+focal+distortion") return RefineMode::kPoseFocalDistortion;
  throw UsageError("--refine: expected pose, pose+focal or pose+focal+distortion, got '" + text + "'");
}

const char* ToString(RefineMode mode) {
  switch (mode) {
    case RefineMode::kPose: return "pose";
    case RefineMode::kPoseFocal: return "pose+focal";
    case RefineMode::kPoseFocalDistortion: return "pose+focal+distortion";
  }
  return "?";
}

bool RefineOptions::Check(std::string* error) const {
  if (rounds < 1) return *error = "rounds must be >= 1", false;
  if (max_iterations < 1) return *error = "max_iterations must be >= 1", false;
  if (!(sigma_px > 0) || !(scale_sigma_m > 0)) return *error = "sigma_px and scale_sigma_m must be > 0", false;
  if (!(min_gate_px > 0)) return *error = "min_gate_px must be > 0", false;
  if (!(cauchy_scale > 0) || !(initial_cauchy_scale >= cauchy_scale))
    return *error = "need 0 < cauchy_scale <= initial_cauchy_scale", false;
  if (!(gate_px > 0)) return *error = "gate_px must be > 0", false;
  if (measure_stride < 1) return *error = "measure_stride must be >= 1", false;
  if (threads < 1) return *error = "threads must be >= 1", false;
  if (fixed_cameras.empty()) return *error = "at least one camera must be fixed (the gauge)", false;
  return samples.Check(error) && search.Check(error) && frontier.Check(error);
}

std::vector<ViewConsistency> MeasureConsistency(const std::vector<Camera>& cameras,
                                                const std::vector<FrameSilhouettes>& frames,
                                                const std::vector<ContourSample>& samples,
                                                const VolumeSpec& volume, const RefineOptions& options,
                                                std::vector<double>* gaps) {
  const std::vector<RaySearchResult> found =
      SearchAll(cameras, frames, samples, volume, options.search, options.measure_stride);
  if (gaps) {
    gaps->assign(samples.size(), -1.0);
    for (size_t s = 0; s < samples.size(); ++s)
      if (found[s].found) (*gaps)[s] = found[s].gap_px;
  }
  std::vector<ViewConsistency> views(cameras.size());
  std::vector<int> gated(cameras.size(), 0);
  for (size_t s = 0; s < samples.size(); ++s) {
    if (!found[s].found) continue;
    ViewConsistency& v = views[samples[s].view];
    const double g = found[s].gap_px;
    ++v.samples;
    v.mean_gap_px += std::min(g, options.gate_px);
    v.inconsistent += g > 1.0 ? 1.0 : 0.0;
    if (g <= options.gate_px) {
      v.rms_gap_px += g * g;
      ++gated[samples[s].view];
    }
  }
  std::vector<std::vector<double>> frontier_abs(cameras.size());
  for (const FrontierTerm& t : FindFrontierTerms(cameras, frames, samples, volume, options.search, options.frontier))
    for (int c : {samples[t.sample].view, t.other_view}) frontier_abs[c].push_back(std::abs(t.value_px));
  for (size_t c = 0; c < views.size(); ++c) {
    ViewConsistency& v = views[c];
    if (v.samples > 0) {
      v.mean_gap_px /= v.samples;
      v.inconsistent /= v.samples;
    }
    v.rms_gap_px = gated[c] > 0 ? std::sqrt(v.rms_gap_px / gated[c]) : 0.0;
    std::vector<double>& f = frontier_abs[c];
    v.frontier_terms = static_cast<int>(f.size());
    if (!f.empty()) {
      std::nth_element(f.begin(), f.begin() + f.size() / 2, f.end());
      v.frontier_median_abs_px = f[f.size() / 2];
    }
  }
  return views;
}

RefineResult RefineCalibration(const std::vector<Camera>& cameras, const std::vector<FrameSilhouettes>& frames,
                               const std::vector<ContourSample>& samples, const VolumeSpec& volume,
                               const RefineOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw UsageError("calibrate: " + error);
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(cameras.size());
  std::vector<bool> fixed(n, false);
  for (int c : options.fixed_cameras) {
    if (c < 0 || c >= n) throw UsageError("calibrate: fixed camera index " + std::to_string(c) + " out of range");
    fixed[c] = true;
  }
  RefineResult result;
  result.pose.assign(n, PoseBlock{});
  result.intrinsics.assign(n, IntrinsicBlock{});
  result.samples = static_cast<int>(samples.size());
  result.before = MeasureConsistency(cameras, frames, samples, volume, options, &result.gaps_before);

  for (int round = 0; round < options.rounds; ++round) {
    RoundSummary summary;
    auto t = std::chrono::steady_clock::now();
    const std::vector<Camera> current = CurrentCameras(cameras, result.pose, result.intrinsics);
    const std::vector<FrontierTerm> terms =
        FindFrontierTerms(current, frames, samples, volume, options.search, options.frontier);
    summary.search_s = Seconds(t);

    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    // Robust scale from the residuals themselves (eq. C8): 1.4826 MAD about zero, in
    // [cauchy_scale, initial_cauchy_scale] sigmas; terms beyond 3 scales (and 3 px) are left out.
    std::vector<double> abs_values;
    for (const FrontierTerm& term : terms) abs_values.push_back(std::abs(term.value_px) / options.sigma_px);
    double mad = 0.0;
    if (!abs_values.empty()) {
      std::nth_element(abs_values.begin(), abs_values.begin() + abs_values.size() / 2, abs_values.end());
      mad = abs_values[abs_values.size() / 2];
    }
    const double scale = std::clamp(1.4826 * mad, options.cauchy_scale, options.initial_cauchy_scale);
    const double gate = std::max(options.min_gate_px, 3.0 * scale * options.sigma_px);
    ceres::CauchyLoss cauchy(scale);
    for (const FrontierTerm& term : terms) {
      const ContourSample& sample = samples[term.sample];
      const int i = sample.view, j = term.other_view;
      if (fixed[i] && fixed[j]) continue;
      if (std::abs(term.value_px) > gate) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<FrontierCost, 1, kPoseSize, kIntrinsicSize, kPoseSize, kIntrinsicSize>(
              new FrontierCost{&cameras[i], &cameras[j], &frames[sample.frame_slot].fields[j], term.pixel,
                               term.depth, 1.0 / options.sigma_px}),
          &cauchy, result.pose[i].data(), result.intrinsics[i].data(), result.pose[j].data(),
          result.intrinsics[j].data());
      ++summary.residual_blocks;
    }
    summary.samples_used = summary.residual_blocks;
    if (summary.residual_blocks == 0) {
      spdlog::warn("calibrate: round {}: no frontier term between a free and another camera; stopping", round + 1);
      break;
    }
    // Gauge (eq. C7) and the refined parameters of each camera.
    std::vector<int> free_cameras;
    for (int c = 0; c < n; ++c) {
      if (!problem.HasParameterBlock(result.pose[c].data())) continue;
      if (fixed[c]) {
        problem.SetParameterBlockConstant(result.pose[c].data());
        problem.SetParameterBlockConstant(result.intrinsics[c].data());
        continue;
      }
      free_cameras.push_back(c);
      if (options.mode == RefineMode::kPose) problem.SetParameterBlockConstant(result.intrinsics[c].data());
      else if (options.mode == RefineMode::kPoseFocal)
        problem.SetManifold(result.intrinsics[c].data(), new ceres::SubsetManifold(kIntrinsicSize, {1, 2}));
    }
    if (options.fixed_cameras.size() == 1 && !free_cameras.empty()) {
      auto* scale_cost = new ScaleCost;
      scale_cost->fixed_center = cameras[options.fixed_cameras[0]].CenterInWorld();
      for (int c : free_cameras) scale_cost->centers0.push_back(cameras[c].CenterInWorld());
      for (const auto& c0 : scale_cost->centers0) scale_cost->mean0 += (c0 - scale_cost->fixed_center).norm();
      scale_cost->mean0 /= scale_cost->centers0.size();
      // The scale of the input is kept: r_scale is measured from the input centres (eq. C7).
      scale_cost->inv_sigma = 1.0 / options.scale_sigma_m;
      auto* cost = new ceres::DynamicAutoDiffCostFunction<ScaleCost, 4>(scale_cost);
      std::vector<double*> blocks;
      for (int c : free_cameras) {
        cost->AddParameterBlock(kPoseSize);
        blocks.push_back(result.pose[c].data());
      }
      cost->SetNumResiduals(1);
      problem.AddResidualBlock(cost, nullptr, blocks);
    }

    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.num_threads = options.threads;
    solver.function_tolerance = 1e-8;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary ceres_summary;
    t = std::chrono::steady_clock::now();
    ceres::Solve(solver, &problem, &ceres_summary);
    summary.solve_s = Seconds(t);
    summary.initial_cost = ceres_summary.initial_cost;
    summary.final_cost = ceres_summary.final_cost;
    summary.iterations = static_cast<int>(ceres_summary.iterations.size());
    summary.termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
    result.ceres_report = ceres_summary.BriefReport();
    spdlog::info("calibrate: round {}/{}: {} of {} frontier terms (gate {:.2f} px), Cauchy scale {:.2f} px, cost {:.4g} "
                 "-> {:.4g} in {} iterations ({:.2f} s search, {:.2f} s solve)",
                 round + 1, options.rounds, summary.residual_blocks, terms.size(), gate, scale * options.sigma_px,
                 summary.initial_cost,
                 summary.final_cost, summary.iterations, summary.search_s, summary.solve_s);
    result.rounds.push_back(summary);
  }
  result.cameras = CurrentCameras(cameras, result.pose, result.intrinsics);
  result.after = MeasureConsistency(result.cameras, frames, samples, volume, options, &result.gaps_after);
  result.total_s = Seconds(start);
  return result;
}

}  // namespace obscura::calibration
