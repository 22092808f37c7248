// SPDX-License-Identifier: Apache-2.0
/// @file fast_math.h
/// @brief Branch-free float exp and log for the per-pixel loops (the compiler vectorizes them).
///
/// std::exp / std::log are library calls, which keep a pixel loop scalar; these are inline,
/// branch-free polynomials (Cephes expf / logf: range reduction + minimax polynomial) that GCC
/// and Clang vectorize at -O3 with SSE2 alone. Accuracy over their domain (checked by
/// tests/appearance/evidence_kernels_test.cc against double-precision std::exp / std::log):
///   FastExp: relative error <= 4e-7 for x in [-87, 88]; 0 for x < -87.33 (and for -inf); the
///            input is clamped at 88.37 (no +inf).
///   FastLog: absolute error <= 2e-7 + 2e-7 |log x| for finite normal x > 0; -inf for x <= 0.
/// Nats of evidence are compared in absolute terms, so these errors (< 1e-6 nats) are far below
/// anything the sensor model resolves; float std::exp / std::log are themselves within ~1 ulp.
/// Why not a library: Eigen's packet exp / log at the baseline x86-64 ISA (SSE2) measured slower
/// than scalar glibc here (2.34 vs 2.10 ms for a plaza view's evidence; these: 1.09 ms), and
/// Eigen picks its packets at compile time, so it cannot follow the run-time AVX2 dispatch of
/// evidence_kernels.cc.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace obscura {

namespace fast_math_internal {
inline float AsFloat(int32_t i) {
  float f;
  std::memcpy(&f, &i, sizeof f);
  return f;
}
inline int32_t AsInt(float f) {
  int32_t i;
  std::memcpy(&i, &f, sizeof i);
  return i;
}
}  // namespace fast_math_internal

/// e^x (see the file comment for the error bound).
inline float FastExp(float x) {
  using fast_math_internal::AsFloat;
  const bool underflow = !(x >= -87.33654f);  // also -inf; NaN reads as underflow
  // Clamped so that n = round(x / ln 2) stays in [-126, 127] (a normal power of two).
  float v = x > 88.3762626647949f ? 88.3762626647949f : x;
  v = v < -87.33654f ? -87.33654f : v;
  // n = round(v / ln 2) by the 1.5 * 2^23 rounding trick (exact for |n| < 2^22).
  constexpr float kRound = 12582912.0f;
  const float n = (v * 1.44269504088896341f + kRound) - kRound;
  // r = v - n ln 2, with ln 2 split in two for an exact product n * ln2_hi.
  const float r = (v - n * 0.693359375f) + n * 2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float y = p * r * r + r + 1.0f;
  // 2^n from the exponent bits.
  const float scale = AsFloat((static_cast<int32_t>(n) + 127) << 23);
  const float result = y * scale;
  return underflow ? 0.0f : result;
}

/// log x (see the file comment for the error bound); -inf for x <= 0 (and NaN), +inf for +inf.
inline float FastLog(float x) {
  using fast_math_internal::AsFloat;
  using fast_math_internal::AsInt;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const bool invalid = !(x > 0.0f);
  const bool infinite = x > std::numeric_limits<float>::max();
  // x = m 2^e with m in [0.5, 1) (frexp from the bits; subnormal x are outside the stated domain).
  const int32_t bits = AsInt(x);
  const int32_t e = ((bits >> 23) & 0xff) - 126;
  const float m = AsFloat((bits & 0x807fffff) | 0x3f000000);
  // Cephes: for m < sqrt(1/2) use 2m - 1 and e - 1, so the polynomial argument is in [-0.29, 0.41].
  const bool low = m < 0.707106781186547524f;
  const float ef = static_cast<float>(low ? e - 1 : e);
  const float t = (low ? m + m : m) - 1.0f;
  const float z = t * t;
  float y = 7.0376836292e-2f;
  y = y * t - 1.1514610310e-1f;
  y = y * t + 1.1676998740e-1f;
  y = y * t - 1.2420140846e-1f;
  y = y * t + 1.4249322787e-1f;
  y = y * t - 1.6668057665e-1f;
  y = y * t + 2.0000714765e-1f;
  y = y * t - 2.4999993993e-1f;
  y = y * t + 3.3333331174e-1f;
  y = y * t * z;
  y += ef * -2.12194440e-4f;  // ln 2 split in two, as in FastExp
  y -= 0.5f * z;
  float result = t + y;
  result += ef * 0.693359375f;
  result = infinite ? kInf : result;
  return invalid ? -kInf : result;
}

}  // namespace obscura
