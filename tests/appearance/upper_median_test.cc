// SPDX-License-Identifier: Apache-2.0
// UpperMedian (radix selection) against std::nth_element on random ratio-like samples, ties,
// sizes around the nth_element fallback, and non-positive input.
#include "appearance/upper_median.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace obscura {
namespace {

float NthElementMedian(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void ExpectSameAsNthElement(const std::vector<float>& values, const char* what) {
  std::vector<float> copy = values;
  const float got = appearance_internal::UpperMedian(&copy);
  const float want = NthElementMedian(values);
  EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << what << ", n " << values.size() << ": " << got << " vs " << want;
}

TEST(UpperMedian, EqualsNthElementOnRandomGainRatios) {
  std::mt19937 rng(3);
  for (size_t n : {1u, 2u, 63u, 64u, 65u, 1000u, 20001u, 21600u}) {
    // I / μ of 8-bit levels: clustered near a gain, with outliers (foreground) either side.
    std::uniform_int_distribution<int> level(10, 245);
    std::normal_distribution<float> near(1.0f, 0.03f);
    std::vector<float> v(n);
    for (size_t i = 0; i < n; ++i)
      v[i] = i % 5 == 0 ? static_cast<float>(level(rng)) / static_cast<float>(level(rng))
                        : std::max(0.05f, near(rng)) * 1.13f;
    ExpectSameAsNthElement(v, "ratios");
  }
}

TEST(UpperMedian, EqualsNthElementWithManyTiesAndAcrossBucketBorders) {
  std::mt19937 rng(4);
  std::vector<float> ties(5001);
  for (float& x : ties) x = static_cast<float>(1 + rng() % 4) / 3.0f;  // four distinct values
  ExpectSameAsNthElement(ties, "ties");
  std::vector<float> spread(4096);  // powers of two and their neighbours: every pass splits
  for (size_t i = 0; i < spread.size(); ++i)
    spread[i] = std::nextafter(std::ldexp(1.0f, static_cast<int>(rng() % 40) - 20), rng() % 2 ? 0.0f : 1e30f);
  ExpectSameAsNthElement(spread, "spread");
}

TEST(UpperMedian, FallsBackToNthElementOnNonPositiveValues) {
  std::vector<float> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 37) - 18.0f;  // negatives and zeros
  ExpectSameAsNthElement(v, "signed");
}

}  // namespace
}  // namespace obscura
