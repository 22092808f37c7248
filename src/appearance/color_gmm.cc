// SPDX-License-Identifier: Apache-2.0
/// @file color_gmm.cc
/// @brief cv::ml::EM training with a covariance floor, direct and table-driven evaluation, I/O.
#include "obscura/appearance/color_gmm.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/ml.hpp>

#include "appearance/model_file.h"
#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {
namespace fs = std::filesystem;

namespace {
constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "obscura_color_gmm";
constexpr double kLog2Pi = 1.8378770664093453;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Samples as an N x 3 CV_64FC1 matrix.
cv::Mat SamplesAsRows(const cv::Mat& samples) {
  cv::Mat rows;
  if (samples.channels() == 3) {
    samples.reshape(1, static_cast<int>(samples.total())).convertTo(rows, CV_64F);
  } else if (samples.channels() == 1 && samples.cols == 3) {
    samples.convertTo(rows, CV_64F);
  } else {
    throw std::invalid_argument("ColorGmm::Train: samples must be N x 3 (1 channel) or 3-channel");
  }
  return rows;
}

cv::Matx33d FloorEigenvalues(const cv::Matx33d& cov, double floor) {
  cv::Mat evals, evecs;
  cv::eigen(cv::Mat(cov), evals, evecs);  // cov = evecs^T diag(evals) evecs
  cv::Matx33d d = cv::Matx33d::zeros();
  for (int i = 0; i < 3; ++i) d(i, i) = std::max(evals.at<double>(i), floor);
  const cv::Matx33d v(evecs);
  cv::Matx33d out = v.t() * d * v;
  return 0.5 * (out + out.t());
}

}  // namespace

bool ColorGmmOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& what) {
    *error = "gmm." + what;
    return false;
  };
  if (components < 1) return fail("components must be >= 1");
  if (!(covariance_floor > 0)) return fail("covariance_floor must be > 0 (8-bit levels^2)");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(epsilon > 0)) return fail("epsilon must be > 0");
  if (max_training_samples < components) return fail("max_training_samples must be >= components");
  if (min_samples_per_component < 1) return fail("min_samples_per_component must be >= 1");
  if (lut_bins < 0 || lut_bins == 1 || lut_bins > 255)
    return fail("lut_bins must be 0 (no table) or in [2, 255]");
  return true;
}

std::vector<fs::path> ListAppearanceImages(const fs::path& camera_dir) {
  std::vector<fs::path> images;
  std::error_code ec;
  if (!fs::is_directory(camera_dir, ec)) return images;
  for (const auto& entry : fs::directory_iterator(camera_dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && EndsWith(name, ".png") && !EndsWith(name, ".mask.png"))
      images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());
  return images;
}

std::string DescribeAppearanceDir(const fs::path& camera_dir) {
  std::string out = fs::absolute(camera_dir).lexically_normal().string();
  auto describe = [&](const fs::path& p) {
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    const auto mtime = fs::last_write_time(p, ec).time_since_epoch().count();
    out += ";" + p.filename().string() + ":" + std::to_string(ec ? 0 : size) + ":" +
           std::to_string(ec ? 0 : mtime);
  };
  for (const fs::path& image : ListAppearanceImages(camera_dir)) {
    describe(image);
    describe(image.parent_path() / (image.stem().string() + ".mask.png"));
  }
  return out;
}

std::string SummarizeColorGmmOptions(const ColorGmmOptions& o) {
  return "components=" + std::to_string(o.components) +
         " covariance_floor=" + std::to_string(o.covariance_floor) +
         " max_iterations=" + std::to_string(o.max_iterations) + " epsilon=" + std::to_string(o.epsilon) +
         " max_training_samples=" + std::to_string(o.max_training_samples) +
         " lut_bins=" + std::to_string(o.lut_bins) + " seed=" + std::to_string(o.seed);
}

ColorGmm::ColorGmm(ColorGmmSource source, std::vector<double> weights, std::vector<cv::Vec3d> means,
                   std::vector<cv::Matx33d> covariances, int lut_bins)
    : source_(std::move(source)),
      weights_(std::move(weights)),
      means_(std::move(means)),
      covariances_(std::move(covariances)),
      lut_bins_(lut_bins) {
  if (weights_.empty() || weights_.size() != means_.size() || weights_.size() != covariances_.size())
    throw std::invalid_argument("ColorGmm: weights, means and covariances must be non-empty and equal in number");
  Precompute();
}

void ColorGmm::Precompute() {
  const size_t k = weights_.size();
  log_coef_.resize(k);
  inv_cov_.resize(k);
  const double wsum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  for (size_t j = 0; j < k; ++j) {
    const double det = cv::determinant(covariances_[j]);
    if (!(det > 0) || !(weights_[j] >= 0))
      throw std::invalid_argument("ColorGmm: covariance not positive definite or negative weight");
    inv_cov_[j] = covariances_[j].inv(cv::DECOMP_CHOLESKY);
    log_coef_[j] = std::log(std::max(weights_[j] / wsum, 1e-300)) - 0.5 * (3 * kLog2Pi + std::log(det));
  }
  lut_.clear();
  if (lut_bins_ <= 0) return;
  const int n = lut_bins_ + 1;
  lut_.resize(static_cast<size_t>(n) * n * n);
  const double step = 255.0 / lut_bins_;
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    for (int b = r.start; b < r.end; ++b)
      for (int g = 0; g < n; ++g)
        for (int rr = 0; rr < n; ++rr)
          lut_[(static_cast<size_t>(b) * n + g) * n + rr] =
              static_cast<float>(LogDensity(cv::Vec3d(b * step, g * step, rr * step)));
  });
}

double ColorGmm::LogDensity(const cv::Vec3d& bgr) const {
  if (Empty()) return -INFINITY;
  // log Σ_j w_j N(I; μ_j, Σ_j) by log-sum-exp.
  double terms[64];
  std::vector<double> heap;
  double* t = terms;
  if (weights_.size() > 64) {
    heap.resize(weights_.size());
    t = heap.data();
  }
  double best = -INFINITY;
  for (size_t j = 0; j < weights_.size(); ++j) {
    const cv::Vec3d d = bgr - means_[j];
    const cv::Vec3d sd = inv_cov_[j] * d;
    const double m2 = d.dot(sd);
    t[j] = log_coef_[j] - 0.5 * m2;
    best = std::max(best, t[j]);
  }
  double sum = 0;
  for (size_t j = 0; j < weights_.size(); ++j) sum += std::exp(t[j] - best);
  return best + std::log(sum);
}

double ColorGmm::LogDensityUpperBound() const {
  if (Empty()) return -INFINITY;
  double best = -INFINITY;
  for (double c : log_coef_) best = std::max(best, c);
  double sum = 0;
  for (double c : log_coef_) sum += std::exp(c - best);
  return best + std::log(sum);
}

cv::Mat ColorGmm::LogLikelihood(const cv::Mat& bgr) const { return LogLikelihood(bgr, PixelFootprint()); }

cv::Mat ColorGmm::LogLikelihood(const cv::Mat& bgr, const PixelFootprint& footprint) const {
  if (bgr.type() != CV_8UC3) throw InputError("ColorGmm::LogLikelihood: image must be 8-bit BGR");
  if (!footprint.FitsRows(bgr.rows))
    throw std::invalid_argument("ColorGmm::LogLikelihood: footprint rows do not match the image");
  if (Empty()) return cv::Mat(bgr.size(), CV_32FC1, cv::Scalar(-INFINITY));
  cv::Mat out(bgr.size(), CV_32FC1);
  // Row y's pixels outside the footprint: -inf (no object there); returns the span to evaluate.
  auto span = [&](int y, float* dst, int* begin, int* end) {
    footprint.Span(y, bgr.cols, begin, end);
    std::fill(dst, dst + *begin, -INFINITY);
    std::fill(dst + *end, dst + bgr.cols, -INFINITY);
  };
  if (lut_.empty()) {
    cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
      for (int y = rows.start; y < rows.end; ++y) {
        const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(y);
        float* dst = out.ptr<float>(y);
        int x_begin = 0, x_end = 0;
        span(y, dst, &x_begin, &x_end);
        for (int x = x_begin; x < x_end; ++x)
          dst[x] = static_cast<float>(LogDensity(cv::Vec3d(src[x][0], src[x][1], src[x][2])));
      }
    });
    return out;
  }
  // Trilinear interpolation in the (B+1)^3 node table; per 8-bit level: cell index and fraction.
  const int bins = lut_bins_, n = bins + 1;
  int cell[256];
  float frac[256];
  for (int v = 0; v < 256; ++v) {
    const double t = v * bins / 255.0;
    cell[v] = std::min(static_cast<int>(t), bins - 1);
    frac[v] = static_cast<float>(t - cell[v]);
  }
  const size_t sb = static_cast<size_t>(n) * n, sg = n;
  const float* lut = lut_.data();
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(y);
      float* dst = out.ptr<float>(y);
      int x_begin = 0, x_end = 0;
      span(y, dst, &x_begin, &x_end);
      for (int x = x_begin; x < x_end; ++x) {
        const int b = src[x][0], g = src[x][1], r = src[x][2];
        const float fb = frac[b], fg = frac[g], fr = frac[r];
        const float* p = lut + cell[b] * sb + cell[g] * sg + cell[r];
        const float c00 = p[0] + fr * (p[1] - p[0]);
        const float c01 = p[sg] + fr * (p[sg + 1] - p[sg]);
        const float c10 = p[sb] + fr * (p[sb + 1] - p[sb]);
        const float c11 = p[sb + sg] + fr * (p[sb + sg + 1] - p[sb + sg]);
        const float c0 = c00 + fg * (c01 - c00);
        const float c1 = c10 + fg * (c11 - c10);
        dst[x] = c0 + fb * (c1 - c0);
      }
    }
  });
  return out;
}

ColorGmm ColorGmm::Train(const cv::Mat& samples_bgr, const ColorGmmSource& source,
                         const ColorGmmOptions& options) {
  CheckOptions(options, "colour GMM options");
  cv::Mat rows = SamplesAsRows(samples_bgr);
  const int needed = options.components * options.min_samples_per_component;
  const std::string who = "colour model of object " + std::to_string(source.label) + ", camera '" +
                          source.camera_name + "'";
  if (rows.rows < needed)
    throw TooFewSamplesError(who + ": " + std::to_string(rows.rows) + " training pixels, at least " +
                     std::to_string(needed) + " needed (" + std::to_string(options.components) +
                     " components x " + std::to_string(options.min_samples_per_component) + ")");
  cv::RNG rng(options.seed);
  if (rows.rows > options.max_training_samples) {
    // Deterministic random subset (partial Fisher-Yates).
    std::vector<int> idx(rows.rows);
    std::iota(idx.begin(), idx.end(), 0);
    for (int i = 0; i < options.max_training_samples; ++i)
      std::swap(idx[i], idx[i + rng.uniform(0, rows.rows - i)]);
    cv::Mat subset(options.max_training_samples, 3, CV_64F);
    for (int i = 0; i < options.max_training_samples; ++i) rows.row(idx[i]).copyTo(subset.row(i));
    rows = subset;
  }
  // Dequantize 8-bit values: uniform noise in [-0.5, 0.5).
  cv::Mat noise(rows.size(), CV_64F);
  rng.fill(noise, cv::RNG::UNIFORM, -0.5, 0.5);
  rows += noise;

  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(options.components);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                       options.max_iterations, options.epsilon));
  const uint64 saved_state = cv::theRNG().state;
  cv::theRNG().state = options.seed != 0 ? options.seed : 0xffffffffu;  // EM's k-means start draws from theRNG()
  bool ok = false;
  try {
    ok = em->trainEM(rows);
  } catch (const cv::Exception& e) {
    cv::theRNG().state = saved_state;
    throw InputError(who + ": EM failed (" + e.msg + ")");
  }
  cv::theRNG().state = saved_state;
  if (!ok) throw InputError(who + ": EM did not converge on " + std::to_string(rows.rows) + " pixels");

  const cv::Mat weights = em->getWeights(), means = em->getMeans();
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  std::vector<double> w;
  std::vector<cv::Vec3d> mu;
  std::vector<cv::Matx33d> cov;
  for (int j = 0; j < options.components; ++j) {
    const double wj = weights.at<double>(j);
    if (!(wj > 0)) continue;  // an emptied component
    w.push_back(wj);
    mu.emplace_back(means.at<double>(j, 0), means.at<double>(j, 1), means.at<double>(j, 2));
    cv::Mat c64;
    covs[j].convertTo(c64, CV_64F);
    cv::Matx33d c;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) c(a, b) = c64.at<double>(a, b);
    cov.push_back(FloorEigenvalues(c, options.covariance_floor));
  }
  spdlog::debug("{}: EM with {} components on {} pixels", who, w.size(), rows.rows);
  ColorGmmSource trained = source;
  trained.options_summary = SummarizeColorGmmOptions(options);
  return ColorGmm(trained, w, mu, cov, options.lut_bins);
}

ColorGmm ColorGmm::TrainFromMaskedImages(const std::vector<cv::Mat>& bgr, const std::vector<cv::Mat>& masks,
                                         const ColorGmmSource& source, const ColorGmmOptions& options,
                                         int mask_threshold) {
  if (bgr.size() != masks.size()) throw std::invalid_argument("TrainFromMaskedImages: one mask per image");
  std::vector<cv::Vec3b> pixels;
  for (size_t i = 0; i < bgr.size(); ++i) {
    if (bgr[i].type() != CV_8UC3 || masks[i].type() != CV_8UC1 || bgr[i].size() != masks[i].size())
      throw InputError("colour model of object " + std::to_string(source.label) + ", camera '" +
                       source.camera_name + "': image " + std::to_string(i) +
                       " must be 8-bit BGR with an 8-bit mask of the same size");
    for (int y = 0; y < bgr[i].rows; ++y) {
      const cv::Vec3b* src = bgr[i].ptr<cv::Vec3b>(y);
      const uint8_t* m = masks[i].ptr<uint8_t>(y);
      for (int x = 0; x < bgr[i].cols; ++x)
        if (m[x] >= mask_threshold) pixels.push_back(src[x]);
    }
  }
  cv::Mat samples(static_cast<int>(pixels.size()), 1, CV_8UC3, pixels.data());
  return Train(samples, source, options);
}

ColorGmm ColorGmm::TrainFromAppearanceDir(const fs::path& camera_dir, const ColorGmmSource& source,
                                          const ColorGmmOptions& options) {
  if (!fs::is_directory(camera_dir))
    throw InputError("appearance folder " + camera_dir.string() + " of object " +
                     std::to_string(source.label) + ", camera '" + source.camera_name +
                     "': not found");
  const std::vector<fs::path> images = ListAppearanceImages(camera_dir);
  if (images.empty())
    throw InputError("appearance folder " + camera_dir.string() + ": no *.png image (besides masks)");
  std::vector<cv::Mat> bgr, masks;
  for (const fs::path& image : images) {
    const fs::path mask = image.parent_path() / (image.stem().string() + ".mask.png");
    if (!fs::exists(mask))
      throw InputError("appearance image " + image.string() + ": its mask " + mask.string() +
                       " is missing");
    cv::Mat img = cv::imread(image.string(), cv::IMREAD_COLOR);
    cv::Mat m = cv::imread(mask.string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw InputError("appearance image " + image.string() + ": unreadable");
    if (m.empty()) throw InputError("appearance mask " + mask.string() + ": unreadable");
    if (m.size() != img.size())
      throw InputError("appearance mask " + mask.string() + ": size differs from its image");
    bgr.push_back(img);
    masks.push_back(m);
  }
  ColorGmmSource described = source;
  described.training_source = DescribeAppearanceDir(camera_dir);
  return TrainFromMaskedImages(bgr, masks, described, options);
}

void ColorGmm::Save(const fs::path& path) const {
  CV_Assert(!Empty());
  const int k = Components();
  cv::Mat w(1, k, CV_64F), mu(k, 3, CV_64F), cov(k, 9, CV_64F);
  for (int j = 0; j < k; ++j) {
    w.at<double>(j) = weights_[j];
    for (int a = 0; a < 3; ++a) {
      mu.at<double>(j, a) = means_[j][a];
      for (int b = 0; b < 3; ++b) cov.at<double>(j, 3 * a + b) = covariances_[j](a, b);
    }
  }
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    cv::FileStorage out(tmp.string(), cv::FileStorage::WRITE);
    if (!out.isOpened()) throw std::runtime_error("cannot write " + tmp.string());
    out << "format" << kFormatName << "version" << kFormatVersion << "camera"
        << source_.camera_name << "label" << source_.label << "training_source"
        << source_.training_source << "options_summary" << source_.options_summary
        << "colour_order" << "BGR"
        << "colour_units" << "8-bit levels" << "lut_bins" << lut_bins_ << "weights" << w
        << "means" << mu << "covariances_row_major" << cov;
    out.release();
  });
}

ColorGmm ColorGmm::Load(const fs::path& path, const std::string& expected_camera, int expected_label) {
  const std::string where = "colour model " + path.string();
  cv::FileStorage in = OpenVersionedModelFile(path, where, "colour model", kFormatName, kFormatVersion);
  ColorGmmSource source;
  int lut_bins = 32;
  cv::Mat w, mu, cov;
  try {
    in["camera"] >> source.camera_name;
    in["label"] >> source.label;
    in["training_source"] >> source.training_source;
    in["options_summary"] >> source.options_summary;
    in["lut_bins"] >> lut_bins;
    in["weights"] >> w;
    in["means"] >> mu;
    in["covariances_row_major"] >> cov;
  } catch (const cv::Exception& e) {
    throw InputError(where + ": malformed (" + e.msg + ")");
  }
  const int k = w.cols;
  if (w.type() != CV_64F || w.rows != 1 || k < 1 || mu.type() != CV_64F || mu.rows != k ||
      mu.cols != 3 || cov.type() != CV_64F || cov.rows != k || cov.cols != 9 || lut_bins < 0 ||
      lut_bins == 1 || lut_bins > 255)
    throw InputError(where + ": malformed: expected weights 1xk, means kx3, covariances_row_major kx9 (double) and lut_bins 0 or 2..255");
  if (!expected_camera.empty() && source.camera_name != expected_camera)
    throw InputError(where + ": learned for camera '" + source.camera_name + "', expected '" +
                     expected_camera + "'");
  if (expected_label >= 0 && source.label != expected_label)
    throw InputError(where + ": learned for object " + std::to_string(source.label) +
                     ", expected object " + std::to_string(expected_label));
  std::vector<double> weights(k);
  std::vector<cv::Vec3d> means(k);
  std::vector<cv::Matx33d> covs(k);
  for (int j = 0; j < k; ++j) {
    weights[j] = w.at<double>(j);
    for (int a = 0; a < 3; ++a) {
      means[j][a] = mu.at<double>(j, a);
      for (int b = 0; b < 3; ++b) covs[j](a, b) = cov.at<double>(j, 3 * a + b);
    }
  }
  try {
    return ColorGmm(source, weights, means, covs, lut_bins);
  } catch (const std::invalid_argument& e) {
    throw InputError(where + ": malformed: " + e.what());
  }
}

}  // namespace obscura
