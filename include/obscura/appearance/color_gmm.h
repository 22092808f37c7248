// SPDX-License-Identifier: Apache-2.0
/// @file color_gmm.h
/// @brief Per-view, per-object RGB colour model C_i^l: a Gaussian mixture learned with cv::ml::EM.
///
/// The paper trains one colour model per object and view because the cameras are not colour
/// calibrated (docs/method.md, "Inputs and state"; Sect. 4.3 trains them from pixels under an
/// object's mask). Design:
///  - Training: cv::ml::EM with full covariances, k-means++ start (k = `components`, default 5),
///    on at most `max_training_samples` pixels (a deterministic random subset). 8-bit samples are
///    dequantized with uniform noise in [-0.5, 0.5) so that a flat colour region does not give a
///    singular covariance. After EM, every covariance's eigenvalues are floored at
///    `covariance_floor` ((8-bit level)^2; default 16, σ = 4) so that a model generalizes to
///    sensor noise and mild light changes between training and use.
///  - Evaluation: log C(I) = log Σ_j w_j N(I; μ_j, Σ_j), natural log, density per (8-bit level)^3
///    (the same units as the background model and U = 1/256^3). Maps of whole frames are read from
///    a cached table of log C at the (B+1)^3 nodes of a regular grid over [0, 255]^3
///    (B = `lut_bins`, default 32: 35,937 floats, 140 KiB) with trilinear interpolation. Log
///    densities of Gaussians are quadratic, so the interpolation error is at most
///    h²/8 · Σ_c 1/σ_c² (h = 255/B ≈ 8: ≈ 1.5 nats at the floor σ = 4, less for wider components),
///    small next to the ±2.2 nat cap that the silhouette sensor puts on a pixel's evidence.
///    A 720x480 frame costs a few milliseconds.
///  - Storage: OpenCV FileStorage (`.yml.gz`) with weights, means, covariances and metadata
///    (camera, label, options), written atomically; Load validates it (InputError).
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/appearance/pixel_footprint.h"
#include "obscura/core/error.h"

namespace obscura {

/// Too few training pixels for a model (e.g. an object barely visible in one view): an InputError
/// that callers may downgrade to "no model for this view".
class TooFewSamplesError : public InputError {
 public:
  using InputError::InputError;
};

struct ColorGmmOptions {
  /// Mixture components k (default 5).
  int components = 5;
  /// Floor on every covariance eigenvalue, (8-bit level)^2 (default 16: σ >= 4).
  double covariance_floor = 16.0;
  /// EM iterations at most, and relative log-likelihood change that stops it.
  int max_iterations = 100;
  double epsilon = 1e-4;
  /// Training pixels at most (a deterministic random subset of larger sets).
  int max_training_samples = 20000;
  /// Fewest training pixels accepted (per component, times `components`).
  int min_samples_per_component = 10;
  /// Colour table resolution B per channel for the cached evaluation (0 = evaluate directly).
  int lut_bins = 32;
  /// Seed of the subset choice, the dequantization noise and EM's k-means start.
  uint64_t seed = 1;
  bool Check(std::string* error) const;
};

/// Identifies a colour model (stored with it, checked on load).
struct ColorGmmSource {
  std::string camera_name;
  int label = 0;
  /// Free-form description of the training data (e.g. folder and image list); compared on reuse.
  std::string training_source;
  /// Free-form description of the training options; compared on reuse.
  std::string options_summary;
};

/// The training images of appearance/<label>/<camera>/ (every *.png but *.mask.png), sorted.
std::vector<std::filesystem::path> ListAppearanceImages(const std::filesystem::path& camera_dir);
/// A comparable description of that folder: path, and name, size and modification time of each
/// image and mask (a changed file changes it).
std::string DescribeAppearanceDir(const std::filesystem::path& camera_dir);

/// The options that change a trained model, as one comparable string.
std::string SummarizeColorGmmOptions(const ColorGmmOptions& options);

class ColorGmm {
 public:
  ColorGmm() = default;
  /// Builds a model from explicit parameters (tests, tools): weights sum to 1, means 3-vectors
  /// (B G R), covariances 3x3 SPD. The covariance floor is NOT applied here.
  ColorGmm(ColorGmmSource source, std::vector<double> weights, std::vector<cv::Vec3d> means,
           std::vector<cv::Matx33d> covariances, int lut_bins = 32);

  /// Trains from N x 3 samples (CV_32FC1 or CV_64FC1 rows, or N x 1 CV_8UC3 / CV_32FC3), B G R.
  /// Throws TooFewSamplesError if there are fewer than components * min_samples_per_component.
  static ColorGmm Train(const cv::Mat& samples_bgr, const ColorGmmSource& source,
                        const ColorGmmOptions& options);
  /// Trains from the pixels of 8UC3 `bgr` images where the 8UC1 mask is >= mask_threshold.
  static ColorGmm TrainFromMaskedImages(const std::vector<cv::Mat>& bgr,
                                        const std::vector<cv::Mat>& masks,
                                        const ColorGmmSource& source,
                                        const ColorGmmOptions& options, int mask_threshold = 128);
  /// Trains from appearance/<label>/<camera>/: every *.png but *.mask.png, each with its
  /// <name>.mask.png. Throws InputError naming the folder / file when something is missing.
  static ColorGmm TrainFromAppearanceDir(const std::filesystem::path& camera_dir,
                                         const ColorGmmSource& source,
                                         const ColorGmmOptions& options);

  /// Direct evaluation: log C(I) at one colour (B G R, 8-bit units). An empty (default) model
  /// explains nothing: -inf here and in LogLikelihood / LogDensityUpperBound, so a view without a
  /// model of an object simply gets no contribution from it.
  double LogDensity(const cv::Vec3d& bgr) const;
  /// An upper bound of LogDensity over all colours: log Σ_j w_j N_j(μ_j).
  double LogDensityUpperBound() const;
  /// log C of every pixel of an 8UC3 BGR image, CV_32FC1 (table lookup if lut_bins > 0). Row-parallel.
  cv::Mat LogLikelihood(const cv::Mat& bgr) const;
  /// The same over the pixels of `footprint` only (its rows must match the image); -inf outside.
  cv::Mat LogLikelihood(const cv::Mat& bgr, const PixelFootprint& footprint) const;

  void Save(const std::filesystem::path& path) const;
  /// Throws InputError if unreadable or malformed, or if camera/label differ from the expected
  /// ones (empty name / label < 0 skip the check).
  static ColorGmm Load(const std::filesystem::path& path, const std::string& expected_camera = "",
                       int expected_label = -1);

  bool Empty() const { return weights_.empty(); }
  int Components() const { return static_cast<int>(weights_.size()); }
  const std::vector<double>& Weights() const { return weights_; }
  const std::vector<cv::Vec3d>& Means() const { return means_; }
  const std::vector<cv::Matx33d>& Covariances() const { return covariances_; }
  const ColorGmmSource& Source() const { return source_; }
  int LutBins() const { return lut_bins_; }

 private:
  void Precompute();
  ColorGmmSource source_;
  std::vector<double> weights_;
  std::vector<cv::Vec3d> means_;
  std::vector<cv::Matx33d> covariances_;
  // Precomputed: log w_j - ½ log det(2π Σ_j) and Σ_j^{-1}.
  std::vector<double> log_coef_;
  std::vector<cv::Matx33d> inv_cov_;
  int lut_bins_ = 32;
  std::vector<float> lut_;  // (B+1)^3 node values, index (b * (B+1) + g) * (B+1) + r
};

}  // namespace obscura
