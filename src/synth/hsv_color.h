// SPDX-License-Identifier: Apache-2.0
/// @file hsv_color.h
/// @brief HSV to linear RGB for the generator's clothing and the randomizer's draws (internal).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace obscura::synth {

/// HSV, all in [0, 1], to linear RGB (the generator's convention: display value ^ 2.2).
inline Eigen::Vector3d HsvToLinear(double h, double s, double v) {
  h = (h - std::floor(h)) * 6.0;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  Eigen::Vector3d rgb;
  switch (i) {
    case 0: rgb = {v, t, p}; break;
    case 1: rgb = {q, v, p}; break;
    case 2: rgb = {p, v, t}; break;
    case 3: rgb = {p, q, v}; break;
    case 4: rgb = {t, p, v}; break;
    default: rgb = {v, p, q}; break;
  }
  return rgb.array().pow(2.2);
}

}  // namespace obscura::synth
