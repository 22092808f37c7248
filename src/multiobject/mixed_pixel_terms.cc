// SPDX-License-Identifier: Apache-2.0
/// @file mixed_pixel_terms.cc
/// @brief 𝒫_l(I) = a Σ_S L_S(I) + (P_d − a) L_l(I) per pixel (part A; sensor of eqs. 17–18).
#include "obscura/multiobject/mixed_pixel_terms.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "obscura/core/error.h"

namespace obscura::multiobject {

bool SensorOptions::Check(std::string* error) const {
  if (!(p_detect > 0.0 && p_detect < 1.0)) {
    if (error) *error = "p_detect must be in (0, 1)";
    return false;
  }
  return true;
}

MixedPixelTerms ComputeMixedPixelTerms(const cv::Mat& log_background,
                                       const std::vector<cv::Mat>& log_objects, double log_uniform,
                                       const cv::Rect& roi_in, const SensorOptions& options) {
  if (log_background.type() != CV_32FC1)
    throw InputError("mixed pixel terms: log L_∅ map must be CV_32FC1");
  for (const cv::Mat& m : log_objects)
    if (m.type() != CV_32FC1 || m.size() != log_background.size())
      throw InputError("mixed pixel terms: object log-likelihood maps must be CV_32FC1 of the image size");
  MixedPixelTerms out;
  out.roi = roi_in & cv::Rect(0, 0, log_background.cols, log_background.rows);
  out.image_width = log_background.cols;
  const int m = static_cast<int>(log_objects.size());
  const int L = m + 2;
  out.num_labels = L;
  out.terms.assign(static_cast<size_t>(out.roi.area()) * L, 0.f);
  out.log_terms.assign(out.terms.size(), 0.f);
  if (out.roi.area() == 0) return out;
  // Sensor d_l (eqs. 17-18): d_l(l) = P_d, d_l(S != l) = a.
  const float a = static_cast<float>((1.0 - options.p_detect) / (L - 1));
  const float b = static_cast<float>(options.p_detect) - a;
  const float log_u = static_cast<float>(log_uniform);
  const cv::Rect roi = out.roi;
  tbb::parallel_for(tbb::blocked_range<int>(0, roi.height, 8), [&](const tbb::blocked_range<int>& r) {
    std::vector<float> log_l(L), l_rel(L);
    std::vector<const float*> obj(m);
    for (int yy = r.begin(); yy != r.end(); ++yy) {
      const int y = roi.y + yy;
      const float* bg = log_background.ptr<float>(y);
      for (int k = 0; k < m; ++k) obj[k] = log_objects[k].ptr<float>(y);
      const size_t row0 = static_cast<size_t>(yy) * roi.width * L;
      float* dst = out.terms.data() + row0;
      float* log_dst = out.log_terms.data() + row0;
      for (int xx = 0; xx < roi.width; ++xx) {
        const int x = roi.x + xx;
        log_l[0] = bg[x];
        for (int k = 0; k < m; ++k) log_l[k + 1] = obj[k][x];
        log_l[L - 1] = log_u;
        // -inf (a view without a model of an object) gives L = 0: exp(-inf) = 0, still a > 0.
        const float mx = *std::max_element(log_l.begin(), log_l.end());
        float total = 0;
        for (int l = 0; l < L; ++l) total += (l_rel[l] = std::exp(log_l[l] - mx));
        for (int l = 0; l < L; ++l) {
          const float t = a * total + b * l_rel[l];
          dst[xx * L + l] = t;
          log_dst[xx * L + l] = std::log(t);
        }
      }
    }
  });
  return out;
}

}  // namespace obscura::multiobject
