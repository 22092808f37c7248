// SPDX-License-Identifier: Apache-2.0
/// @file background_variance_prior.cc
/// @brief Shrinkage of the per-pixel background variance towards the per-channel median.
#include "obscura/appearance/background_variance_prior.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace obscura {

cv::Mat PredictiveBackgroundVariance(const cv::Mat& population_variance, int frames, double prior_frames) {
  CV_Assert(population_variance.type() == CV_32FC3);
  if (frames < 2 || !(prior_frames > 0)) throw std::invalid_argument("PredictiveBackgroundVariance: need n >= 2, ν > 0");
  const double n = frames;
  // v0 per channel: median of the unbiased variance n s² / (n - 1) over a 4-pixel grid.
  cv::Vec3d v0;
  for (int c = 0; c < 3; ++c) {
    std::vector<float> samples;
    for (int y = 0; y < population_variance.rows; y += 4)
      for (int x = 0; x < population_variance.cols; x += 4)
        samples.push_back(population_variance.at<cv::Vec3f>(y, x)[c]);
    std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
    v0[c] = samples[samples.size() / 2] * n / (n - 1);
  }
  cv::Mat out(population_variance.size(), CV_32FC3);
  const double scale = (1.0 + 1.0 / n) / (n - 1 + prior_frames);
  for (int y = 0; y < out.rows; ++y) {
    const cv::Vec3f* s2 = population_variance.ptr<cv::Vec3f>(y);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < out.cols; ++x)
      for (int c = 0; c < 3; ++c) o[x][c] = static_cast<float>((n * s2[x][c] + prior_frames * v0[c]) * scale);
  }
  return out;
}

}  // namespace obscura
