// SPDX-License-Identifier: Apache-2.0
/// @file upper_median.h
/// @brief The median of the colour-gain ratios (color_compensation.cc). Internal to the appearance module.
#pragma once

#include <vector>

namespace obscura::appearance_internal {

/// The element of rank size/2 of `values` (the upper median), exactly the value that
/// std::nth_element(begin, begin + size/2, end) places there; reorders or keeps `values`
/// (unspecified order afterwards). Radix selection when every value is a positive finite float,
/// nth_element otherwise. `values` must not be empty.
float UpperMedian(std::vector<float>* values);

}  // namespace obscura::appearance_internal
