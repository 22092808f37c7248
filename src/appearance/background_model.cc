// SPDX-License-Identifier: Apache-2.0
/// @file background_model.cc
/// @brief Welford accumulation, floored diagonal Gaussian log density (with the misregistration
///        window), save/load as FileStorage metadata + lossless float TIFFs.
#include "obscura/appearance/background_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>
#include <stdexcept>
#include <utility>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "appearance/likelihood_kernels.h"
#include "obscura/appearance/background_variance_prior.h"
#include "appearance/model_file.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {
namespace fs = std::filesystem;

namespace {
constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "obscura_background_model";
constexpr double kLog2Pi = 1.8378770664093453;
}  // namespace

bool BackgroundModelOptions::Check(std::string* error) const {
  if (!(variance_floor > 0.0) || !std::isfinite(variance_floor)) {
    *error = "background.variance_floor must be > 0 (8-bit levels^2), got " +
             std::to_string(variance_floor);
    return false;
  }
  if (min_frames < 1) {
    *error = "background.min_frames must be >= 1, got " + std::to_string(min_frames);
    return false;
  }
  if (!(variance_prior_frames >= 0) || !std::isfinite(variance_prior_frames)) {
    *error = "background.variance_prior_frames must be >= 0";
    return false;
  }
  if (frame_stride < 1) {
    *error = "background.frame_stride must be >= 1, got " + std::to_string(frame_stride);
    return false;
  }
  return true;
}

// ------------------------------------------------------------------------------ accumulator
void BackgroundAccumulator::Add(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) throw InputError("background frame must be 8-bit BGR (CV_8UC3)");
  if (count_ == 0) {
    mean_ = cv::Mat::zeros(bgr.size(), CV_64FC3);
    m2_ = cv::Mat::zeros(bgr.size(), CV_64FC3);
  } else if (bgr.size() != mean_.size()) {
    throw InputError("background frame is " + std::to_string(bgr.cols) + "x" +
                     std::to_string(bgr.rows) + " but earlier frames were " +
                     std::to_string(mean_.cols) + "x" + std::to_string(mean_.rows));
  }
  ++count_;
  const double inv_n = 1.0 / count_;
  // Welford's online update, per pixel and channel:
  //   δ = x - μ_{n-1};  μ_n = μ_{n-1} + δ / n;  M2_n = M2_{n-1} + δ (x - μ_n).
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const uint8_t* src = bgr.ptr<uint8_t>(y);
      double* mu = mean_.ptr<double>(y);
      double* m2 = m2_.ptr<double>(y);
      for (int i = 0; i < 3 * bgr.cols; ++i) {
        const double x = src[i];
        const double delta = x - mu[i];
        mu[i] += delta * inv_n;
        m2[i] += delta * (x - mu[i]);
      }
    }
  });
}

cv::Mat BackgroundAccumulator::Mean() const {
  cv::Mat out;
  mean_.convertTo(out, CV_32FC3);
  return out;
}

cv::Mat BackgroundAccumulator::Variance() const {
  cv::Mat out;
  if (count_ > 0) m2_.convertTo(out, CV_32FC3, 1.0 / count_);
  return out;
}

// ------------------------------------------------------------------------------ model
BackgroundModel::BackgroundModel(BackgroundModelSource source, cv::Mat mean, cv::Mat variance,
                                 int frames_used, double variance_floor)
    : source_(std::move(source)),
      mean_(std::move(mean)),
      variance_(std::move(variance)),
      frames_used_(frames_used),
      variance_floor_(variance_floor) {
  CV_Assert(mean_.type() == CV_32FC3 && variance_.type() == CV_32FC3 &&
            mean_.size() == variance_.size());
  if (!(variance_floor_ > 0)) throw std::invalid_argument("variance_floor must be > 0");
  variance_ = cv::max(variance_, variance_floor_);  // the documented floor
  Precompute();
}

void BackgroundModel::Precompute() {
  cv::divide(1.0, variance_, inv_variance_);
  log_norm_.create(mean_.size(), CV_32FC1);
  for (int y = 0; y < mean_.rows; ++y) {
    const cv::Vec3f* var = variance_.ptr<cv::Vec3f>(y);
    float* ln = log_norm_.ptr<float>(y);
    for (int x = 0; x < mean_.cols; ++x)
      ln[x] = static_cast<float>(
          -0.5 * (3.0 * kLog2Pi + std::log(var[x][0]) + std::log(var[x][1]) + std::log(var[x][2])));
  }
}

BackgroundModel LearnBackgroundModel(const std::function<cv::Mat(int frame)>& read,
                                     const BackgroundModelSource& source,
                                     const BackgroundModelOptions& options) {
  CheckOptions(options, "background model options");
  BackgroundAccumulator acc;
  const int stride = std::max(1, source.frame_stride);
  for (int f = source.first_frame; f <= source.last_frame; f += stride) acc.Add(read(f));
  if (acc.Count() < options.min_frames)
    throw InputError("camera '" + source.camera_name + "': background range [" +
                     std::to_string(source.first_frame) + ", " + std::to_string(source.last_frame) +
                     "] (stride " + std::to_string(stride) + ") gives " +
                     std::to_string(acc.Count()) + " frame(s); at least " +
                     std::to_string(options.min_frames) + " are needed");
  BackgroundModelSource src = source;
  src.frame_stride = stride;
  cv::Mat variance = acc.Variance();
  if (options.variance_prior_frames > 0)
    variance = PredictiveBackgroundVariance(variance, acc.Count(), options.variance_prior_frames);
  return BackgroundModel(src, acc.Mean(), variance, acc.Count(), options.variance_floor);
}

cv::Mat BackgroundModel::LogLikelihood(const cv::Mat& bgr, const cv::Vec3f& gain_bgr,
                                       int neighborhood_radius_px, float accept_log_likelihood,
                                       const cv::Mat& accept_offset) const {
  CV_Assert(!Empty());
  if (bgr.type() != CV_8UC3 || bgr.size() != mean_.size())
    throw InputError("background model of camera '" + source_.camera_name + "' is " +
                     std::to_string(mean_.cols) + "x" + std::to_string(mean_.rows) +
                     " (8-bit BGR); got a " + std::to_string(bgr.cols) + "x" +
                     std::to_string(bgr.rows) + " image of type " + cv::typeToString(bgr.type()));
  if (neighborhood_radius_px < 0) throw std::invalid_argument("neighborhood_radius_px must be >= 0");
  CV_Assert(accept_offset.empty() || (accept_offset.type() == CV_32FC1 && accept_offset.size() == bgr.size()));
  const int r = neighborhood_radius_px;
  const int w = bgr.cols, h = bgr.rows;
  const cv::Vec3f g = gain_bgr;
  cv::Mat out(bgr.size(), CV_32FC1);
  // log N(I; g ⊙ μ, diag σ²) = -½ Σ_c (I_c - g_c μ_c)² / σ_c² - ½ Σ_c log(2π σ_c²), model pixel
  // (xm, d) with d the row of the window (row pointers below, clamped to the image).
  const int win = 2 * r + 1;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    std::vector<const cv::Vec3f*> mu_rows(win), iv_rows(win);
    std::vector<const float*> ln_rows(win);
    auto log_density = [&](const cv::Vec3b& v, int xm, int d) {
      const cv::Vec3f& mu = mu_rows[d][xm];
      const cv::Vec3f& iv = iv_rows[d][xm];
      const float d0 = v[0] - g[0] * mu[0], d1 = v[1] - g[1] * mu[1], d2 = v[2] - g[2] * mu[2];
      return ln_rows[d][xm] - 0.5f * (d0 * d0 * iv[0] + d1 * d1 * iv[1] + d2 * d2 * iv[2]);
    };
    for (int y = rows.start; y < rows.end; ++y) {
      for (int d = 0; d < win; ++d) {  // window row d is image row clamp(y - r + d)
        const int ym = std::clamp(y - r + d, 0, h - 1);
        mu_rows[d] = mean_.ptr<cv::Vec3f>(ym);
        iv_rows[d] = inv_variance_.ptr<cv::Vec3f>(ym);
        ln_rows[d] = log_norm_.ptr<float>(ym);
      }
      const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(y);
      float* dst = out.ptr<float>(y);
      const float* offset = accept_offset.empty() ? nullptr : accept_offset.ptr<float>(y);
      // Outside the volume's footprint: the model's own peak (pixel_footprint.h).
      int x_begin = 0, x_end = w;
      footprint_.Span(y, w, &x_begin, &x_end);
      const float* peak = log_norm_.ptr<float>(y);
      std::copy(peak, peak + x_begin, dst);
      std::copy(peak + x_end, peak + w, dst + x_end);
      // The model pixel of the same column for the whole span (vectorized, the same values as
      // log_density(src[x], x, r)), then the window only where that does not already accept.
      appearance_internal::BackgroundCentreRow(bgr.ptr<uint8_t>(y) + 3 * x_begin,
                                               reinterpret_cast<const float*>(mu_rows[r] + x_begin),
                                               reinterpret_cast<const float*>(iv_rows[r] + x_begin), ln_rows[r] + x_begin, g[0], g[1], g[2],
                                               dst + x_begin, x_end - x_begin);
      if (r == 0) continue;
      for (int x = x_begin; x < x_end; ++x) {
        float best = dst[x];
        if (best >= accept_log_likelihood + (offset != nullptr ? offset[x] : 0.0f)) continue;
        // Max over the model pixels of the (2r+1)^2 window, clamped to the image (columns clamped
        // only near the left and right borders).
        const bool interior = x >= r && x + r < w;
        for (int d = 0; d < win; ++d)
          for (int dx = -r; dx <= r; ++dx)
            best = std::max(best, log_density(src[x], interior ? x + dx : std::clamp(x + dx, 0, w - 1), d));
        dst[x] = best;
      }
    }
  });
  return out;
}

void BackgroundModel::SetFootprint(PixelFootprint footprint) {
  if (!footprint.FitsRows(mean_.rows))
    throw std::invalid_argument("BackgroundModel::SetFootprint: camera '" + source_.camera_name + "' has " +
                                std::to_string(mean_.rows) + " image rows, the footprint " +
                                std::to_string(footprint.x_begin.size()));
  footprint_ = std::move(footprint);
}

double BackgroundModel::LogLikelihoodAt(int x, int y, const cv::Vec3b& bgr,
                                        const cv::Vec3f& gain_bgr) const {
  const cv::Vec3f mu = mean_.at<cv::Vec3f>(y, x);
  const cv::Vec3f var = variance_.at<cv::Vec3f>(y, x);
  double log_density = 0;
  for (int c = 0; c < 3; ++c) {
    const double d = bgr[c] - static_cast<double>(gain_bgr[c]) * mu[c];
    log_density += -0.5 * d * d / var[c] - 0.5 * std::log(2.0 * M_PI * var[c]);
  }
  return log_density;
}

namespace {

// FNV-1a 64 over the matrix bytes (continuous), as hex: detects a torn or mixed file set.
std::string Checksum(const cv::Mat& m) {
  CV_Assert(m.isContinuous());
  uint64_t h = 1469598103934665603ull;
  const uint8_t* p = m.ptr<uint8_t>();
  const size_t n = m.total() * m.elemSize();
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

fs::path WithSuffix(const fs::path& metadata, const std::string& suffix) {
  std::string name = metadata.filename().string();
  for (const char* ext : {".yml.gz", ".yaml.gz", ".yml", ".yaml"}) {
    const std::string e(ext);
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) {
      name.resize(name.size() - e.size());
      break;
    }
  }
  return metadata.parent_path() / (name + suffix);
}

}  // namespace

fs::path BackgroundModel::MeanImagePath(const fs::path& path) { return WithSuffix(path, ".mean.tiff"); }
fs::path BackgroundModel::VarianceImagePath(const fs::path& path) {
  return WithSuffix(path, ".variance.tiff");
}

void BackgroundModel::Save(const fs::path& path) const {
  CV_Assert(!Empty());
  const cv::Mat mean = mean_.isContinuous() ? mean_ : mean_.clone();
  const cv::Mat variance = variance_.isContinuous() ? variance_ : variance_.clone();
  auto write_image = [](const fs::path& target, const cv::Mat& image) {
    // LZW (5), lossless: OpenCV's default for 3-channel float TIFF is lossy SGILOG.
    WriteImageAtomically(target, image, {cv::IMWRITE_TIFF_COMPRESSION, 5});
  };
  // Images first, metadata (with their checksums) last: a reader trusts only a complete set.
  write_image(MeanImagePath(path), mean);
  write_image(VarianceImagePath(path), variance);
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    cv::FileStorage out(tmp.string(), cv::FileStorage::WRITE);
    if (!out.isOpened()) throw std::runtime_error("cannot write " + tmp.string());
    out << "format" << kFormatName << "version" << kFormatVersion;
    out << "camera" << source_.camera_name << "image_width" << mean_.cols << "image_height"
        << mean_.rows << "background_pattern" << source_.background_pattern << "first_frame"
        << source_.first_frame << "last_frame" << source_.last_frame << "frame_stride"
        << source_.frame_stride << "frames_used" << frames_used_ << "variance_floor"
        << variance_floor_ << "colour_units" << "8-bit BGR levels";
    out << "mean_file" << MeanImagePath(path).filename().string() << "mean_checksum" << Checksum(mean);
    out << "variance_file" << VarianceImagePath(path).filename().string() << "variance_checksum"
        << Checksum(variance);
    out.release();
  });
}

BackgroundModel BackgroundModel::Load(const fs::path& path, const std::string& expected_camera,
                                      const cv::Size& expected_size) {
  const std::string where = "background model " + path.string();
  cv::FileStorage in = OpenVersionedModelFile(path, where, "background model", kFormatName, kFormatVersion);
  BackgroundModelSource source;
  int width = 0, height = 0, frames_used = 0;
  double floor = 0;
  std::string mean_file, variance_file, mean_sum, variance_sum;
  try {
    in["camera"] >> source.camera_name;
    in["image_width"] >> width;
    in["image_height"] >> height;
    in["background_pattern"] >> source.background_pattern;
    in["first_frame"] >> source.first_frame;
    in["last_frame"] >> source.last_frame;
    in["frame_stride"] >> source.frame_stride;
    in["frames_used"] >> frames_used;
    in["variance_floor"] >> floor;
    in["mean_file"] >> mean_file;
    in["mean_checksum"] >> mean_sum;
    in["variance_file"] >> variance_file;
    in["variance_checksum"] >> variance_sum;
  } catch (const cv::Exception& e) {
    throw InputError(where + ": malformed (" + e.msg + ")");
  }
  if (!expected_camera.empty() && source.camera_name != expected_camera)
    throw InputError(where + ": learned for camera '" + source.camera_name + "', expected '" +
                     expected_camera + "'");
  if (expected_size.area() > 0 && cv::Size(width, height) != expected_size)
    throw InputError(where + ": image size " + std::to_string(width) + "x" +
                     std::to_string(height) + " but camera '" + expected_camera + "' is " +
                     std::to_string(expected_size.width) + "x" +
                     std::to_string(expected_size.height));
  if (mean_file.empty() || variance_file.empty() || !(floor > 0))
    throw InputError(where + ": malformed: needs mean_file, variance_file and variance_floor > 0");
  auto read_image = [&](const std::string& name, const std::string& checksum, const char* what) {
    const fs::path file = path.parent_path() / name;
    cv::Mat image = fs::exists(file) ? cv::imread(file.string(), cv::IMREAD_UNCHANGED) : cv::Mat();
    if (image.empty()) throw InputError(where + ": " + what + " image " + file.string() + " missing or unreadable");
    if (image.type() != CV_32FC3 || image.cols != width || image.rows != height)
      throw InputError(where + ": " + what + " image " + file.string() + " must be " +
                       std::to_string(width) + "x" + std::to_string(height) + " 32-bit float BGR");
    if (Checksum(image) != checksum)
      throw InputError(where + ": " + what + " image " + file.string() +
                       " does not match the metadata (checksum): a stale or torn model");
    return image;
  };
  cv::Mat mean = read_image(mean_file, mean_sum, "mean");
  cv::Mat variance = read_image(variance_file, variance_sum, "variance");
  if (!cv::checkRange(mean) || !cv::checkRange(variance))
    throw InputError(where + ": malformed: non-finite mean or variance");
  return BackgroundModel(source, mean, variance, frames_used, floor);
}

}  // namespace obscura
