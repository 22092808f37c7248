// SPDX-License-Identifier: Apache-2.0
/// @file evidence_kernels.cc
/// @brief Branch-free, vectorizable row kernels of the evidence arithmetic (evidence_kernels.h).
///
/// Built with -fno-trapping-math (src/appearance/CMakeLists.txt): the selects below compare
/// floats that may be -inf or NaN, and only without trapping semantics may the compiler evaluate
/// both sides and blend (which it must, to vectorize). Results do not depend on it.
#include "appearance/evidence_kernels.h"

#include <limits>

#include "obscura/appearance/fast_math.h"
#include "obscura/core/vector_clones.h"

namespace obscura::appearance_internal {

namespace {
constexpr float kNegMax = -std::numeric_limits<float>::max();
}  // namespace

OBSCURA_VECTOR_CLONES
void MixtureLogForegroundRow(const float* const* log_objects, int m, const float* lb, float log_wu,
                             float log_wk, float skip_margin, float* scratch, float* dst, int n) {
  float* best = scratch;
  float* sum = scratch + n;
  for (int x = 0; x < n; ++x) best[x] = log_wu;  // the U term is finite, so best is too
  for (int k = 0; k < m; ++k) {
    const float* src = log_objects[k];
    for (int x = 0; x < n; ++x) {
      const float term = log_wk + src[x];
      best[x] = best[x] < term ? term : best[x];
    }
  }
  for (int x = 0; x < n; ++x) sum[x] = FastExp(log_wu - best[x]);
  for (int k = 0; k < m; ++k) {
    const float* src = log_objects[k];
    for (int x = 0; x < n; ++x) sum[x] += FastExp(log_wk + src[x] - best[x]);  // FastExp(-inf) = 0
  }
  for (int x = 0; x < n; ++x) {
    const float full = best[x] + FastLog(sum[x]);  // sum >= 1: the largest term contributes e^0 = 1
    dst[x] = lb[x] - best[x] > skip_margin ? best[x] : full;
  }
}

OBSCURA_VECTOR_CLONES
void EvidenceRow(const float* lb, const float* lo, float pd, float t_max, float offset, float* dst, int n) {
  const float pm = 1.0f - pd;
  const float saturation = FastLog(pd / pm);
  for (int x = 0; x < n; ++x) {
    const bool b_finite = lb[x] > kNegMax;  // false for -inf, NaN
    const bool o_finite = lo[x] > kNegMax;
    const float t = lb[x] - lo[x];
    float tc = t > t_max ? t_max : t;
    tc = tc < -t_max ? -t_max : tc;
    const float et = FastExp(tc);
    // log 𝒫_1 - log 𝒫_∅ = log(P_d + (1-P_d) e^t) - log((1-P_d) + P_d e^t) (method part A).
    float e = FastLog((pd + pm * et) / (pm + pd * et));
    e = t > t_max ? -saturation : e;
    e = t < -t_max ? saturation : e;
    // Both impossible: no evidence; one impossible: saturated.
    const float e_inf = b_finite == o_finite ? 0.0f : (o_finite ? saturation : -saturation);
    e = (b_finite & o_finite) ? e : e_inf;
    dst[x] = e - offset;
  }
}

OBSCURA_VECTOR_CLONES
void RobustEvidenceRow(const float* lb, const float* lo, const float* eps, float pd, float t_max, float* dst,
                       int n) {
  const float pm = 1.0f - pd;
  const float ratio = pm / pd;           // e^{-c}
  const float ratio2 = ratio * ratio;    // e^{-2c}: saturated background
  for (int x = 0; x < n; ++x) {
    const bool b_finite = lb[x] > kNegMax;
    const bool o_finite = lo[x] > kNegMax;
    const float t = lb[x] - lo[x];
    float tc = t > t_max ? t_max : t;
    tc = tc < -t_max ? -t_max : tc;
    const float et = FastExp(tc);
    // q = e^{E - c} = (𝒫_1 / 𝒫_∅) (1 - P_d) / P_d, in [e^{-2c}, 1].
    float q = ratio * (pd + pm * et) / (pm + pd * et);
    q = t > t_max ? ratio2 : q;
    const bool fg_saturated = ((t < -t_max) & b_finite & o_finite) | (!b_finite & o_finite);  // no short circuit: vectorizes
    const float q_inf = b_finite == o_finite ? ratio : ratio2;  // (both -inf: E = 0; lo = -inf: -c)
    q = (b_finite & o_finite) ? q : q_inf;
    const float e_robust = FastLog(eps[x] + (1.0f - eps[x]) * q);  // Sect. 3.1.6 outlier mixture
    dst[x] = fg_saturated ? 0.0f : e_robust;  // log(ε + (1-ε) · 1) = 0 exactly
  }
}

OBSCURA_VECTOR_CLONES
void AddShadowRow(const float* sh, float log_keep, float log_ps, float* g, int n) {
  for (int x = 0; x < n; ++x) {
    const float a = log_keep + g[x];
    const float b = log_ps + sh[x];
    const float hi = a < b ? b : a;
    const float d = a < b ? a - b : b - a;  // -|a - b|
    const float mixed = hi + FastLog(1.0f + FastExp(d));
    g[x] = sh[x] == -std::numeric_limits<float>::infinity() ? a : mixed;  // skipped: log1p(0) = 0
  }
}

}  // namespace obscura::appearance_internal
