// SPDX-License-Identifier: Apache-2.0
/// @file shadow_texture.cc
/// @brief Windowed normalized cross-correlation of frame and background luminance (shadow_texture.h).
#include "obscura/appearance/shadow_texture.h"

#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/shadow_model.h"

namespace obscura {

cv::Mat ShadowTextureMismatch(const cv::Mat& bgr, const BackgroundModel& background, const ShadowModelOptions& o) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.size() == background.Size());
  const cv::Matx13f sum3(1, 1, 1);
  cv::Mat frame_f, y, yb, noise;
  bgr.convertTo(frame_f, CV_32FC3);
  cv::transform(frame_f, y, sum3);
  cv::transform(background.Mean(), yb, sum3);
  cv::transform(background.Variance(), noise, sum3);
  const cv::Size window(2 * o.texture_window_px + 1, 2 * o.texture_window_px + 1);
  auto box = [&](const cv::Mat& m) {
    cv::Mat out;
    cv::boxFilter(m, out, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat m_y = box(y), m_b = box(yb), m_n = box(noise);
  const cv::Mat m_yy = box(y.mul(y)), m_bb = box(yb.mul(yb)), m_yb = box(y.mul(yb));
  const float snr = static_cast<float>(o.texture_min_snr), min_ncc = static_cast<float>(o.texture_min_ncc);
  cv::Mat mismatch(bgr.size(), CV_8UC1, cv::Scalar(0));
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      const float *my = m_y.ptr<float>(r), *mb = m_b.ptr<float>(r), *mn = m_n.ptr<float>(r);
      const float *myy = m_yy.ptr<float>(r), *mbb = m_bb.ptr<float>(r), *myb = m_yb.ptr<float>(r);
      std::uint8_t* out = mismatch.ptr<std::uint8_t>(r);
      for (int x = 0; x < bgr.cols; ++x) {
        const float var_b = mbb[x] - mb[x] * mb[x];
        if (!(var_b >= snr * mn[x])) continue;  // flat background: the texture cannot tell
        const float var_y = std::max(myy[x] - my[x] * my[x], 1e-3f);
        const float cov = myb[x] - my[x] * mb[x];
        if (cov < min_ncc * std::sqrt(var_y * var_b)) out[x] = 255;
      }
    }
  });
  return mismatch;
}

}  // namespace obscura
