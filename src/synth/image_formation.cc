// SPDX-License-Identifier: Apache-2.0
/// @file image_formation.cc
/// @brief Camera response and sensor model (see image_formation.h for the pipeline).
#include "obscura/synth/image_formation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "texture.h"

namespace obscura::synth {
namespace {

constexpr std::uint32_t kGaussMask = (1u << 16) - 1;

// 65536 standard normal samples (Box-Muller on hashed uniforms); a hash of (seed, pixel,
// channel) picks one, which keeps the per-pixel cost to two integer hashes.
const std::vector<float>& GaussTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kGaussMask + 1);
    for (std::uint32_t i = 0; i <= kGaussMask; ++i) {
      const std::uint32_t h = texture::Hash(i * 2654435761u + 12345u);
      const double u1 = texture::Unit(h) + 0.5 / 16777216.0;
      const double u2 = texture::Unit(texture::Hash(h ^ 0x68e31da4U));
      t[i] = static_cast<float>(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2));
    }
    return t;
  }();
  return table;
}

}  // namespace

Eigen::Vector3d GainAt(const CameraResponse& r, const ImagingSpec& im, double t) {
  Eigen::Vector3d g = r.gain_rgb;
  if (im.wb_drift <= 0) return g;
  for (int c = 0; c < 3; ++c)
    g[c] *= 1.0 + im.wb_drift * (std::sin(2.0 * 3.14159265358979323846 * t / r.wb_period_s[c] + r.wb_phase_rad[c]) -
                                 std::sin(r.wb_phase_rad[c]));
  return g;
}

cv::Mat FormImage(const cv::Mat& radiance_rgb, const CameraResponse& response, const ImagingSpec& im,
                  std::uint32_t noise_seed) {
  cv::Mat blurred = radiance_rgb;
  if (im.blur_sigma_px > 0) cv::GaussianBlur(radiance_rgb, blurred, cv::Size(0, 0), im.blur_sigma_px);
  const int w = radiance_rgb.cols, h = radiance_rgb.rows;
  cv::Mat out(h, w, CV_8UC3);
  const double inv_gamma = 1.0 / response.gamma;
  // A 4096-entry table of the encoding curve per channel keeps the pow() out of the pixel loop.
  constexpr int kLut = 4096;
  std::vector<float> lut(kLut + 1);
  const double b = response.black_level;
  for (int i = 0; i <= kLut; ++i)
    lut[i] = static_cast<float>(b > 0 ? b + (255.0 - b) * std::pow(static_cast<double>(i) / kLut, inv_gamma)
                                      : 255.0 * std::pow(static_cast<double>(i) / kLut, inv_gamma));
  const Eigen::Vector3d k = im.exposure * response.gain_rgb;
  const std::vector<float>& gauss = GaussTable();
  const double cu = 0.5 * (w - 1), cv = 0.5 * (h - 1), inv_r2_corner = 1.0 / (cu * cu + cv * cv);
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 8), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      const float* in = blurred.ptr<float>(v);
      std::uint8_t* px = out.ptr<std::uint8_t>(v);
      for (int u = 0; u < w; ++u) {
        const std::uint32_t pix = static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(w) + u;
        const double vignette =
            im.vignetting > 0 ? 1.0 - im.vignetting * ((u - cu) * (u - cu) + (v - cv) * (v - cv)) * inv_r2_corner : 1.0;
        for (int c = 0; c < 3; ++c) {
          const double x = std::clamp(k[c] * vignette * in[3 * u + c], 0.0, 1.0) * kLut;
          const int i = std::min(static_cast<int>(x), kLut - 1);
          double value = lut[i] + (x - i) * (lut[i + 1] - lut[i]);
          if (im.noise_sigma > 0) value += im.noise_sigma * gauss[texture::Hash(noise_seed ^ texture::Hash(pix * 3u + c)) & kGaussMask];
          px[3 * u + (2 - c)] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));  // RGB -> BGR
        }
      }
    }
  });
  if (im.jpeg_quality > 0) {
    std::vector<std::uint8_t> buf;
    cv::imencode(".jpg", out, buf, {cv::IMWRITE_JPEG_QUALITY, im.jpeg_quality});
    out = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  return out;
}

}  // namespace obscura::synth
