// SPDX-License-Identifier: Apache-2.0
/// @file coarse_inference.cc
/// @brief Eq. (24) for |L| labels at the active voxels, in log space.
#include "obscura/multiobject/coarse_inference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace obscura::multiobject {

namespace {
/// Normalizes exp(log_p) into out (log-sum-exp).
void NormalizeLog(const double* log_p, int L, float* out) {
  double mx = log_p[0];
  for (int l = 1; l < L; ++l) mx = std::max(mx, log_p[l]);
  double sum = 0;
  for (int l = 0; l < L; ++l) sum += std::exp(log_p[l] - mx);
  for (int l = 0; l < L; ++l) out[l] = static_cast<float>(std::exp(log_p[l] - mx) / sum);
}
}  // namespace

LabelDistributions ComputeCoarsePosteriors(const VoxelProjections& projections,
                                           const std::vector<MixedPixelTerms>& terms,
                                           const LabelDistributions& priors) {
  const int L = priors.num_labels;
  const size_t V = priors.voxels();
  const int n = projections.num_views;
  LabelDistributions post;
  post.Resize(V, L);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V, 2048), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<double> log_p(L);
    std::vector<float> sum(L);
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const float* prior = priors.Row(v);
      std::fill(sum.begin(), sum.end(), 0.f);
      for (int i = 0; i < n; ++i) {
        const int px = projections.pixel[v * n + i];
        if (px < 0) continue;
        const float* t = terms[i].LogAtPixel(px);
        for (int l = 0; l < L; ++l) sum[l] += t[l];  // eq. (24): Π_i 𝒫_l(I_i), as a sum of logs
      }
      for (int l = 0; l < L; ++l) log_p[l] = std::log(std::max(prior[l], 1e-30f)) + sum[l];
      NormalizeLog(log_p.data(), L, post.Row(v));
    }
  });
  return post;
}

}  // namespace obscura::multiobject
