// SPDX-License-Identifier: Apache-2.0
/// @file foreground_share.cc
/// @brief Converters to the foreground-share maps of foreground_share.h.
#include "obscura/occluder/foreground_share.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace obscura {

cv::Mat ForegroundShareFromMask(const cv::Mat& mask8u) {
  if (mask8u.type() != CV_8UC1) throw std::invalid_argument("ForegroundShareFromMask: need CV_8UC1");
  cv::Mat share;
  mask8u.convertTo(share, CV_32F, 1.0 / 255.0);
  return share;
}

cv::Mat ForegroundShareFromEvidence(const cv::Mat& evidence32f, double p_detect) {
  if (evidence32f.type() != CV_32FC1)
    throw std::invalid_argument("ForegroundShareFromEvidence: need CV_32FC1");
  if (!(p_detect > 0.5 && p_detect < 1.0))
    throw std::invalid_argument("ForegroundShareFromEvidence: p_detect must be in (0.5, 1)");
  cv::Mat share(evidence32f.size(), CV_32FC1);
  const double pd = p_detect;
  for (int y = 0; y < evidence32f.rows; ++y) {
    const float* e = evidence32f.ptr<float>(y);
    float* m = share.ptr<float>(y);
    for (int x = 0; x < evidence32f.cols; ++x) {
      const double r = std::exp(std::clamp(static_cast<double>(e[x]), -50.0, 50.0));
      const double v = (r * pd - (1.0 - pd)) / ((2.0 * pd - 1.0) * (1.0 + r));
      m[x] = static_cast<float>(std::clamp(v, 0.0, 1.0));
    }
  }
  return share;
}

cv::Mat ForegroundShareFromLogLikelihoods(const cv::Mat& log_l_background,
                                          const cv::Mat& log_l_object) {
  if (log_l_background.type() != CV_32FC1 || log_l_object.type() != CV_32FC1 ||
      log_l_background.size() != log_l_object.size())
    throw std::invalid_argument("ForegroundShareFromLogLikelihoods: need two CV_32FC1 maps of one size");
  cv::Mat share(log_l_background.size(), CV_32FC1);
  for (int y = 0; y < share.rows; ++y) {
    const float* b = log_l_background.ptr<float>(y);
    const float* o = log_l_object.ptr<float>(y);
    float* m = share.ptr<float>(y);
    for (int x = 0; x < share.cols; ++x) {
      const double d = static_cast<double>(o[x]) - b[x];
      m[x] = static_cast<float>(d >= 0 ? 1.0 / (1.0 + std::exp(-d)) : std::exp(d) / (1.0 + std::exp(d)));
    }
  }
  return share;
}

}  // namespace obscura
