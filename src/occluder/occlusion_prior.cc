// SPDX-License-Identifier: Apache-2.0
/// @file occlusion_prior.cc
/// @brief Sect. 3.1.6: reliable-occluder depth buffers and the occluder-aware view terms.
#include "obscura/occluder/occlusion_prior.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {

bool OcclusionPriorOptions::Check(std::string* error) const {
  std::ostringstream msg;
  if (!(reliability_min >= 0 && reliability_min <= 1)) msg << "reliability_min must be in [0, 1]; ";
  if (!(p_occluder_min >= 0 && p_occluder_min < 1)) msg << "p_occluder_min must be in [0, 1); ";
  if (!(p_dynamic_given_occluder > 0 && p_dynamic_given_occluder < 1))
    msg << "p_dynamic_given_occluder must be in (0, 1); ";
  if (error) *error = msg.str();
  return msg.str().empty();
}

namespace {

/// The reliable occluder voxels of `map` (R > reliability_min, p(O) >= p_occluder_min) as cells
/// to splat, each with its p(O). Shared by FrontOccluderBuffer and BuildViewOcclusion.
ProbabilityCells ReliableOccluderCells(const OccluderMap& map, const OcclusionPriorOptions& options) {
  CheckOptions(options, "occlusion prior options");
  ProbabilityCells cells;
  cells.cell_size_m = map.resolution_m();
  // Only occupied voxels can be reliable occluders: R (a pass over the views) only for them.
  map.ForEachVoxelAbove(options.p_occluder_min * (1 - 1e-9), [&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (s.reliability > options.reliability_min && s.p_occluder >= options.p_occluder_min) {
      cells.centers_in_world.push_back((ijk.cast<double>() * map.resolution_m()).cast<float>());
      // p(Ô) of Sect. 3.1.6; with soft_reliability weighted by how far R is past the cut (eq. 12).
      const double w = options.soft_reliability && options.reliability_min < 1
                           ? std::min(1.0, (s.reliability - options.reliability_min) / (1.0 - options.reliability_min))
                           : 1.0;
      cells.p.push_back(static_cast<float>(s.p_occluder * w));
    }
  });
  return cells;
}

}  // namespace

std::vector<FrontOccluderBuffer> FrontOccluderBuffer::Build(const OccluderMap& map,
                                                            const std::vector<Camera>& cameras,
                                                            const OcclusionPriorOptions& options) {
  const ProbabilityCells cells = ReliableOccluderCells(map, options);
  std::vector<FrontOccluderBuffer> buffers(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    buffers[i].buffer_.Build(cameras[i], cells);
    buffers[i].exclusion_m_ = static_cast<float>(0.5 * map.resolution_m());
    buffers[i].num_cells_ = static_cast<long>(cells.size());
  }
  return buffers;
}

float FrontOccluderBuffer::PFrontOfPoint(const Camera& camera,
                                         const Eigen::Vector3d& point_in_world) const {
  int pix;
  float depth;
  if (!PixelOfPoint(camera, point_in_world, &pix, &depth)) return 0.0f;
  return PFront(pix, depth);
}

float OcclusionAwareEvidence(float evidence, float p) {
  if (p <= 0.0f) return evidence;
  // log(p + (1 - p) e^x), computed stably for large |x|.
  const double x = evidence, pp = p;
  if (x > 0) return static_cast<float>(x + std::log(pp * std::exp(-x) + (1.0 - pp)));
  return static_cast<float>(std::log(pp + (1.0 - pp) * std::exp(x)));
}

double OcclusionAwareLogOdds(const OccluderModelOptions& model, const OcclusionPriorOptions& options,
                             double p_occluder_here, const std::vector<OcclusionAwareView>& views) {
  // p(G = g) ∝ Σ_O p(O) p(G = g | O) Π_i [p(Ô) E(1, 0) + (1 - p(Ô)) E(O, g)]   (Sect. 3.1.6)
  double log_joint[2][2];  // [O][G]
  const double p_g1[2] = {0.5, options.p_dynamic_given_occluder};
  for (int o = 0; o < 2; ++o)
    for (int g = 0; g < 2; ++g) {
      const double p_o = o ? p_occluder_here : 1.0 - p_occluder_here;
      const double prior = p_o * (g ? p_g1[o] : 1.0 - p_g1[o]);
      double l = prior > 0 ? std::log(prior) : -std::numeric_limits<double>::infinity();
      for (const auto& v : views) {
        const double m = v.foreground_share, q = v.p_front_occluder;
        l += std::log(q * SensorTerm(model, 1, 0, m) + (1.0 - q) * SensorTerm(model, o, g, m));
      }
      log_joint[o][g] = l;
    }
  auto lse = [](double a, double b) {
    if (a == -std::numeric_limits<double>::infinity()) return b;
    if (b == -std::numeric_limits<double>::infinity()) return a;
    const double mx = std::max(a, b);
    return mx + std::log(std::exp(a - mx) + std::exp(b - mx));
  };
  return lse(log_joint[0][1], log_joint[1][1]) - lse(log_joint[0][0], log_joint[1][0]);
}

std::vector<ViewOcclusion> BuildViewOcclusion(const OccluderMap& map, const std::vector<Camera>& cameras,
                                              const OcclusionPriorOptions& options) {
  const ProbabilityCells cells = ReliableOccluderCells(map, options);
  std::vector<ViewOcclusion> out(cameras.size());
  if (cells.size() == 0) return out;  // nothing reliable yet: every entry Empty()
  const float band_m = static_cast<float>(map.resolution_m());
  tbb::parallel_for(size_t{0}, cameras.size(), [&](size_t i) {
    // The same splatting as the viewing-line modes (view_depth_buffer.h), once per view.
    ViewDepthBuffer buffer;
    buffer.Build(cameras[i], cells);
    cv::Mat depth(buffer.height(), buffer.width(), CV_32FC1,
                  cv::Scalar(std::numeric_limits<float>::infinity()));
    cv::Mat p_front(buffer.height(), buffer.width(), CV_32FC1, cv::Scalar(0.0f));
    bool any = false;
    float* d = depth.ptr<float>();
    float* p = p_front.ptr<float>();
    const int num_pixels = buffer.width() * buffer.height();
    for (int pix = 0; pix < num_pixels; ++pix) {
      float nearest;
      if (!buffer.NearestDepth(pix, &nearest)) continue;
      d[pix] = nearest;
      // p(Ô): the most probable reliable voxel in the first occluder layer [z0, z0 + resolution)
      // (a fringe voxel of lower p(O) in front of the solid core does not hide the core's p).
      p[pix] = buffer.MaxInFront(pix, nearest + band_m);
      any = true;
    }
    if (any) {
      out[i].front_depth_m = depth;
      out[i].p_front = p_front;
    }
  });
  return out;
}

}  // namespace obscura
