// SPDX-License-Identifier: Apache-2.0
/// @file evidence_kernels.h
/// @brief Row kernels of the per-pixel evidence arithmetic (exp / log heavy), branch-free so that
///        the compiler vectorizes them; compiled for AVX2 and for the baseline ISA, picked at run
///        time (GCC/Clang target_clones). Internal to the appearance module.
///
/// Every kernel uses FastExp / FastLog (obscura/appearance/fast_math.h) and only IEEE single
/// operations without contraction, so both clones give bit-identical results. Against the scalar std::exp / std::log formulas they replace, outputs differ by < 2e-6 nats
/// (tested in tests/appearance/evidence_kernels_test.cc against double-precision references).
#pragma once

namespace obscura::appearance_internal {

/// log L_1 = log(w_U L_U + (1 - w_U)/m Σ_k L_k) per pixel (log_wu = log w_U + log L_U, log_wk =
/// log((1 - w_U)/m)); where log L_∅ (lb) exceeds the largest term by skip_margin the largest term
/// stands in for the sum (the evidence is saturated there; see foreground_evidence.cc).
/// `log_objects[k]` are m rows of log L_k; `scratch` holds 2 * n floats.
void MixtureLogForegroundRow(const float* const* log_objects, int m, const float* lb, float log_wu,
                             float log_wk, float skip_margin, float* scratch, float* dst, int n);

/// Sensor evidence log(P_d + (1-P_d) e^t) - log((1-P_d) + P_d e^t) - offset, t = lb - lo, saturated
/// beyond |t| = t_max, with the -inf rules of EvidenceFromLogLikelihoods.
void EvidenceRow(const float* lb, const float* lo, float pd, float t_max, float offset, float* dst, int n);

/// Robust form log(ε + (1-ε) e^{E-c}) of the same evidence, ε per pixel (eps, may be the same
/// value repeated), one exp and one log per pixel.
void RobustEvidenceRow(const float* lb, const float* lo, const float* eps, float pd, float t_max, float* dst,
                       int n);

/// g = log((1 - p_s) e^g + p_s e^sh) in place, given log_keep = log(1 - p_s), log_ps = log p_s;
/// sh = -inf (skipped pixel) gives log_keep + g exactly.
void AddShadowRow(const float* sh, float log_keep, float log_ps, float* g, int n);

}  // namespace obscura::appearance_internal
