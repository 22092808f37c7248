// SPDX-License-Identifier: Apache-2.0
/// @file upper_median.cc
/// @brief Exact upper median by radix selection on the float bits (upper_median.h).
#include "appearance/upper_median.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace obscura::appearance_internal {

// Positive finite floats order as their bit patterns (uint32), so a radix selection on the bits
// finds the same element exactly. The keys are taken relative to the smallest one and split 12 bits
// at a time from the top of their range: the gain ratios cluster (σ of a few %), so after one
// histogram pass over the values the bucket of the rank holds a few % of them, and the next passes
// are over that bucket only. About four light passes (copy, min/max, histogram, gathering the bucket),
// a few times cheaper than nth_element on the ~20 k samples of a frame (which was a fifth of the
// likelihood stage's CPU on plaza). Any other value (ratios are > 0, it does not happen here):
// nth_element.
float UpperMedian(std::vector<float>* values) {
  const size_t n = values->size();
  auto mid = values->begin() + n / 2;
  static_assert(sizeof(float) == sizeof(uint32_t));
  std::vector<uint32_t> bits(n);  // the values' bit patterns (memcpy: no aliasing of float as int)
  std::memcpy(bits.data(), values->data(), n * sizeof(float));
  bool positive = true;
  uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
  for (size_t i = 0; i < n; ++i) {
    const float v = (*values)[i];
    positive &= v > 0.0f && v <= std::numeric_limits<float>::max();  // false for NaN
    lo = std::min(lo, bits[i]);
    hi = std::max(hi, bits[i]);
  }
  if (!positive || n < 64) {
    std::nth_element(values->begin(), mid, values->end());
    return *mid;
  }
  constexpr int kBits = 12;
  auto width = [](uint32_t range) {  // bits needed for 0..range
    int w = 0;
    while (w < 32 && (range >> w) != 0) ++w;
    return w;
  };
  size_t rank = n / 2;  // rank among the keys left, all in [lo, lo + range]
  uint32_t range = hi - lo;
  std::vector<uint32_t> count(size_t(1) << kBits);
  std::vector<uint32_t> keys;
  bool first = true;
  while (range != 0) {
    const int shift = std::max(0, width(range) - kBits);
    const size_t buckets = (range >> shift) + 1;
    std::fill(count.begin(), count.begin() + buckets, 0);
    const uint32_t* src = first ? bits.data() : keys.data();
    const size_t m = first ? n : keys.size();
    for (size_t i = 0; i < m; ++i) ++count[(src[i] - lo) >> shift];
    uint32_t bucket = 0;
    while (rank >= count[bucket]) rank -= count[bucket++];
    std::vector<uint32_t> kept;
    kept.reserve(count[bucket]);
    for (size_t i = 0; i < m; ++i)
      if (((src[i] - lo) >> shift) == bucket) kept.push_back(src[i]);
    keys.swap(kept);
    first = false;
    lo += bucket << shift;
    range = std::min(range - (bucket << shift), (shift == 0 ? 0u : (uint32_t(1) << shift) - 1));
  }
  float median;
  std::memcpy(&median, &lo, sizeof median);  // the keys left all equal lo
  return median;
}

}  // namespace obscura::appearance_internal
