// SPDX-License-Identifier: Apache-2.0
/// @file likelihood_kernels.cc
/// @brief Vectorizable row kernels of the likelihood maps (likelihood_kernels.h).
#include "appearance/likelihood_kernels.h"

#include "obscura/core/vector_clones.h"

namespace obscura::appearance_internal {

OBSCURA_VECTOR_CLONES
void BackgroundCentreRow(const uint8_t* bgr, const float* mu, const float* inv_var, const float* log_norm,
                         float g0, float g1, float g2, float* dst, int n) {
  for (int x = 0; x < n; ++x) {
    const float d0 = static_cast<float>(bgr[3 * x]) - g0 * mu[3 * x];
    const float d1 = static_cast<float>(bgr[3 * x + 1]) - g1 * mu[3 * x + 1];
    const float d2 = static_cast<float>(bgr[3 * x + 2]) - g2 * mu[3 * x + 2];
    dst[x] = log_norm[x] - 0.5f * (d0 * d0 * inv_var[3 * x] + d1 * d1 * inv_var[3 * x + 1] +
                                   d2 * d2 * inv_var[3 * x + 2]);
  }
}

}  // namespace obscura::appearance_internal
