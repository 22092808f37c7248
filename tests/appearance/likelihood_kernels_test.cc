// SPDX-License-Identifier: Apache-2.0
// The vectorized likelihood row kernel (likelihood_kernels.h) against the scalar loop it
// replaced, on random images: bit-identical values.
#include "appearance/likelihood_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

#include "obscura/appearance/background_model.h"

namespace obscura {
namespace {

using appearance_internal::BackgroundCentreRow;

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The scalar density of BackgroundModel::LogLikelihood before the row kernel (float, no FMA).
float ScalarDensity(const cv::Vec3b& v, const cv::Vec3f& mu, const cv::Vec3f& iv, float ln, const cv::Vec3f& g) {
  const float d0 = v[0] - g[0] * mu[0], d1 = v[1] - g[1] * mu[1], d2 = v[2] - g[2] * mu[2];
  return ln - 0.5f * (d0 * d0 * iv[0] + d1 * d1 * iv[1] + d2 * d2 * iv[2]);
}

TEST(LikelihoodKernels, BackgroundCentreRowEqualsScalarDensityOnRandomRows) {
  cv::RNG rng(7);
  for (int n : {1, 7, 8, 9, 31, 720}) {
    cv::Mat bgr(1, n, CV_8UC3), mu(1, n, CV_32FC3), iv(1, n, CV_32FC3), ln(1, n, CV_32FC1);
    rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
    rng.fill(mu, cv::RNG::UNIFORM, 0.0, 255.0);
    rng.fill(iv, cv::RNG::UNIFORM, 1e-3, 0.1);
    rng.fill(ln, cv::RNG::UNIFORM, -12.0, -5.0);
    const cv::Vec3f g(0.8f, 1.1f, 1.37f);
    std::vector<float> dst(n);
    BackgroundCentreRow(bgr.ptr<uint8_t>(), mu.ptr<float>(), iv.ptr<float>(), ln.ptr<float>(), g[0], g[1], g[2],
                        dst.data(), n);
    for (int x = 0; x < n; ++x)
      ASSERT_TRUE(SameBits(dst[x], ScalarDensity(bgr.at<cv::Vec3b>(x), mu.at<cv::Vec3f>(x), iv.at<cv::Vec3f>(x),
                                                 ln.at<float>(x), g)))
          << "n " << n << " x " << x;
  }
}

// BackgroundModel::LogLikelihood with the window (r = 1, 2) and a per-pixel accept map, against
// a brute-force scalar window maximum: the same bits wherever the window is searched, the centre
// density where it is accepted.
TEST(LikelihoodKernels, BackgroundWindowSearchEqualsBruteForceWithAcceptMap) {
  cv::RNG rng(11);
  const cv::Size size(37, 23);
  cv::Mat mean(size, CV_32FC3), var(size, CV_32FC3), frame(size, CV_8UC3), offset(size, CV_32FC1);
  rng.fill(mean, cv::RNG::UNIFORM, 20.0, 230.0);
  rng.fill(var, cv::RNG::UNIFORM, 16.0, 400.0);
  cv::Mat noise(size, CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 15.0);
  cv::Mat(mean + noise).convertTo(frame, CV_8UC3);  // saturating: near the model, some far from it
  rng.fill(offset, cv::RNG::UNIFORM, -10.0, 5.0);  // some pixels accept at the centre, some search
  const BackgroundModel model({"cam0", "", 0, 9, 1}, mean, var, 10, 16.0);
  const cv::Vec3f g(1.05f, 0.95f, 1.0f);
  const float accept = -12.0f;
  const cv::Mat& m = model.Mean();
  const cv::Mat iv = 1.0 / model.Variance();
  cv::Mat ln(size, CV_32FC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const cv::Vec3f v = model.Variance().at<cv::Vec3f>(y, x);
      ln.at<float>(y, x) = static_cast<float>(
          -0.5 * (3.0 * 1.8378770664093453 + std::log(v[0]) + std::log(v[1]) + std::log(v[2])));
    }
  for (int r : {0, 1, 2}) {
    const cv::Mat out = model.LogLikelihood(frame, g, r, accept, offset);
    int searched = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const cv::Vec3b v = frame.at<cv::Vec3b>(y, x);
        float best = ScalarDensity(v, m.at<cv::Vec3f>(y, x), iv.at<cv::Vec3f>(y, x), ln.at<float>(y, x), g);
        if (r > 0 && best < accept + offset.at<float>(y, x)) {
          ++searched;
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) {
              const int ym = std::clamp(y + dy, 0, size.height - 1), xm = std::clamp(x + dx, 0, size.width - 1);
              best = std::max(best, ScalarDensity(v, m.at<cv::Vec3f>(ym, xm), iv.at<cv::Vec3f>(ym, xm),
                                                  ln.at<float>(ym, xm), g));
            }
        }
        ASSERT_TRUE(SameBits(out.at<float>(y, x), best)) << "r " << r << " at (" << x << ", " << y << ")";
      }
    if (r > 0) {
      EXPECT_GT(searched, size.area() / 10);  // both paths are exercised
      EXPECT_LT(searched, size.area() * 9 / 10);
    }
  }
}

}  // namespace
}  // namespace obscura
