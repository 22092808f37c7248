// SPDX-License-Identifier: Apache-2.0
/// @file likelihood_kernels.h
/// @brief Row kernels of the per-pixel likelihood maps (the background Gaussian at the pixel
///        itself), compiled for AVX2 and for the baseline ISA and picked at run time
///        (GCC/Clang target_clones), like evidence_kernels.h. Internal to the appearance module.
///
/// Each kernel performs, per pixel, the same IEEE single operations in the same order as the
/// scalar loop it replaces (no FMA: neither clone enables it, and -O3 without -march does not
/// contract), so both clones return bit-identical values to that loop
/// (tests/appearance/likelihood_kernels_test.cc checks them against it on random images).
#pragma once

#include <cstdint>

namespace obscura::appearance_internal {

/// log N(I; g ⊙ μ, diag σ²) of every pixel of a row against the model pixel of the same column:
/// dst[x] = ln[x] - ½ Σ_c (I_c - g_c μ_c)² / σ_c² (method "Inputs"; BackgroundModel::LogLikelihood).
/// `bgr` is n interleaved 8-bit BGR pixels, `mu` and `inv_var` n interleaved float BGR triples,
/// `log_norm` n floats -½ Σ_c log(2π σ_c²).
void BackgroundCentreRow(const uint8_t* bgr, const float* mu, const float* inv_var, const float* log_norm,
                         float g0, float g1, float g2, float* dst, int n);

}  // namespace obscura::appearance_internal
